// The built-in body model: a smooth, watertight humanoid that needs no data, so it is what a fresh
// machine runs on (docs/design.md, Body models). The template is the zero level set of a smooth union of
// round cones and ellipsoids placed on a 21-joint T-pose skeleton, polygonised by marching
// tetrahedra and isotropically remeshed with CGAL to the requested vertex count. Shape parameters
// deform that one template (bone lengths, radial scaling around bones, region-weighted normal
// offsets), so the connectivity never changes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tstn/geometry/bodies/body_model.h"

namespace tstn::geometry {

struct ProceduralBodyOptions {
  int target_vertices = 2000;  // template resolution, 500 to 15000 (the result is within a few %)
};

class ProceduralBody final : public BodyModel {
 public:
  // Shape parameters, in this order; 0 is the average body and +-1 a clearly different one
  // (values in [-2, 2] stay plausible).
  enum Parameter {
    kHeight = 0,      // overall size
    kLegLength,       // thigh and shin length
    kArmLength,       // upper arm, forearm and hand length
    kShoulderWidth,   // clavicle length
    kHipWidth,        // pelvis and buttocks width
    kGirth,           // overall thickness (weight)
    kBelly,           // forward belly
    kChest,           // chest and bust volume
    kMuscularity,     // bulge of upper arms, forearms, thighs and calves
    kHeadSize,        // head scale
    kNumParameters
  };

  // Builds the template (about 0.1 s to 1 s, growing with the vertex count). Deterministic: the
  // same options give bit-identical templates. Throws tstn::InvalidInput for a resolution outside
  // [500, 15000].
  explicit ProceduralBody(const ProceduralBodyOptions& options = {});
  ~ProceduralBody() override;

  std::string name() const override { return "procedural"; }
  const Skeleton& skeleton() const override;
  const Faces& faces() const override;
  Eigen::Index num_vertices() const override;
  const SkinWeights& skin_weights() const override;
  const std::vector<int>& part_labels() const override;
  std::vector<std::string> shape_parameter_names() const override;
  Vertices rest_vertices(const Eigen::VectorXd& beta) const override;
  JointPositions joints(const Eigen::VectorXd& beta) const override;

 private:
  struct Data;
  std::unique_ptr<Data> data_;
};

// The procedural body's skeleton and its rest joints at beta = 0, without building its mesh: what
// procedural clips are authored on, and retargeted from onto any other body (load_motion).
Skeleton procedural_skeleton();
JointPositions procedural_rest_joints();

}  // namespace tstn::geometry
