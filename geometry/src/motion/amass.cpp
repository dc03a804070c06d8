#include "tstn/geometry/motion/amass.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "tstn/geometry/bodies/smpl_body.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/npz.h"

namespace tstn::geometry {
namespace {

// The SMPL kinematic tree: the 22 body joints, then hands or fingers.
std::vector<int> smpl_parents(int J) {
  std::vector<int> p = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
  if (J == 24) {
    p.push_back(20);
    p.push_back(21);
  } else if (J == 52 || J == 55) {
    if (J == 55) p.insert(p.end(), {15, 15, 15});  // jaw and eyes on the head
    for (int wrist : {20, 21}) {
      for (int finger = 0; finger < 5; ++finger) {
        const int base = static_cast<int>(p.size());
        p.push_back(wrist);
        p.push_back(base);
        p.push_back(base + 1);
      }
    }
  }
  return p;
}

// An SMPL-like T-pose (zero rotations), Y up, facing +Z, metres: approximate proportions of an
// adult, not the SMPL model's own joints. Retargeting uses its bone directions and leg length, so
// a motion needs no model file to drive another body.
JointPositions smpl_template_joints(const std::vector<int>& parents) {
  const int J = static_cast<int>(parents.size());
  JointPositions P = JointPositions::Zero(J, 3);
  const double body[22][3] = {
      {0, 0, 0},          {0.07, -0.09, 0},   {-0.07, -0.09, 0},  {0, 0.11, -0.01},   {0.10, -0.47, 0},
      {-0.10, -0.47, 0},  {0, 0.24, 0},       {0.10, -0.87, -0.03}, {-0.10, -0.87, -0.03}, {0, 0.30, 0.01},
      {0.11, -0.93, 0.10}, {-0.11, -0.93, 0.10}, {0, 0.52, -0.01}, {0.07, 0.44, 0},    {-0.07, 0.44, 0},
      {0, 0.62, 0.04},    {0.17, 0.46, -0.01}, {-0.17, 0.46, -0.01}, {0.43, 0.46, -0.02}, {-0.43, 0.46, -0.02},
      {0.68, 0.46, -0.01}, {-0.68, 0.46, -0.01}};
  for (int j = 0; j < std::min(J, 22); ++j) P.row(j) << body[j][0], body[j][1], body[j][2];
  // Beyond the body: hands and finger joints 3 cm apart along the arm, spread across the palm;
  // the jaw and eyes in front of the head.
  for (int j = 22; j < J; ++j) {
    const int p = parents[static_cast<std::size_t>(j)];
    if (p == 15) {
      P.row(j) = P.row(15) + (j == 22 ? Eigen::RowVector3d(0, -0.05, 0.06) : Eigen::RowVector3d(j == 23 ? 0.03 : -0.03, 0.03, 0.08));
      continue;
    }
    const double side = P(p, 0) > 0 ? 1.0 : -1.0;
    const double spread = p == 20 || p == 21 ? 0.02 * ((j - 22) / 3 % 5 - 2) : 0.0;  // a finger's first joint
    P.row(j) = P.row(p) + Eigen::RowVector3d(side * 0.03, 0, spread);
  }
  return P;
}

}  // namespace

Motion smpl_template_motion(int num_joints) {
  const std::vector<int> parents = smpl_parents(num_joints);
  if (static_cast<int>(parents.size()) != num_joints) {
    throw InvalidInput(std::to_string(num_joints) + " joints; expected 24 (SMPL), 52 (SMPL+H) or 55 (SMPL-X)");
  }
  Motion m;
  m.skeleton.names = smpl_joint_names(num_joints);
  m.skeleton.parents = parents;
  m.end_sites.assign(static_cast<std::size_t>(num_joints), std::nullopt);
  m.offsets = offsets_from_joints(m.skeleton, smpl_template_joints(parents));
  return m;
}

Motion read_amass(const std::filesystem::path& path, const AmassReadOptions& options) {
  const NpzFile npz(path);
  const std::string file = path.string();
  const Eigen::MatrixXd rate = npz.matrix("mocap_framerate", 1, 1);
  if (!(rate(0, 0) > 0) || !std::isfinite(rate(0, 0))) throw InvalidInput("'mocap_framerate' must be positive", {file});
  const std::int64_t max_rows =
      options.max_seconds > 0 ? static_cast<std::int64_t>(std::min(std::ceil(options.max_seconds * rate(0, 0)) + 2, 1e15)) : -1;
  const Eigen::MatrixXd poses = npz.matrix("poses", -1, -1, max_rows);
  if (poses.cols() % 3 != 0 || poses.cols() < 66) {
    throw InvalidInput("'poses' has " + std::to_string(poses.cols()) + " columns, expected 3 per joint (72, 156 or 165)",
                       {file});
  }
  const Eigen::Index T = poses.rows();
  const Eigen::MatrixXd trans = npz.matrix("trans", T, 3, max_rows);
  const int J = static_cast<int>(poses.cols() / 3);
  Motion m;
  try {
    m = smpl_template_motion(J);
  } catch (const InvalidInput& e) {
    throw InvalidInput("'poses' has " + e.reason(), {file});
  }
  m.source = file;
  m.fps = rate(0, 0);
  if (options.body) {
    if (options.body->skeleton().size() != J) {
      throw InvalidInput("the motion has " + std::to_string(J) + " joints but the body model " +
                         std::to_string(options.body->skeleton().size()), {file});
    }
    Eigen::VectorXd beta;
    if (npz.contains("betas")) {
      const Eigen::MatrixXd b = npz.matrix("betas", -1, 1);
      beta = b.col(0).head(std::min<Eigen::Index>(b.rows(), options.body->num_shape_parameters()));
    }
    m.offsets = offsets_from_joints(m.skeleton, options.body->joints(beta));
  }
  const Eigen::Matrix3d up = options.z_up ? Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix()
                                          : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d root = m.offsets.row(0).transpose();
  for (Eigen::Index t = 0; t < T; ++t) {
    Pose p = Pose::identity(J);
    for (int j = 0; j < J; ++j) {
      const Eigen::Vector3d aa = poses.row(t).segment<3>(3 * j).transpose();
      const double angle = aa.norm();
      p.rotations[static_cast<std::size_t>(j)] =
          angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, aa / angle)) : Eigen::Quaterniond::Identity();
    }
    // Turning the whole posed body about the origin: R (x - P0) about the root, and the root itself
    // moved to R (P0 + t).
    p.rotations[0] = Eigen::Quaterniond(up) * p.rotations[0];
    p.translation = up * (root + trans.row(t).transpose()) - root;
    m.frames.push_back(std::move(p));
  }
  m.validate();
  return m;
}

}  // namespace tstn::geometry
