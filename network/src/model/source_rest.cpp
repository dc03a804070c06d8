#include "tstn/network/model/source_rest.h"

#include <algorithm>
#include <limits>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "shape_string.h"

namespace tstn::network {

RigidPairs rigid_pairs(const torch::Tensor& rest_in, const torch::Tensor& weights_in, int neighbours, double rigid) {
  torch::NoGradGuard no_grad;
  const auto X = rest_in.detach().to(torch::kCPU, torch::kFloat32), W = weights_in.detach().to(torch::kCPU, torch::kFloat32);
  if (X.dim() != 2 || X.size(1) != 3 || W.dim() != 2 || W.size(0) != X.size(0) || neighbours < 1 ||
      neighbours >= X.size(0)) {
    throw InvalidInput("rigid pairs take a rest [N, 3], weights [N, J] and 1 to N - 1 neighbours, got " +
                       internal::shape_string(X) + ", " + internal::shape_string(W) + " and " + std::to_string(neighbours));
  }
  const int64_t N = X.size(0), Q = neighbours;
  RigidPairs out{torch::empty({N, Q}, torch::kInt64), torch::empty({N, Q})};
  // 512 rows of distances at a time: [512, N] floats, not [N, N].
  for (int64_t lo = 0; lo < N; lo += 512) {
    const int64_t n = std::min<int64_t>(512, N - lo);
    auto d = torch::cdist(X.narrow(0, lo, n), X);
    d.narrow(1, lo, n).diagonal().fill_(std::numeric_limits<float>::infinity());
    const auto near = std::get<1>(d.topk(Q, 1, /*largest=*/false));   // [n, Q]
    const auto wi = W.narrow(0, lo, n).unsqueeze(1);                  // [n, 1, J]
    const auto wk = W.index_select(0, near.reshape({-1})).reshape({n, Q, -1});
    const auto shared = 1.0 - 0.5 * (wi - wk).abs().sum(-1);          // 1: the same blend
    const auto dominant = torch::minimum(std::get<0>(wi.max(-1)), std::get<0>(wk.max(-1)));
    out.index.narrow(0, lo, n).copy_(near);
    out.weight.narrow(0, lo, n).copy_(((shared > rigid) & (dominant > rigid)).to(torch::kFloat32));
  }
  return out;
}

torch::Tensor fit_rest_shape(const torch::Tensor& frames, const torch::Tensor& template_rest, const torch::Tensor& basis_in,
                             const RigidPairs& pairs, int rounds) {
  torch::NoGradGuard no_grad;
  const auto Y = frames.detach();
  if (Y.dim() != 3 || Y.size(2) != 3 || template_rest.dim() != 2 || template_rest.size(0) != Y.size(1) ||
      basis_in.dim() != 2 || basis_in.size(0) != 3 * Y.size(1) || pairs.index.dim() != 2 ||
      pairs.index.size(0) != Y.size(1) || !pairs.weight.sizes().equals(pairs.index.sizes())) {
    throw InvalidInput("the rest shape fit takes frames [M, N, 3], a rest [N, 3], a basis [3 N, K] and pairs [N, Q], got " +
                       internal::shape_string(Y) + ", " + internal::shape_string(template_rest) + ", " +
                       internal::shape_string(basis_in) + " and " + internal::shape_string(pairs.index));
  }
  const int64_t M = Y.size(0), N = Y.size(1), K = basis_in.size(1), Q = pairs.index.size(1);
  const auto first = torch::arange(N, pairs.index.options()).unsqueeze(1).expand({N, Q}).reshape({-1});
  const auto second = pairs.index.reshape({-1});
  const auto w = pairs.weight.reshape({-1});                                                 // [P]
  const auto target = (Y.index_select(1, first) - Y.index_select(1, second)).norm(2, -1);    // [M, P]
  const auto basis = basis_in.reshape({N, 3, K});
  const auto Bp = basis.index_select(0, first) - basis.index_select(0, second);              // [P, 3, K]
  const auto Bt = Bp.permute({2, 0, 1}).reshape({K, -1});                                    // [K, 3P]
  const auto D0 = template_rest.index_select(0, first) - template_rest.index_select(0, second);        // [P, 3]
  auto beta = torch::zeros({M, K}, Y.options());
  const auto eye = torch::eye(K, Y.options());
  for (int round = 0; round < rounds; ++round) {
    // Each pair's offset at the current shape, [M, P, 3].
    const auto D = D0 + torch::matmul(beta, Bt).reshape({M, -1, 3});
    const auto length = D.norm(2, -1).clamp_min(1e-9);                                     // [M, P]
    const auto residual = (length - target) * w;                                           // [M, P]
    const auto u = D / length.unsqueeze(-1) * w.view({1, -1, 1});                          // [M, P, 3]
    // d length / d beta = u^T Bp, [M, P, K].
    const auto Jac = torch::matmul(u.unsqueeze(-2), Bp).squeeze(-2);
    const auto JtJ = torch::matmul(Jac.transpose(1, 2), Jac);
    // A ridge of 1e-6 of the mean curvature keeps a direction that no rigid pair sees at zero.
    const auto ridge = 1e-6 * JtJ.diagonal(0, 1, 2).mean(1).clamp_min(1e-12).view({M, 1, 1});
    const auto step = torch::linalg_solve(JtJ + ridge * eye, -torch::matmul(Jac.transpose(1, 2), residual.unsqueeze(-1)));
    beta = beta + step.squeeze(-1);
  }
  return template_rest + torch::matmul(beta, basis_in.t()).reshape({M, N, 3});
}

}  // namespace tstn::network
