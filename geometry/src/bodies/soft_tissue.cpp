#include "tstn/geometry/bodies/soft_tissue.h"

#include <cmath>
#include <random>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/normals.h"
#include "tstn/geometry/mesh/vertex_adjacency.h"

namespace tstn::geometry {
namespace {

struct Region {
  double gain;
  double frequency;  // Hz
};

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

// The region of a vertex from its dominant joint's name and its rest normal.
Region region_of(const std::string& joint, const Eigen::RowVector3d& normal) {
  const bool front = normal.z() > 0.2;
  const bool back = normal.z() < -0.2;
  // Belly: the lower trunk's front. Chest: the upper trunk's front.
  if (contains(joint, "spine") || joint == "LowerBack" || joint == "Spine") {
    return front ? Region{1.0, 3.5} : Region{0.25, 5.0};
  }
  if (joint == "chest" || joint == "Spine1") return front ? Region{0.7, 4.5} : Region{0.15, 6.0};
  if (joint == "pelvis" || joint == "Hips" || contains(joint, "HipJoint")) {
    return back ? Region{0.8, 4.0} : front ? Region{0.6, 4.0} : Region{0.3, 5.0};  // buttocks
  }
  if (contains(joint, "_hip") || contains(joint, "UpLeg")) return {0.5, 5.0};            // thighs
  if (contains(joint, "_shoulder") || joint == "LeftArm" || joint == "RightArm") return {0.6, 5.0};  // upper arms
  if (contains(joint, "_knee") || joint == "LeftLeg" || joint == "RightLeg") return {0.2, 7.0};      // calves
  return {0.0, 8.0};
}

}  // namespace

SoftTissueModel soft_tissue_model(const BodyModel& body, const Eigen::VectorXd& beta,
                                  const SoftTissueOptions& options) {
  if (!(options.damping_ratio >= 0) || !(options.frequency_scale > 0) || !(options.gain >= 0) ||
      options.substeps < 1 || !(options.max_offset > 0)) {
    throw InvalidInput("soft-tissue options must be positive (damping and gain may be 0)");
  }
  const Vertices rest = body.rest_vertices(beta);
  const Vertices normals = vertex_normals(rest, body.faces());
  const auto& labels = body.part_labels();
  const Eigen::Index n = rest.rows();
  Eigen::VectorXd gain(n), frequency(n);
  for (Eigen::Index v = 0; v < n; ++v) {
    const Region r = region_of(body.skeleton().names[static_cast<std::size_t>(labels[static_cast<std::size_t>(v)])],
                               normals.row(v));
    gain(v) = r.gain;
    frequency(v) = r.frequency;
  }
  // Seeded variation, then smoothing over the surface so that neighbours move together.
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> jitter(0.9, 1.1);
  for (Eigen::Index v = 0; v < n; ++v) frequency(v) *= jitter(rng);
  const auto adjacency = vertex_adjacency(body.faces(), n);
  for (int it = 0; it < 10; ++it) {
    Eigen::VectorXd g = gain, f = frequency;
    for (Eigen::Index v = 0; v < n; ++v) {
      const auto& nb = adjacency[static_cast<std::size_t>(v)];
      if (nb.empty()) continue;
      double sg = 0, sf = 0;
      for (int w : nb) {
        sg += gain(w);
        sf += frequency(w);
      }
      g(v) = 0.5 * gain(v) + 0.5 * sg / static_cast<double>(nb.size());
      f(v) = 0.5 * frequency(v) + 0.5 * sf / static_cast<double>(nb.size());
    }
    gain.swap(g);
    frequency.swap(f);
  }
  // Smoothing leaves traces far from any soft region; bone stays exactly still.
  for (Eigen::Index v = 0; v < n; ++v) {
    if (gain(v) < 1e-3) gain(v) = 0.0;
  }
  SoftTissueModel m;
  m.gain = 0.5 * options.gain * gain;  // about 1-2 cm of belly motion on a jump's landing
  const Eigen::ArrayXd omega = 2.0 * M_PI * options.frequency_scale * frequency.array();
  m.stiffness = (omega * omega).matrix();
  m.damping = (2.0 * options.damping_ratio * omega).matrix();
  m.max_offset = options.max_offset;
  m.substeps = options.substeps;
  return m;
}

MeshSequence simulate_soft_tissue(const SoftTissueModel& model, const MeshSequence& skinned) {
  const Eigen::Index n = skinned.num_vertices();
  if (model.gain.size() != n) {
    throw InvalidInput("the soft-tissue model has " + std::to_string(model.gain.size()) +
                       " vertices but the sequence " + std::to_string(n));
  }
  MeshSequence out = skinned;
  if (skinned.num_frames() < 3) return out;
  const double dt = 1.0 / skinned.fps;
  const double h = dt / model.substeps;
  Vertices u = Vertices::Zero(n, 3), velocity = Vertices::Zero(n, 3);
  for (Eigen::Index t = 1; t < skinned.num_frames(); ++t) {
    // The skinned surface's acceleration over this frame, by central differences (one-sided at
    // the last frame).
    const auto& prev = skinned.frames[static_cast<std::size_t>(t - 1)];
    const auto& cur = skinned.frames[static_cast<std::size_t>(t)];
    const auto& next = skinned.frames[static_cast<std::size_t>(std::min<Eigen::Index>(t + 1, skinned.num_frames() - 1))];
    const Vertices accel = t + 1 < skinned.num_frames() ? Vertices((next - 2.0 * cur + prev) / (dt * dt))
                                                        : Vertices::Zero(n, 3);
    for (int s = 0; s < model.substeps; ++s) {
      // Semi-implicit Euler: velocity first, then position; stable for k h^2 < 4.
      for (Eigen::Index v = 0; v < n; ++v) {
        if (model.gain(v) <= 0) continue;
        velocity.row(v) += h * (-accel.row(v) - model.stiffness(v) * u.row(v) - model.damping(v) * velocity.row(v));
        u.row(v) += h * velocity.row(v);
        const double len = u.row(v).norm();
        if (len > model.max_offset) {
          u.row(v) *= model.max_offset / len;
          velocity.row(v).setZero();
        }
      }
    }
    Vertices& frame = out.frames[static_cast<std::size_t>(t)];
    for (Eigen::Index v = 0; v < n; ++v) frame.row(v) += model.gain(v) * u.row(v);
  }
  return out;
}

}  // namespace tstn::geometry
