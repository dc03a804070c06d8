// The training losses of the paper (docs/design.md, Losses), each switchable for the Table 2 ablation:
//   L_rec  sum over the window of squared vertex errors (mean over the batch)
//   L_int  mean over frames and template edges (i, j) of | ||p_i - p_j|| / ||v_i - v_j|| - 1 |,
//          v the identity mesh; edges shorter than `eps` in v are left out
//   L_ext  per frame, ||triu(D(p)) - triu(D(g))||_F^2 / n with D the pairwise-distance matrix over
//          n vertices: exact up to a vertex budget, a fresh random subset of that size above it
//   L_adv  the classical GAN loss (binary cross-entropy on D's probabilities)
// and one beyond the paper, off by default:
//   L_vel  sum over the window's consecutive frame pairs of squared vertex velocity errors,
//          ||(p_t+1 - p_t) - (g_t+1 - g_t)||^2 (mean over the batch); 0 for a window of one frame
#pragma once

#include <torch/types.h>

namespace tstn::network {

struct LossWeights {
  double reconstruction = 1.0;  // 0 switches a loss off
  double intrinsic = 1.0;
  double extrinsic = 1.0;
  double adversarial = 1.0;
  double velocity = 0.0;        // beyond the paper
};

// prediction, target [B, T, N, 3]
torch::Tensor reconstruction_loss(const torch::Tensor& prediction, const torch::Tensor& target);

// prediction, target [B, T, N, 3]
torch::Tensor velocity_loss(const torch::Tensor& prediction, const torch::Tensor& target);

// prediction [B, T, N, 3], identity [B, N, 3], edges [E, 2] int64
torch::Tensor intrinsic_loss(const torch::Tensor& prediction, const torch::Tensor& identity,
                             const torch::Tensor& edges, double eps = 1e-8);

// prediction, target [B, T, N, 3]; budget: the most vertices used exactly; generator: the source of
// the random subsets above it (seed it for determinism).
torch::Tensor extrinsic_loss(const torch::Tensor& prediction, const torch::Tensor& target, int budget,
                             torch::Generator* generator = nullptr);

// The discriminator's loss on real and fake probabilities, and the generator's adversarial loss.
torch::Tensor discriminator_loss(const torch::Tensor& real_probability, const torch::Tensor& fake_probability);
torch::Tensor generator_adversarial_loss(const torch::Tensor& fake_probability);

}  // namespace tstn::network
