#include "tstn/geometry/bodies/template_decimation.h"

#include <map>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/bodies/internal/cgal_mesh_ops.h"

namespace tstn::geometry {

Vertices DecimationMap::apply(const Vertices& V) const {
  if (V.rows() != source_vertices) {
    throw InvalidInput("the decimation map expects meshes of " + std::to_string(source_vertices) +
                       " vertices, got " + std::to_string(V.rows()));
  }
  Vertices out(corners.rows(), 3);
  for (Eigen::Index i = 0; i < corners.rows(); ++i) {
    out.row(i) = weights(i, 0) * V.row(corners(i, 0)) + weights(i, 1) * V.row(corners(i, 1)) +
                 weights(i, 2) * V.row(corners(i, 2));
  }
  return out;
}

MeshSequence DecimationMap::apply(const MeshSequence& sequence) const {
  MeshSequence out;
  out.F = faces;
  out.fps = sequence.fps;
  for (std::size_t t = 0; t < sequence.frames.size(); ++t) {
    try {
      out.frames.push_back(apply(sequence.frames[t]));
    } catch (const InvalidInput& e) {
      throw InvalidInput(e.reason(), {"", -1, static_cast<long>(t)}, e.hint());
    }
  }
  return out;
}

DecimationMap decimate_template(const Mesh& rest, int target_vertices) {
  if (target_vertices < 100 || target_vertices >= rest.V.rows()) {
    throw InvalidInput("cannot decimate a " + std::to_string(rest.V.rows()) + "-vertex template to " +
                       std::to_string(target_vertices) + " vertices", {},
                       "the target must lie in [100, #V)");
  }
  const Mesh small = internal::decimate_edge_collapse(rest, target_vertices);
  const internal::SurfacePoints on = internal::closest_surface_points(rest, small.V);
  DecimationMap map;
  map.faces = small.F;
  map.source_vertices = rest.V.rows();
  map.corners.resize(small.V.rows(), 3);
  map.weights = on.weights;
  for (Eigen::Index i = 0; i < small.V.rows(); ++i) map.corners.row(i) = rest.F.row(on.faces[static_cast<std::size_t>(i)]);
  return map;
}

DecimatedBody::DecimatedBody(BodyModel::ConstPtr source, int target_vertices) : source_(std::move(source)) {
  map_ = decimate_template(source_->rest_mesh(Eigen::VectorXd()), target_vertices);
  // Skin weights blend like positions: w_i = sum_k b_k w_{corner k}.
  const SkinWeights& W = source_->skin_weights();
  std::vector<Eigen::Triplet<double>> triplets;
  for (Eigen::Index i = 0; i < map_.num_vertices(); ++i) {
    std::map<int, double> row;
    for (int k = 0; k < 3; ++k) {
      for (SkinWeights::InnerIterator it(W, map_.corners(i, k)); it; ++it) {
        row[static_cast<int>(it.col())] += map_.weights(i, k) * it.value();
      }
    }
    for (const auto& [j, w] : row) {
      if (w > 0) triplets.emplace_back(static_cast<int>(i), j, w);
    }
  }
  weights_.resize(map_.num_vertices(), W.cols());
  weights_.setFromTriplets(triplets.begin(), triplets.end());
  labels_ = dominant_joints(weights_);
}

Vertices DecimatedBody::rest_vertices(const Eigen::VectorXd& beta) const {
  return map_.apply(source_->rest_vertices(beta));
}

Vertices DecimatedBody::posed_vertices(const Eigen::VectorXd& beta, const Pose& pose) const {
  return map_.apply(source_->posed_vertices(beta, pose));
}

}  // namespace tstn::geometry
