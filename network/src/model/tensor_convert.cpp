#include "tstn/network/model/tensor_convert.h"

#include <string>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "shape_string.h"

namespace tstn::network {
namespace {

void require_floating(const torch::Tensor& t, const char* what) {
  if (!t.defined()) throw InvalidInput(std::string(what) + ": the tensor is undefined");
  if (!t.is_floating_point()) {
    throw InvalidInput(std::string(what) + ": expected a floating-point tensor, got " +
                       std::string(c10::toString(t.scalar_type())));
  }
}

}  // namespace

torch::Tensor to_tensor(const geometry::Vertices& V, torch::Dtype dtype,
                        const torch::Device& device) {
  // Vertices is row-major, so its buffer is already the [#V, 3] layout.
  auto view = torch::from_blob(const_cast<double*>(V.data()), {V.rows(), 3}, torch::kFloat64);
  return view.to(device, dtype, /*non_blocking=*/false, /*copy=*/true);
}

torch::Tensor to_tensor(const geometry::MeshSequence& sequence, torch::Dtype dtype,
                        const torch::Device& device) {
  const int64_t T = sequence.num_frames();
  const int64_t N = sequence.num_vertices();
  auto host = torch::empty({T, N, 3}, torch::kFloat64);
  double* out = host.data_ptr<double>();
  for (int64_t t = 0; t < T; ++t) {
    const auto& V = sequence.frames[static_cast<std::size_t>(t)];
    if (V.rows() != N) {
      ErrorLocation where;
      where.frame = t;
      throw InvalidInput("frame has " + std::to_string(V.rows()) + " vertices, expected " +
                         std::to_string(N), where);
    }
    std::copy(V.data(), V.data() + N * 3, out + t * N * 3);
  }
  return host.to(device, dtype);
}

geometry::Vertices to_vertices(const torch::Tensor& tensor) {
  require_floating(tensor, "to_vertices");
  if (tensor.dim() != 2 || tensor.size(1) != 3) {
    throw InvalidInput("to_vertices: expected a [#V, 3] tensor, got " + internal::shape_string(tensor));
  }
  const auto host = tensor.detach().to(torch::kCPU, torch::kFloat64).contiguous();
  geometry::Vertices V(host.size(0), 3);
  std::copy(host.data_ptr<double>(), host.data_ptr<double>() + host.numel(), V.data());
  return V;
}

std::vector<geometry::Vertices> to_frames(const torch::Tensor& tensor) {
  require_floating(tensor, "to_frames");
  if (tensor.dim() != 3 || tensor.size(2) != 3) {
    throw InvalidInput("to_frames: expected a [T, #V, 3] tensor, got " + internal::shape_string(tensor));
  }
  const auto host = tensor.detach().to(torch::kCPU, torch::kFloat64).contiguous();
  const int64_t T = host.size(0);
  const int64_t N = host.size(1);
  std::vector<geometry::Vertices> frames(static_cast<std::size_t>(T), geometry::Vertices(N, 3));
  const double* in = host.data_ptr<double>();
  for (int64_t t = 0; t < T; ++t) {
    std::copy(in + t * N * 3, in + (t + 1) * N * 3, frames[static_cast<std::size_t>(t)].data());
  }
  return frames;
}

torch::Tensor to_tensor(const geometry::Faces& F, const torch::Device& device) {
  auto view = torch::from_blob(const_cast<int*>(F.data()), {F.rows(), 3}, torch::kInt32);
  return view.to(device, torch::kInt64, /*non_blocking=*/false, /*copy=*/true);
}

torch::Tensor to_tensor(const geometry::Edges& E, const torch::Device& device) {
  auto view = torch::from_blob(const_cast<int*>(E.data()), {E.rows(), 2}, torch::kInt32);
  return view.to(device, torch::kInt64, /*non_blocking=*/false, /*copy=*/true);
}

torch::Tensor matrix_to_tensor(const Eigen::MatrixXd& M, torch::Dtype dtype, const torch::Device& device) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = M;
  auto view = torch::from_blob(const_cast<double*>(rows.data()), {rows.rows(), rows.cols()}, torch::kFloat64);
  return view.to(device, dtype, /*non_blocking=*/false, /*copy=*/true);
}

Eigen::MatrixXd tensor_to_matrix(const torch::Tensor& tensor) {
  require_floating(tensor, "tensor_to_matrix");
  if (tensor.dim() != 2) throw InvalidInput("tensor_to_matrix: expected a 2-D tensor, got " + internal::shape_string(tensor));
  const auto host = tensor.detach().to(torch::kCPU, torch::kFloat64).contiguous();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(host.size(0), host.size(1));
  std::copy(host.data_ptr<double>(), host.data_ptr<double>() + host.numel(), rows.data());
  return rows;
}

torch::Tensor centre_frames(const torch::Tensor& frames) { return frames - frames.mean({-2}, true); }

}  // namespace tstn::network
