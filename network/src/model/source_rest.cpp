#include "tstn/network/model/source_rest.h"

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "tstn/network/model/skinning.h"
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

namespace {

void check_fit_inputs(const torch::Tensor& Y, const torch::Tensor& template_rest, const torch::Tensor& basis,
                      const RigidPairs& pairs) {
  if (Y.dim() != 3 || Y.size(2) != 3 || template_rest.dim() != 2 || template_rest.size(0) != Y.size(1) ||
      basis.dim() != 2 || basis.size(0) != 3 * Y.size(1) || pairs.index.dim() != 2 ||
      pairs.index.size(0) != Y.size(1) || !pairs.weight.sizes().equals(pairs.index.sizes())) {
    throw InvalidInput("the rest shape fit takes frames [M, N, 3], a rest [N, 3], a basis [3 N, K] and pairs [N, Q], got " +
                       internal::shape_string(Y) + ", " + internal::shape_string(template_rest) + ", " +
                       internal::shape_string(basis) + " and " + internal::shape_string(pairs.index));
  }
}

// The rigid pair distances of a set of frames, and the Gauss-Newton normal equations of their fit
// at given coefficients.
class PairDistanceFit {
 public:
  PairDistanceFit(const torch::Tensor& template_rest, const torch::Tensor& basis_in, const RigidPairs& pairs) {
    const int64_t N = template_rest.size(0), K = basis_in.size(1), Q = pairs.index.size(1);
    first_ = torch::arange(N, pairs.index.options()).unsqueeze(1).expand({N, Q}).reshape({-1});
    second_ = pairs.index.reshape({-1});
    w_ = pairs.weight.reshape({-1});                                                        // [P]
    const auto basis = basis_in.reshape({N, 3, K});
    Bp_ = basis.index_select(0, first_) - basis.index_select(0, second_);                   // [P, 3, K]
    Bt_ = Bp_.permute({2, 0, 1}).reshape({K, -1});                                          // [K, 3P]
    D0_ = template_rest.index_select(0, first_) - template_rest.index_select(0, second_);   // [P, 3]
  }

  torch::Tensor distances(const torch::Tensor& Y) const {  // [M, N, 3] -> [M, P]
    return (Y.index_select(1, first_) - Y.index_select(1, second_)).norm(2, -1);
  }

  // beta [M or 1, K] against target [M, P]: J^T J [M, K, K] and J^T r [M, K, 1].
  std::pair<torch::Tensor, torch::Tensor> normal_equations(const torch::Tensor& beta, const torch::Tensor& target) const {
    // Each pair's offset at the current shape, [M or 1, P, 3].
    const auto D = D0_ + torch::matmul(beta, Bt_).reshape({beta.size(0), -1, 3});
    const auto length = D.norm(2, -1).clamp_min(1e-9);                                    // [M or 1, P]
    const auto residual = (length - target) * w_;                                         // [M, P]
    const auto u = D / length.unsqueeze(-1) * w_.view({1, -1, 1});                         // [M or 1, P, 3]
    // d length / d beta = u^T Bp, [M or 1, P, K].
    const auto Jac = torch::matmul(u.unsqueeze(-2), Bp_).squeeze(-2);
    const auto Jt = Jac.transpose(1, 2);
    return {torch::matmul(Jt, Jac).expand({target.size(0), -1, -1}), torch::matmul(Jt, residual.unsqueeze(-1))};
  }

 private:
  torch::Tensor first_, second_, w_, Bp_, Bt_, D0_;
};

// One Gauss-Newton step from the normal equations [M, K, K] and [M, K, 1]. A ridge of 1e-6 of the
// mean curvature keeps a direction that no rigid pair sees at zero.
torch::Tensor gauss_newton_step(const torch::Tensor& JtJ, const torch::Tensor& Jtr) {
  const auto ridge = 1e-6 * JtJ.diagonal(0, 1, 2).mean(1).clamp_min(1e-12).view({-1, 1, 1});
  return torch::linalg_solve(JtJ + ridge * torch::eye(JtJ.size(1), JtJ.options()), -Jtr).squeeze(-1);
}

}  // namespace

torch::Tensor fit_rest_shape(const torch::Tensor& frames, const torch::Tensor& template_rest, const torch::Tensor& basis,
                             const RigidPairs& pairs, int rounds) {
  torch::NoGradGuard no_grad;
  const auto Y = frames.detach();
  check_fit_inputs(Y, template_rest, basis, pairs);
  const PairDistanceFit fit(template_rest, basis, pairs);
  const auto target = fit.distances(Y);
  auto beta = torch::zeros({Y.size(0), basis.size(1)}, Y.options());
  for (int round = 0; round < rounds; ++round) {
    const auto [JtJ, Jtr] = fit.normal_equations(beta, target);
    beta = beta + gauss_newton_step(JtJ, Jtr);
  }
  return template_rest + torch::matmul(beta, basis.t()).reshape({Y.size(0), Y.size(1), 3});
}

torch::Tensor fit_shared_rest_shape(const torch::Tensor& frames, const torch::Tensor& template_rest,
                                    const torch::Tensor& basis, const RigidPairs& pairs, int rounds) {
  torch::NoGradGuard no_grad;
  const auto Y = frames.detach();
  check_fit_inputs(Y, template_rest, basis, pairs);
  if (Y.size(0) == 0) throw InvalidInput("the shared rest shape fit needs at least one frame");
  const PairDistanceFit fit(template_rest, basis, pairs);
  const int64_t M = Y.size(0), K = basis.size(1);
  std::vector<torch::Tensor> targets;
  for (int64_t lo = 0; lo < M; lo += kSharedFitChunk) {
    targets.push_back(fit.distances(Y.narrow(0, lo, std::min(kSharedFitChunk, M - lo))));
  }
  auto beta = torch::zeros({1, K}, Y.options());
  for (int round = 0; round < rounds; ++round) {
    // One set of coefficients for every frame: the frames' normal equations add up.
    auto JtJ = torch::zeros({1, K, K}, Y.options()), Jtr = torch::zeros({1, K, 1}, Y.options());
    for (const auto& target : targets) {
      const auto [a, b] = fit.normal_equations(beta, target);
      JtJ += a.sum(0, true);
      Jtr += b.sum(0, true);
    }
    beta = beta + gauss_newton_step(JtJ, Jtr);
  }
  return template_rest + torch::matmul(beta, basis.t()).reshape({Y.size(1), 3});
}

torch::Tensor refine_rest_by_skinning(const torch::Tensor& frames, const torch::Tensor& start,
                                      const torch::Tensor& template_rest, const torch::Tensor& basis,
                                      const SkinningModel& skinning, int steps) {
  torch::NoGradGuard no_grad;
  const auto Y = frames.detach();
  if (Y.dim() != 3 || Y.size(0) == 0 || Y.size(2) != 3 || template_rest.dim() != 2 ||
      template_rest.size(0) != Y.size(1) || !start.sizes().equals(template_rest.sizes()) || basis.dim() != 2 ||
      basis.size(0) != 3 * Y.size(1)) {
    throw InvalidInput("the skinning rest fit takes frames [M, N, 3], a start and a template [N, 3] and a basis [3 N, K], "
                       "got " + internal::shape_string(Y) + ", " + internal::shape_string(start) + ", " +
                       internal::shape_string(template_rest) + " and " + internal::shape_string(basis));
  }
  const int64_t M = Y.size(0), N = Y.size(1), K = basis.size(1);
  const int64_t J = static_cast<int64_t>(skinning.parents.size());
  if (skinning.weights.dim() != 2 || skinning.weights.size(0) != N || skinning.weights.size(1) != J ||
      skinning.regressor.dim() != 2 || skinning.regressor.size(0) != J || skinning.regressor.size(1) != N) {
    throw InvalidInput("the skinning rest fit needs weights [" + std::to_string(N) + ", J] and a regressor [J, " +
                       std::to_string(N) + "] for J = " + std::to_string(J) + " parents, got " +
                       internal::shape_string(skinning.weights) + " and " + internal::shape_string(skinning.regressor));
  }
  const auto centred = [](const torch::Tensor& x) { return x - x.mean(-2, true); };
  const auto target = centred(Y);
  const auto beta0 = torch::matmul(basis.t(), (start - template_rest).reshape({3 * N, 1})).reshape({K});  // orthonormal
  const auto start_rotations = local_rotations(part_rotations(start, Y, skinning.weights, skinning.parents), skinning.parents);
  torch::AutoGradMode grad(true);
  auto beta = beta0.clone().requires_grad_(true);
  auto r6 = rotation_to_6d(start_rotations).clone().requires_grad_(true);
  torch::optim::Adam optimizer({beta, r6}, torch::optim::AdamOptions(kSkinningFitRate));
  for (int it = 0; it < steps; ++it) {
    optimizer.zero_grad();
    const auto rest = template_rest + torch::matmul(basis, beta.unsqueeze(1)).reshape({N, 3});
    const auto joints = torch::matmul(skinning.regressor, rest);
    const auto posed = skin_vertices(rest.unsqueeze(0).expand({M, N, 3}), joints.unsqueeze(0).expand({M, J, 3}),
                                     rotation_from_6d(r6), skinning.weights, skinning.parents);
    const auto loss = (centred(posed) - target).pow(2).sum(-1).mean();
    loss.backward();
    optimizer.step();
  }
  torch::NoGradGuard none;
  return template_rest + torch::matmul(basis, beta.detach().unsqueeze(1)).reshape({N, 3});
}

}  // namespace tstn::network
