// What a carry_source generator (options.h) needs to estimate a posed frame's own rest shape from the
// frame alone: distances that only the shape changes, and a shape that matches them.
//   - rigid_pairs: each vertex's nearest neighbours at rest, kept where both lie on one rigid part
//     (the same blend of joints, one joint dominant), so that no pose of the skeleton changes their
//     distance;
//   - fit_rest_shape: the shape in the rig's shape basis whose rigid pair distances are the frame's,
//     by Gauss-Newton from the template. Edge lengths know nothing of the rotations, so it needs no
//     pose estimate: the per-part Kabsch rotations against the template are off by about 12 degrees on
//     MakeHuman (its weights blend widely), and unposing a frame with them put the rest 3 cm off.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/types.h>

namespace tstn::network {

struct RigidPairs {
  torch::Tensor index;   // [N, Q] int64, vertex i's Q nearest vertices at rest
  torch::Tensor weight;  // [N, Q] float, 1 where the pair lies on one rigid part, else 0
};

// rest [N, 3] (the template at rest), weights [N, J] (the skinning weights). A pair is rigid where
// the two weight rows share at least `rigid` of their mass and each has a joint of weight `rigid`.
RigidPairs rigid_pairs(const torch::Tensor& rest, const torch::Tensor& weights, int neighbours = 8, double rigid = 0.9);

// frames [M, N, 3] -> rest shapes [M, N, 3]: template_rest [N, 3] plus basis [3 N, K] (entry
// 3 v + c) times the coefficients that match the frames'
// rigid pair distances in least squares, `rounds` Gauss-Newton steps from zero. No gradient flows.
torch::Tensor fit_rest_shape(const torch::Tensor& frames, const torch::Tensor& template_rest, const torch::Tensor& basis,
                             const RigidPairs& pairs, int rounds = 4);

// frames [M, N, 3] of one body -> its rest [N, 3]: as fit_rest_shape, with one set of coefficients
// for all M frames (their normal equations summed), so that the estimate neither jitters from frame
// to frame nor follows one pose's soft tissue. The frames are taken kSharedFitChunk at a time.
// Throws tstn::InvalidInput for M = 0 and for the shapes fit_rest_shape refuses.
constexpr std::int64_t kSharedFitChunk = 16;
torch::Tensor fit_shared_rest_shape(const torch::Tensor& frames, const torch::Tensor& template_rest,
                                    const torch::Tensor& basis, const RigidPairs& pairs, int rounds = 4);

// What the skinning needs of a rig: its weights [N, J], joint regressor [J, N] and parents.
struct SkinningModel {
  torch::Tensor weights;
  torch::Tensor regressor;
  std::vector<std::int64_t> parents;
};

// frames [M, N, 3] of one body and a first estimate of its rest `start` [N, 3] (fit_shared_rest_shape's)
// -> its rest [N, 3]: the shape of the basis, and a local rotation per joint and frame, whose
// skinning, centred, is nearest the centred frames in the mean squared vertex distance, by `steps`
// Adam steps at kSkinningFitRate from `start` and each frame's per-part Kabsch rotations against it.
// Pair distances cannot see where a wide blend of weights stretches a pair, and the Kabsch
// rotations of a widely blended part are off; the skinning fit sees both. On the procedural body
// it takes the estimate from 3.7 to 4.8 mm off the truth to 0.01 to 0.03 mm (tests/network/dataset).
// No gradient flows out. Throws tstn::InvalidInput for frames, start, template or basis of other
// shapes, and for weights or a regressor that do not fit them and the parents.
constexpr double kSkinningFitRate = 0.01;
torch::Tensor refine_rest_by_skinning(const torch::Tensor& frames, const torch::Tensor& start,
                                      const torch::Tensor& template_rest, const torch::Tensor& basis,
                                      const SkinningModel& skinning, int steps = 300);

}  // namespace tstn::network
