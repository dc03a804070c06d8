// The one place where Eigen meshes become torch tensors and back (docs/design.md, "Conversions happen
// once"). Every conversion checks shape, dtype and device, and names what it expected.
#pragma once

#include <torch/types.h>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::network {

// V  #V by 3 -> a [#V, 3] tensor of `dtype` on `device`.
torch::Tensor to_tensor(const geometry::Vertices& V, torch::Dtype dtype = torch::kFloat32,
                        const torch::Device& device = torch::kCPU);

// The frames of a sequence -> a [T, #V, 3] tensor.
torch::Tensor to_tensor(const geometry::MeshSequence& sequence,
                        torch::Dtype dtype = torch::kFloat32,
                        const torch::Device& device = torch::kCPU);

// A [#V, 3] floating tensor on any device -> #V by 3 doubles. Throws tstn::InvalidInput for another
// shape or a non-floating dtype.
geometry::Vertices to_vertices(const torch::Tensor& tensor);

// A [T, #V, 3] floating tensor -> T frames of #V by 3.
std::vector<geometry::Vertices> to_frames(const torch::Tensor& tensor);

// Faces as a [#F, 3] int64 tensor, for index_select-based edge and normal computations.
torch::Tensor to_tensor(const geometry::Faces& F, const torch::Device& device = torch::kCPU);
// Edges as a [#E, 2] int64 tensor.
torch::Tensor to_tensor(const geometry::Edges& E, const torch::Device& device = torch::kCPU);

// A matrix (any size) -> a tensor of the same shape, and back. Throws tstn::InvalidInput for a
// tensor that is not 2-D or not floating.
torch::Tensor matrix_to_tensor(const Eigen::MatrixXd& M, torch::Dtype dtype = torch::kFloat32,
                               const torch::Device& device = torch::kCPU);
Eigen::MatrixXd tensor_to_matrix(const torch::Tensor& tensor);

// Centres each frame of [..., N, 3] on its vertex centroid: how examples and inference remove the
// root translation (docs/design.md, Network).
torch::Tensor centre_frames(const torch::Tensor& frames);

}  // namespace tstn::network
