// Template decimation with a fixed correspondence (docs/design.md, Body models): a body's rest template
// is simplified once by edge collapse, and each kept vertex is stored as barycentric coordinates on
// a triangle of the original surface. Any shaped or posed full-resolution mesh then maps to the
// decimated topology exactly and cheaply. A DecimatedBody wraps any BodyModel this way.
#pragma once

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::geometry {

struct DecimationMap {
  Faces faces;                // the decimated triangles
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> corners;     // #v by 3 source vertex ids
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> weights;  // #v by 3, rows sum to 1
  Eigen::Index source_vertices = 0;

  Eigen::Index num_vertices() const { return corners.rows(); }
  // V  #source by 3 -> #v by 3. Throws tstn::InvalidInput for another vertex count.
  Vertices apply(const Vertices& V) const;
  MeshSequence apply(const MeshSequence& sequence) const;
};

// Decimates `rest` (closed and manifold) to at most `target_vertices` vertices and projects each
// kept vertex onto the original surface, so that apply(rest.V) is the decimated rest mesh.
// Throws tstn::InvalidInput when the target is below 100 or not below the input's count.
DecimationMap decimate_template(const Mesh& rest, int target_vertices);

class DecimatedBody final : public BodyModel {
 public:
  // Decimates `source`'s mean-shape template.
  DecimatedBody(BodyModel::ConstPtr source, int target_vertices);

  std::string name() const override { return source_->name(); }
  const Skeleton& skeleton() const override { return source_->skeleton(); }
  const Faces& faces() const override { return map_.faces; }
  Eigen::Index num_vertices() const override { return map_.num_vertices(); }
  const SkinWeights& skin_weights() const override { return weights_; }
  const std::vector<int>& part_labels() const override { return labels_; }
  std::vector<std::string> shape_parameter_names() const override { return source_->shape_parameter_names(); }
  std::vector<ShapeRange> shape_parameter_ranges() const override { return source_->shape_parameter_ranges(); }
  Vertices rest_vertices(const Eigen::VectorXd& beta) const override;
  JointPositions joints(const Eigen::VectorXd& beta) const override { return source_->joints(beta); }
  // The source's posed mesh, mapped: pose blend shapes and all carry over exactly.
  Vertices posed_vertices(const Eigen::VectorXd& beta, const Pose& pose) const override;

  const DecimationMap& map() const { return map_; }
  const BodyModel& source() const { return *source_; }

 private:
  BodyModel::ConstPtr source_;
  DecimationMap map_;
  SkinWeights weights_;
  std::vector<int> labels_;
};

}  // namespace tstn::geometry
