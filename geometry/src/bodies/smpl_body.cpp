#include "tstn/geometry/bodies/smpl_body.h"

#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/npz.h"

namespace tstn::geometry {

std::vector<std::string> smpl_joint_names(int num_joints) {
  static const std::vector<std::string> body = {
      "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2", "left_ankle",
      "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar", "right_collar", "head",
      "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist"};
  std::vector<std::string> names;
  auto fingers = [&names](const char* side) {
    for (const char* f : {"index", "middle", "pinky", "ring", "thumb"}) {
      for (int k = 1; k <= 3; ++k) names.push_back(std::string(side) + "_" + f + std::to_string(k));
    }
  };
  if (num_joints == 24) {
    names = body;
    names.push_back("left_hand");
    names.push_back("right_hand");
  } else if (num_joints == 52) {
    names = body;
    fingers("left");
    fingers("right");
  } else if (num_joints == 55) {
    names = body;
    names.insert(names.end(), {"jaw", "left_eye", "right_eye"});
    fingers("left");
    fingers("right");
  } else {
    for (int j = 0; j < num_joints; ++j) names.push_back("joint_" + std::to_string(j));
  }
  return names;
}

struct SmplBody::Data {
  Skeleton skeleton;
  Faces faces;
  Vertices v_template;         // N x 3
  Eigen::MatrixXd shapedirs;   // 3N x B, row 3v+k
  Eigen::MatrixXd posedirs;    // 3N x 9(J-1)
  Eigen::MatrixXd regressor;   // J x N
  SkinWeights weights;
  std::vector<int> labels;
};

SmplBody::SmplBody(const std::filesystem::path& path) : data_(std::make_unique<Data>()) {
  Data& d = *data_;
  const NpzFile npz(path);
  d.v_template = npz.matrix("v_template", -1, 3);
  const Eigen::Index N = d.v_template.rows();
  d.shapedirs = npz.tensor3("shapedirs", N, 3, -1);
  const Eigen::MatrixXd kintree = npz.matrix("kintree_table", 2, -1);
  const int J = static_cast<int>(kintree.cols());
  d.posedirs = npz.tensor3("posedirs", N, 3, 9 * (J - 1));
  d.regressor = npz.matrix("J_regressor", J, N);
  const Eigen::MatrixXd W = npz.matrix("weights", N, J);
  const Eigen::MatrixXd F = npz.matrix("f", -1, 3);

  d.skeleton.names = smpl_joint_names(J);
  for (int j = 0; j < J; ++j) {
    const double p = kintree(0, j);
    // The root's parent is stored as -1 or as 2^32 - 1.
    d.skeleton.parents.push_back(j == 0 || p < 0 || p >= J ? -1 : static_cast<int>(p));
  }
  d.skeleton.validate(path.string() + " kintree_table");
  d.faces.resize(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (F(f, k) < 0 || F(f, k) >= static_cast<double>(N)) {
        throw InvalidInput("'f' row " + std::to_string(f) + " uses vertex " + std::to_string(static_cast<long>(F(f, k))) +
                           " of " + std::to_string(N), {path.string()});
      }
      d.faces(f, k) = static_cast<int>(F(f, k));
    }
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (Eigen::Index v = 0; v < N; ++v) {
    const double sum = W.row(v).sum();
    if (!(sum > 0)) throw InvalidInput("'weights' row " + std::to_string(v) + " sums to " + std::to_string(sum), {path.string()});
    for (int j = 0; j < J; ++j) {
      if (W(v, j) > 0) triplets.emplace_back(static_cast<int>(v), j, W(v, j) / sum);
    }
  }
  d.weights.resize(N, J);
  d.weights.setFromTriplets(triplets.begin(), triplets.end());
  d.labels = dominant_joints(d.weights);
}

SmplBody::~SmplBody() = default;

const Skeleton& SmplBody::skeleton() const { return data_->skeleton; }
const Faces& SmplBody::faces() const { return data_->faces; }
Eigen::Index SmplBody::num_vertices() const { return data_->v_template.rows(); }
const SkinWeights& SmplBody::skin_weights() const { return data_->weights; }
const std::vector<int>& SmplBody::part_labels() const { return data_->labels; }

std::vector<std::string> SmplBody::shape_parameter_names() const {
  std::vector<std::string> names;
  for (Eigen::Index b = 0; b < data_->shapedirs.cols(); ++b) names.push_back("beta" + std::to_string(b));
  return names;
}

Vertices SmplBody::rest_vertices(const Eigen::VectorXd& beta) const {
  check_beta(beta);
  const Eigen::Index N = num_vertices();
  Eigen::VectorXd flat = Eigen::Map<const Eigen::VectorXd>(data_->v_template.data(), N * 3);
  if (beta.size() > 0) flat += data_->shapedirs.leftCols(beta.size()) * beta;
  return Eigen::Map<const Vertices>(flat.data(), N, 3);
}

JointPositions SmplBody::joints(const Eigen::VectorXd& beta) const {
  return data_->regressor * rest_vertices(beta);
}

Vertices SmplBody::posed_vertices(const Eigen::VectorXd& beta, const Pose& pose) const {
  const int J = data_->skeleton.size();
  if (static_cast<int>(pose.rotations.size()) != J) {
    throw InvalidInput("the pose has " + std::to_string(pose.rotations.size()) + " rotations for " + std::to_string(J) + " joints");
  }
  Vertices shaped = rest_vertices(beta);
  const JointPositions P = data_->regressor * shaped;
  // Pose blend shapes from the non-root joints' rotation matrices less the identity, row-major.
  Eigen::VectorXd feature(9 * (J - 1));
  for (int j = 1; j < J; ++j) {
    const Eigen::Matrix3d R = pose.rotations[static_cast<std::size_t>(j)].normalized().toRotationMatrix() - Eigen::Matrix3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) feature(9 * (j - 1) + 3 * r + c) = R(r, c);
    }
  }
  const Eigen::VectorXd offsets = data_->posedirs * feature;
  shaped += Eigen::Map<const Vertices>(offsets.data(), shaped.rows(), 3);
  return linear_blend_skinning(shaped, data_->skeleton, P, data_->weights, pose);
}

}  // namespace tstn::geometry
