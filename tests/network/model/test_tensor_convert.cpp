#include <gtest/gtest.h>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/network/model/device.h"
#include "tstn/network/model/tensor_convert.h"

namespace tstn::network {
namespace {

TEST(TensorConvert, VerticesRoundTripExactlyInDouble) {
  const geometry::Mesh m = geometry::make_icosphere(2);
  const torch::Tensor t = to_tensor(m.V, torch::kFloat64);
  ASSERT_EQ(t.sizes(), (std::vector<int64_t>{m.num_vertices(), 3}));
  EXPECT_EQ(t.index({5, 2}).item<double>(), m.V(5, 2));
  EXPECT_EQ(to_vertices(t), m.V);
}

TEST(TensorConvert, Float32RoundsToNearest) {
  const geometry::Mesh m = geometry::make_icosphere(1);
  const geometry::Vertices back = to_vertices(to_tensor(m.V));
  EXPECT_LT((back - m.V).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_EQ(to_tensor(m.V).scalar_type(), torch::kFloat32);
}

TEST(TensorConvert, TheTensorOwnsItsData) {
  geometry::Vertices V = geometry::make_cube().V;
  const torch::Tensor t = to_tensor(V, torch::kFloat64);
  V.setZero();
  EXPECT_NE(t.abs().sum().item<double>(), 0.0);
}

TEST(TensorConvert, SequenceIsTimeMajor) {
  geometry::MeshSequence seq;
  seq.F = geometry::make_cube().F;
  for (int t = 0; t < 3; ++t) seq.push_back(geometry::make_cube(1.0 + t).V);
  const torch::Tensor x = to_tensor(seq, torch::kFloat64);
  ASSERT_EQ(x.sizes(), (std::vector<int64_t>{3, 8, 3}));
  const auto frames = to_frames(x);
  ASSERT_EQ(frames.size(), 3u);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(frames[static_cast<std::size_t>(t)], seq.frames[static_cast<std::size_t>(t)]);
}

TEST(TensorConvert, FacesBecomeInt64) {
  const geometry::Mesh m = geometry::make_cube();
  const torch::Tensor f = to_tensor(m.F);
  EXPECT_EQ(f.scalar_type(), torch::kInt64);
  EXPECT_EQ(f.index({11, 2}).item<int64_t>(), m.F(11, 2));
}

TEST(TensorConvert, WrongShapesAndDtypesAreRefused) {
  EXPECT_THROW(to_vertices(torch::zeros({4, 2})), InvalidInput);
  EXPECT_THROW(to_vertices(torch::zeros({4, 3}, torch::kInt32)), InvalidInput);
  EXPECT_THROW(to_vertices(torch::Tensor()), InvalidInput);
  EXPECT_THROW(to_frames(torch::zeros({4, 3})), InvalidInput);
  try {
    to_vertices(torch::zeros({2, 5, 3}));
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("[2, 5, 3]"), std::string::npos) << e.what();
  }
}

TEST(Device, CpuAlwaysAndClearErrorsOtherwise) {
  EXPECT_EQ(select_device("cpu"), torch::Device(torch::kCPU));
  EXPECT_THROW(select_device("tpu"), InvalidInput);
  EXPECT_THROW(select_device("cuda:x"), InvalidInput);
  if (cuda_available()) {
    EXPECT_TRUE(select_device("cuda").is_cuda());
    EXPECT_TRUE(select_device("auto").is_cuda());
  } else {
    EXPECT_EQ(select_device("auto"), torch::Device(torch::kCPU));
    try {
      select_device("cuda");
      FAIL();
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("no CUDA"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tstn::network
