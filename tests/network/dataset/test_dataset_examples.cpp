// DatasetExamples against the dataset it reads: every example's target is one identity's frames and
// its pose another identity's same frames of the same motion; the identity is the target's own
// rest (rest_identity) or the target in some frame of another pose, each centred.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <limits>

#include "small_dataset.h"
#include "test_support.h"
#include "tstn/geometry/dataset/dataset.h"
#include "tstn/network/dataset/dataset_examples.h"
#include "tstn/network/model/tensor_convert.h"

namespace tstn::network {
namespace {

torch::Tensor centred(const geometry::Vertices& V) { return to_tensor(geometry::Vertices(V.rowwise() - V.colwise().mean())); }

// Where a centred frame [N, 3] of the dataset is: identity, motion and frame, or -1s.
struct Found {
  int identity = -1, motion = -1, frame = -1;
};

Found find_frame(const geometry::DatasetReader& r, const torch::Tensor& frame) {
  for (int i = 0; i < r.num_identities(); ++i) {
    for (int m = 0; m < r.num_motions(); ++m) {
      if (!geometry::performs(r.spec().identities[static_cast<std::size_t>(i)], r.spec().motions[static_cast<std::size_t>(m)])) continue;
      const geometry::MeshSequence s = r.sequence(i, m);
      for (int f = 0; f < s.num_frames(); ++f) {
        if ((centred(s.frames[static_cast<std::size_t>(f)]) - frame).abs().max().item<float>() < 1e-5f) return {i, m, f};
      }
    }
  }
  return {};
}

int find_rest(const geometry::DatasetReader& r, const torch::Tensor& identity) {
  for (int i = 0; i < r.num_identities(); ++i) {
    if ((centred(r.rest_mesh(i).V) - identity).abs().max().item<float>() < 1e-5f) return i;
  }
  return -1;
}

TEST(DatasetExamples, PairTwoIdentitiesOnTheSameFramesWithTheTargetsOwnIdentity) {
  test::TempDir dir;
  geometry::generate_dataset(geometry::plan_dataset(test::small_plan(3, 1, {"walk", "squat"}, 6)), dir / "ds");
  const geometry::DatasetReader reader(dir / "ds");
  for (const bool rest : {true, false}) {
    SCOPED_TRACE(rest ? "rest_identity" : "posed identity");
    DatasetExampleOptions o;
    o.window = 2;
    o.rest_identity = rest;
    const DatasetExamples data(dir / "ds", o);
    const std::size_t n = data.size(geometry::Split::kTrain);
    // 6 ordered pairs of the 3 training identities x 2 motions x 5 windows of 2 in 6 frames.
    ASSERT_EQ(n, 3u * 2u * 2u * 5u);
    for (std::size_t k = 0; k < n; k += 7) {
      SCOPED_TRACE(k);
      const Example e = data.get(geometry::Split::kTrain, k);
      ASSERT_EQ(e.pose.sizes(), (std::vector<int64_t>{2, reader.num_vertices(), 3}));
      const Found target = find_frame(reader, e.target[0]), source = find_frame(reader, e.pose[0]);
      ASSERT_GE(target.identity, 0);
      ASSERT_GE(source.identity, 0);
      EXPECT_NE(source.identity, target.identity);
      EXPECT_EQ(source.motion, target.motion);
      EXPECT_EQ(source.frame, target.frame);
      // The window's second frame is the next one, for both.
      const Found next = find_frame(reader, e.target[1]);
      EXPECT_EQ(next.identity, target.identity);
      EXPECT_EQ(next.frame, target.frame + 1);
      if (rest) {
        EXPECT_EQ(find_rest(reader, e.identity), target.identity);
      } else {
        // The target's own body in a pose of one of its motions, not at rest.
        EXPECT_EQ(find_frame(reader, e.identity).identity, target.identity);
        EXPECT_EQ(find_rest(reader, e.identity), -1);
      }
    }
  }
}

}  // namespace
}  // namespace tstn::network
