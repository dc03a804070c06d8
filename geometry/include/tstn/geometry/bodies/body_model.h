// The interface of every body model: shape parameters beta and a pose give a mesh of fixed
// connectivity by linear blend skinning (docs/design.md, Body models). Backends: procedural (built in),
// makehuman (a MakeHuman/MPFB2 asset folder) and smpl (an AMASS-layout .npz).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tstn/geometry/bodies/linear_blend_skinning.h"
#include "tstn/geometry/bodies/pose.h"
#include "tstn/geometry/bodies/skeleton.h"
#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

class BodyModel {
 public:
  using Ptr = std::shared_ptr<BodyModel>;
  using ConstPtr = std::shared_ptr<const BodyModel>;

  virtual ~BodyModel() = default;

  // "procedural", "makehuman" or "smpl".
  virtual std::string name() const = 0;
  virtual const Skeleton& skeleton() const = 0;
  // The template's triangles; the same for every shape and pose.
  virtual const Faces& faces() const = 0;
  virtual Eigen::Index num_vertices() const = 0;
  virtual const SkinWeights& skin_weights() const = 0;
  // The dominant joint of each vertex (#V labels in [0, #J)), for contact evaluation.
  virtual const std::vector<int>& part_labels() const = 0;

  // Names of the shape parameters, one per entry of beta.
  virtual std::vector<std::string> shape_parameter_names() const = 0;
  int num_shape_parameters() const { return static_cast<int>(shape_parameter_names().size()); }
  // The range of each shape parameter that makes a person: a fit that ends outside it explains the
  // scan with a shape no person has (a needle fitted to a line). The default is [-3, 3], three
  // standard deviations of a statistical model and twice the procedural body's sampled range. An end
  // may be infinite, where the shape never stops changing.
  struct ShapeRange {
    double lo = -3.0, hi = 3.0;
  };
  virtual std::vector<ShapeRange> shape_parameter_ranges() const;

  // The shaped rest mesh and its joints. beta may be shorter than num_shape_parameters(); missing
  // entries are 0 (the mean shape). Throws tstn::InvalidInput when it is longer.
  virtual Vertices rest_vertices(const Eigen::VectorXd& beta) const = 0;
  virtual JointPositions joints(const Eigen::VectorXd& beta) const = 0;

  // The shaped and posed mesh. The default is plain linear blend skinning of rest_vertices(beta);
  // models with pose blend shapes (SMPL) override it.
  virtual Vertices posed_vertices(const Eigen::VectorXd& beta, const Pose& pose) const;

  Mesh rest_mesh(const Eigen::VectorXd& beta) const { return {rest_vertices(beta), faces()}; }
  Mesh posed_mesh(const Eigen::VectorXd& beta, const Pose& pose) const {
    return {posed_vertices(beta, pose), faces()};
  }

 protected:
  // Throws tstn::InvalidInput when beta has more entries than the model has parameters.
  void check_beta(const Eigen::VectorXd& beta) const;
};

// Dominant-joint labels of a weight matrix (ties go to the lower joint index).
std::vector<int> dominant_joints(const SkinWeights& W);

}  // namespace tstn::geometry
