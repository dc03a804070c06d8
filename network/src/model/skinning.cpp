#include "tstn/network/model/skinning.h"

#include <string>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "shape_string.h"

namespace tstn::network {
namespace {

torch::Tensor unit(const torch::Tensor& a) { return a / a.norm(2, -1, /*keepdim=*/true).clamp_min(1e-8); }

void check_parents(const std::vector<std::int64_t>& parents, std::int64_t joints) {
  if (static_cast<std::int64_t>(parents.size()) != joints) {
    throw InvalidInput("the skeleton has " + std::to_string(parents.size()) + " parents for " + std::to_string(joints) +
                       " joints");
  }
  for (std::size_t j = 0; j < parents.size(); ++j) {
    if ((j == 0) != (parents[j] < 0) || parents[j] >= static_cast<std::int64_t>(j)) {
      throw InvalidInput("joint " + std::to_string(j) + " has parent " + std::to_string(parents[j]) +
                         "; parents must precede their children, and only joint 0 is the root");
    }
  }
}

}  // namespace

torch::Tensor rotation_from_6d(const torch::Tensor& x) {
  if (x.dim() < 1 || x.size(-1) != 6) throw InvalidInput("a 6D rotation has 6 entries, got " + internal::shape_string(x));
  const auto b1 = unit(x.narrow(-1, 0, 3));
  const auto a2 = x.narrow(-1, 3, 3);
  const auto b2 = unit(a2 - (b1 * a2).sum(-1, /*keepdim=*/true) * b1);
  const auto b3 = torch::cross(b1, b2, -1);
  return torch::stack({b1, b2, b3}, -1);  // columns
}

torch::Tensor rotation_to_6d(const torch::Tensor& R) {
  return torch::cat({R.select(-1, 0), R.select(-1, 1)}, -1);
}

torch::Tensor skin_vertices(const torch::Tensor& rest, const torch::Tensor& joints, const torch::Tensor& rotations,
                            const torch::Tensor& weights, const std::vector<std::int64_t>& parents) {
  if (rest.dim() != 3 || rest.size(2) != 3 || joints.dim() != 3 || joints.size(2) != 3 || rotations.dim() != 4 ||
      rotations.size(2) != 3 || rotations.size(3) != 3 || weights.dim() != 2 || rest.size(0) != joints.size(0) ||
      rotations.size(0) != rest.size(0) || rotations.size(1) != joints.size(1) || weights.size(0) != rest.size(1) ||
      weights.size(1) != joints.size(1)) {
    throw InvalidInput("skinning takes rest [B, N, 3], joints [B, J, 3], rotations [B, J, 3, 3] and weights [N, J], got " +
                       internal::shape_string(rest) + ", " + internal::shape_string(joints) + ", " +
                       internal::shape_string(rotations) + " and " + internal::shape_string(weights));
  }
  const std::int64_t B = rest.size(0), N = rest.size(1), J = joints.size(1);
  check_parents(parents, J);
  std::vector<torch::Tensor> rotation(static_cast<std::size_t>(J)), origin(static_cast<std::size_t>(J));
  for (std::int64_t j = 0; j < J; ++j) {
    const auto R = rotations.select(1, j);  // [B, 3, 3]
    const auto P = joints.select(1, j);     // [B, 3]
    const std::int64_t p = parents[static_cast<std::size_t>(j)];
    if (p < 0) {
      rotation[j] = R;
      origin[j] = P;
    } else {
      const auto offset = (P - joints.select(1, p)).unsqueeze(-1);
      rotation[j] = torch::matmul(rotation[p], R);
      origin[j] = origin[p] + torch::matmul(rotation[p], offset).squeeze(-1);
    }
  }
  const auto G = torch::stack(rotation, 1);                                                      // [B, J, 3, 3]
  const auto t = torch::stack(origin, 1) - torch::matmul(G, joints.unsqueeze(-1)).squeeze(-1);   // [B, J, 3]
  // Blending the 3 x 4 transforms by the weights, then applying them: one [N, J] x [J, 12] product.
  const auto blend = torch::matmul(weights, torch::cat({G.reshape({B, J, 9}), t}, 2));            // [B, N, 12]
  const auto Rb = blend.narrow(2, 0, 9).reshape({B, N, 3, 3});
  return torch::matmul(Rb, rest.unsqueeze(-1)).squeeze(-1) + blend.narrow(2, 9, 3);
}

torch::Tensor local_rotations(const torch::Tensor& global, const std::vector<std::int64_t>& parents) {
  check_parents(parents, global.size(1));
  std::vector<torch::Tensor> local;
  local.reserve(parents.size());
  for (std::size_t j = 0; j < parents.size(); ++j) {
    const auto G = global.select(1, static_cast<std::int64_t>(j));
    local.push_back(parents[j] < 0 ? G : torch::matmul(global.select(1, parents[j]).transpose(-1, -2), G));
  }
  return torch::stack(local, 1);
}

torch::Tensor part_rotations(const torch::Tensor& reference_in, const torch::Tensor& posed_in,
                             const torch::Tensor& weights_in, const std::vector<std::int64_t>& parents,
                             double parent_share) {
  torch::NoGradGuard no_grad;
  const auto X = reference_in.detach(), Y = posed_in.detach(), W = weights_in.detach();
  const bool batched = X.dim() == 3;
  const std::int64_t Nx = X.dim() >= 2 ? X.size(-2) : -1;
  if (X.dim() < 2 || X.dim() > 3 || X.size(-1) != 3 || Y.dim() != 3 || Y.size(1) != Nx || Y.size(2) != 3 ||
      W.dim() != 2 || W.size(0) != Nx || (batched && X.size(0) != Y.size(0))) {
    throw InvalidInput("the part rotations take a reference [N, 3] or [B, N, 3], posed frames [B, N, 3] and weights [N, J], got " +
                       internal::shape_string(X) + ", " + internal::shape_string(Y) + " and " +
                       internal::shape_string(W));
  }
  const std::int64_t B = Y.size(0), N = Nx, J = W.size(1);
  check_parents(parents, J);
  const auto mass = W.sum(0).clamp_min(1e-12);                                   // [J]
  const auto cx = (torch::matmul(W.t(), X) / mass.unsqueeze(1)).reshape({-1, J, 3, 1});  // [1 or B, J, 3, 1]
  const auto cy = torch::matmul(W.t(), Y) / mass.view({1, J, 1});                // [B, J, 3]
  // sum_i w_ij x_i y_i^T for every part at once: [3J, N] x [B, N, 3].
  const auto wx = (W.unsqueeze(-1) * X.unsqueeze(-2)).reshape({-1, N, 3 * J}).transpose(1, 2);  // [1 or B, 3J, N]
  auto H = torch::matmul(wx, Y).reshape({B, J, 3, 3}) -
           mass.view({1, J, 1, 1}) * cx * cy.unsqueeze(2);                       // [B, J, 3, 3]
  H = H / H.flatten(2).norm(2, -1).clamp_min(1e-12).view({B, J, 1, 1});
  std::vector<torch::Tensor> blended(static_cast<std::size_t>(J));
  // A tiny identity makes a part without weight (and without a parent) the identity rotation.
  const auto tiny = 1e-9 * torch::eye(3, X.options()).expand({B, 3, 3});
  for (std::int64_t j = 0; j < J; ++j) {
    auto h = H.select(1, j) + tiny;
    const std::int64_t p = parents[static_cast<std::size_t>(j)];
    if (p >= 0) h = h + parent_share * blended[static_cast<std::size_t>(p)];
    blended[static_cast<std::size_t>(j)] = h / h.flatten(1).norm(2, -1).clamp_min(1e-12).view({B, 1, 1});
  }
  const auto Hb = torch::stack(blended, 1);  // [B, J, 3, 3]
  // Kabsch: H = U S V^T, G = V diag(1, 1, det(V U^T)) U^T.
  const auto svd = torch::linalg_svd(Hb.to(torch::kFloat64), /*full_matrices=*/false);
  const auto U = std::get<0>(svd), V = std::get<2>(svd).transpose(-1, -2);
  const auto d = 1.0 - 2.0 * (torch::linalg_det(torch::matmul(V, U.transpose(-1, -2))) < 0).to(U.scalar_type());
  auto D = torch::ones({B, J, 3}, U.options());
  D.select(2, 2).copy_(d);
  const auto G = torch::matmul(V * D.unsqueeze(2), U.transpose(-1, -2));
  return G.to(X.scalar_type());
}

}  // namespace tstn::network
