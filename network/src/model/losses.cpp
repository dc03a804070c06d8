#include "tstn/network/model/losses.h"

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"

namespace tstn::network {
namespace {

void require_window(const torch::Tensor& t, const char* what) {
  if (t.dim() != 4 || t.size(3) != 3) throw InvalidInput(std::string(what) + " must be [B, T, N, 3]");
}

// Pairwise distances of [M, n, 3] point sets, as [M, n, n], from the Gram matrix
// (|a|^2 + |b|^2 - 2 a.b): no [M, n, n, 3] intermediate. Coincident points (the diagonal) get
// exactly zero and a defined gradient (no sqrt at 0).
torch::Tensor pairwise_distances(const torch::Tensor& x) {
  const auto norms = x.pow(2).sum(-1);
  const auto sq = torch::clamp_min(norms.unsqueeze(2) + norms.unsqueeze(1) - 2.0 * torch::bmm(x, x.transpose(1, 2)), 0.0);
  const auto mask = sq > 0;
  return torch::where(mask, torch::sqrt(torch::where(mask, sq, torch::ones_like(sq))), torch::zeros_like(sq));
}

}  // namespace

torch::Tensor reconstruction_loss(const torch::Tensor& prediction, const torch::Tensor& target) {
  require_window(prediction, "the prediction");
  if (!prediction.sizes().equals(target.sizes())) throw InvalidInput("prediction and target differ in shape");
  return (prediction - target).pow(2).sum({1, 2, 3}).mean();
}

torch::Tensor velocity_loss(const torch::Tensor& prediction, const torch::Tensor& target) {
  require_window(prediction, "the prediction");
  if (!prediction.sizes().equals(target.sizes())) throw InvalidInput("prediction and target differ in shape");
  const int64_t T = prediction.size(1);
  if (T < 2) return torch::zeros({}, prediction.options());
  const auto error = prediction - target;
  return (error.slice(1, 1, T) - error.slice(1, 0, T - 1)).pow(2).sum({1, 2, 3}).mean();
}

torch::Tensor intrinsic_loss(const torch::Tensor& prediction, const torch::Tensor& identity, const torch::Tensor& edges,
                             double eps) {
  require_window(prediction, "the prediction");
  const auto i = edges.select(1, 0), j = edges.select(1, 1);
  const auto rest = (identity.index_select(1, i) - identity.index_select(1, j)).norm(2, -1);  // [B, E]
  const auto valid = (rest > eps).to(prediction.dtype());
  const auto posed = (prediction.index_select(2, i) - prediction.index_select(2, j)).norm(2, -1);  // [B, T, E]
  const auto ratio = posed / torch::clamp_min(rest, eps).unsqueeze(1);
  const auto per = (ratio - 1.0).abs() * valid.unsqueeze(1);
  const auto count = valid.sum() * prediction.size(1);
  return per.sum() / torch::clamp_min(count, 1.0);
}

torch::Tensor extrinsic_loss(const torch::Tensor& prediction, const torch::Tensor& target, int budget,
                             torch::Generator* generator) {
  require_window(prediction, "the prediction");
  const int64_t B = prediction.size(0), T = prediction.size(1), N = prediction.size(2);
  auto p = prediction.reshape({B * T, N, 3});
  auto g = target.reshape({B * T, N, 3});
  int64_t n = N;
  if (budget > 0 && N > budget) {
    const auto pick = generator ? torch::randperm(N, *generator, torch::TensorOptions().dtype(torch::kLong))
                                : torch::randperm(N, torch::TensorOptions().dtype(torch::kLong));
    const auto subset = pick.slice(0, 0, budget).to(prediction.device());
    p = p.index_select(1, subset);
    g = g.index_select(1, subset);
    n = budget;
  }
  // Upper triangle only: each pair once.
  const auto upper = torch::triu(torch::ones({n, n}, prediction.options().dtype(torch::kBool)), 1);
  const auto d = (pairwise_distances(p) - pairwise_distances(g)) * upper;
  return d.pow(2).sum({1, 2}).mean() / static_cast<double>(n);
}

torch::Tensor discriminator_loss(const torch::Tensor& real_probability, const torch::Tensor& fake_probability) {
  return torch::binary_cross_entropy(real_probability, torch::ones_like(real_probability)) +
         torch::binary_cross_entropy(fake_probability, torch::zeros_like(fake_probability));
}

torch::Tensor generator_adversarial_loss(const torch::Tensor& fake_probability) {
  return torch::binary_cross_entropy(fake_probability, torch::ones_like(fake_probability));
}

}  // namespace tstn::network
