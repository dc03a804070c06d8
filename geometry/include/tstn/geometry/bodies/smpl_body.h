// SMPL, SMPL+H and SMPL-X body models (Loper et al. 2015) from an .npz in the layout AMASS ships:
// v_template (N,3), shapedirs (N,3,B), posedirs (N,3,9(J-1)), J_regressor (J,N), weights (N,J),
// kintree_table (2,J), f (F,3). Shape and pose blend shapes, then linear blend skinning:
//   v_shaped = T + S beta,  J = R v_shaped,  v_posed = v_shaped + P (vec(R_j) - vec(I))_{j>0}
// Users bring their own licensed model; tests build a small synthetic one in exactly this layout.
#pragma once

#include <filesystem>
#include <memory>

#include "tstn/geometry/bodies/body_model.h"

namespace tstn::geometry {

class SmplBody final : public BodyModel {
 public:
  // Throws tstn::IoError for a missing file and tstn::InvalidInput naming the key and the expected
  // shape for a missing or misshapen array.
  explicit SmplBody(const std::filesystem::path& npz);
  ~SmplBody() override;

  std::string name() const override { return "smpl"; }
  const Skeleton& skeleton() const override;
  const Faces& faces() const override;
  Eigen::Index num_vertices() const override;
  const SkinWeights& skin_weights() const override;
  const std::vector<int>& part_labels() const override;
  std::vector<std::string> shape_parameter_names() const override;
  Vertices rest_vertices(const Eigen::VectorXd& beta) const override;
  JointPositions joints(const Eigen::VectorXd& beta) const override;
  // With pose blend shapes.
  Vertices posed_vertices(const Eigen::VectorXd& beta, const Pose& pose) const override;

 private:
  struct Data;
  std::unique_ptr<Data> data_;
};

// Joint names of the SMPL family for 24 (SMPL), 52 (SMPL+H) and 55 (SMPL-X) joints; "joint_K"
// for other counts.
std::vector<std::string> smpl_joint_names(int num_joints);

}  // namespace tstn::geometry
