// Soft-tissue dynamics (docs/design.md, Motion): secondary motion as a damped spring per vertex,
// relative to its skinned position and driven by the skinned surface's acceleration:
//   u'' + c u' + k u = -s''          x = s + g u
// where s is the skinned position, u the secondary offset, k and c the region's stiffness and
// damping and g its gain (belly, chest, buttocks, thighs and upper arms move; bony parts do not).
// Deterministic: a seed only varies the stiffness a little between vertices, smoothly.
#pragma once

#include <cstdint>

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::geometry {

struct SoftTissueOptions {
  double frequency_scale = 1.0;  // multiplies every region's natural frequency (1/s)
  double damping_ratio = 0.12;   // fraction of critical damping, same in every region
  double gain = 1.0;             // multiplies every region's gain
  double max_offset = 0.04;      // the secondary offset is clamped to this length, metres
  int substeps = 4;              // integration steps per frame
  std::uint64_t seed = 1;        // varies stiffness by +-10% between vertices
};

// Per-vertex parameters for one body and shape.
struct SoftTissueModel {
  Eigen::VectorXd gain;       // #V, 0 for no secondary motion
  Eigen::VectorXd stiffness;  // #V, k in 1/s^2
  Eigen::VectorXd damping;    // #V, c in 1/s
  double max_offset = 0.04;
  int substeps = 4;
};

// Regions come from the body's part labels (joint names of the procedural and MakeHuman rigs) and
// its rest normals (belly in front, buttocks behind), smoothed over the surface.
SoftTissueModel soft_tissue_model(const BodyModel& body, const Eigen::VectorXd& beta,
                                  const SoftTissueOptions& options = {});

// Adds the secondary motion to a skinned sequence, starting at rest (u = u' = 0 at frame 0).
// Throws tstn::InvalidInput when the vertex counts differ.
MeshSequence simulate_soft_tissue(const SoftTissueModel& model, const MeshSequence& skinned);

}  // namespace tstn::geometry
