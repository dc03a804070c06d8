#include "tstn/network/dataset/body_rig.h"

#include "tstn/geometry/bodies/joint_regressor.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/shape_basis.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"

namespace tstn::network {

SkinningRig body_rig(const geometry::BodyModel& body) {
  SkinningRig rig;
  rig.parents = body.skeleton().parents;
  rig.weights = Eigen::MatrixXd(body.skin_weights());
  // Rows normalised exactly, as the skinning uses them.
  for (Eigen::Index v = 0; v < rig.weights.rows(); ++v) rig.weights.row(v) /= rig.weights.row(v).sum();
  const geometry::JointRegressor regressor = geometry::fit_joint_regressor(body);
  log::debug("joint regressor: ", regressor.rms_error * 1000, " mm rms, ", regressor.max_error * 1000,
             " mm at most on held-out shapes");
  rig.joint_regressor = regressor.R;
  rig.template_rest = body.rest_vertices(Eigen::VectorXd::Zero(body.num_shape_parameters()));
  const geometry::ShapeBasis basis = geometry::fit_shape_basis(body);
  log::debug("shape basis: ", basis.basis.cols(), " directions, ", basis.rms_error * 1000, " mm rms, ",
             basis.max_error * 1000, " mm at most on held-out shapes");
  rig.shape_basis = basis.basis;
  rig.validate(body.num_vertices());
  return rig;
}

SkinningRig dataset_rig(const geometry::DatasetReader& reader) {
  const auto& spec = reader.spec();
  const auto body = geometry::load_body_model(spec.body, spec.decimate);
  if (body->num_vertices() != reader.num_vertices() || body->faces() != reader.faces()) {
    throw InvalidInput("the dataset's body (" + spec.body + ") no longer gives its template: " +
                           std::to_string(body->num_vertices()) + " vertices against the dataset's " +
                           std::to_string(reader.num_vertices()),
                       {}, "regenerate the dataset with this tstn, or point its manifest at the body it was made with");
  }
  return body_rig(*body);
}

}  // namespace tstn::network
