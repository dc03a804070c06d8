// Differentiable linear blend skinning in libtorch, and what the structured generator needs around
// it (docs/design.md, Network: a structured output):
//   - the continuous 6D rotation representation of Zhou et al., "On the Continuity of Rotation
//     Representations in Neural Networks" (CVPR 2019): two 3-vectors, Gram-Schmidt, a cross product;
//   - linear blend skinning, v' = sum_j w_ij A_j v_i, exactly as geometry's linear_blend_skinning
//     (rest frames world-aligned, local rotations in the parent's frame);
//   - a per-part rotation estimate: for each joint, the weighted Kabsch rotation that takes the
//     template's rest part onto the posed frame (rest frames are world-aligned, so it estimates the
//     joint's global rotation), turned into local rotations.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/types.h>

namespace tstn::network {

// x [..., 6] -> rotation matrices [..., 3, 3] whose first two columns are Gram-Schmidt of the two
// halves of x. The identity rotation is x = (1, 0, 0, 0, 1, 0).
torch::Tensor rotation_from_6d(const torch::Tensor& x);
// R [..., 3, 3] -> [..., 6], its first two columns; rotation_from_6d inverts it on rotations.
torch::Tensor rotation_to_6d(const torch::Tensor& R);

// rest [B, N, 3], joints [B, J, 3] (the rest joints), local rotations [B, J, 3, 3], weights [N, J],
// parents (J entries, parents[j] < j) -> posed vertices [B, N, 3], the root joint left in place.
torch::Tensor skin_vertices(const torch::Tensor& rest, const torch::Tensor& joints, const torch::Tensor& rotations,
                            const torch::Tensor& weights, const std::vector<std::int64_t>& parents);

// Global rotations [B, J, 3, 3] -> local ones (R_j = G_parent^T G_j; the root keeps its own).
torch::Tensor local_rotations(const torch::Tensor& global, const std::vector<std::int64_t>& parents);

// The weighted Kabsch rotation of each part: reference [N, 3] (a rest mesh, or one per frame
// [B, N, 3]), posed [B, N, 3],
// weights [N, J] -> global rotations [B, J, 3, 3] with posed_i ~ G_j reference_i + t_j over part j.
// A part with no weight, or too flat to fix a rotation, leans on its parent's: each joint's
// normalised cross-covariance gets `parent_share` of its parent's added. No gradient flows.
torch::Tensor part_rotations(const torch::Tensor& reference, const torch::Tensor& posed, const torch::Tensor& weights,
                             const std::vector<std::int64_t>& parents, double parent_share = 0.05);

}  // namespace tstn::network
