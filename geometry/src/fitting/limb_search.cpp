#include "tstn/geometry/fitting/limb_search.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "tstn/geometry/fitting/internal/correspondences.h"
#include "tstn/geometry/mesh/kd_tree.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/geometry/motion/joint_map.h"

namespace tstn::geometry {
namespace {

// Skinning of a subset of the template's vertices.
struct SampleSkinner {
  const BodyModel& body;
  std::vector<Eigen::Index> rows;
  Vertices rest;
  JointPositions joints;

  Vertices operator()(const Pose& pose, const Similarity& placement) const {
    const auto A = skinning_transforms(body.skeleton(), joints, pose);
    const SkinWeights& W = body.skin_weights();
    Vertices out(static_cast<Eigen::Index>(rows.size()), 3);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (SkinWeights::InnerIterator it(W, rows[k]); it; ++it) {
        v += it.value() * (A[static_cast<std::size_t>(it.col())] * rest.row(static_cast<Eigen::Index>(k)).transpose());
      }
      out.row(static_cast<Eigen::Index>(k)) = placement.apply(v).transpose();
    }
    return out;
  }
};

double truncated_chamfer(const Vertices& T, const Vertices& S, const KdTree& scan_tree, double cap) {
  const KdTree template_tree(T);
  double sum = 0.0;
  const double cap2 = cap * cap;
  for (Eigen::Index i = 0; i < T.rows(); ++i) sum += std::min(cap2, scan_tree.nearest(T.row(i).transpose()).squared_distance);
  for (Eigen::Index j = 0; j < S.rows(); ++j) sum += std::min(cap2, template_tree.nearest(S.row(j).transpose()).squared_distance);
  return sum / static_cast<double>(T.rows() + S.rows());
}

}  // namespace

Pose search_limbs(const BodyModel& body, const Eigen::VectorXd& beta, const Pose& start, const Similarity& placement,
                  const Scan& scan, const LimbSearchOptions& o) {
  const SkeletonAnchors a = find_anchors(body.skeleton());
  // Each limb root with the joint at the end of its bone.
  std::vector<std::pair<int, int>> limbs;
  for (int side = 0; side < 2; ++side) {
    limbs.emplace_back(a.thigh[side], a.shin[side]);
    limbs.emplace_back(a.shin[side], a.foot[side]);
    limbs.emplace_back(a.upper_arm[side], a.forearm[side]);
    limbs.emplace_back(a.forearm[side], a.hand[side]);
  }
  const Vertices all_rest = body.rest_vertices(beta);
  SampleSkinner skin{body, internal::even_samples(all_rest, o.samples), {}, body.joints(beta)};
  skin.rest.resize(static_cast<Eigen::Index>(skin.rows.size()), 3);
  for (std::size_t k = 0; k < skin.rows.size(); ++k) skin.rest.row(static_cast<Eigen::Index>(k)) = all_rest.row(skin.rows[k]);
  Vertices S(0, 3);
  {
    const auto pts = internal::even_samples(scan.points, o.samples);
    S.resize(static_cast<Eigen::Index>(pts.size()), 3);
    for (std::size_t k = 0; k < pts.size(); ++k) S.row(static_cast<Eigen::Index>(k)) = scan.points.row(pts[k]);
  }
  const KdTree scan_tree(S);
  const Mesh directions = make_icosphere(1);  // 42 unit directions
  Pose pose = start;
  double best = truncated_chamfer(skin(pose, placement), S, scan_tree, o.truncation);
  for (const auto& [joint, end] : limbs) {
    if (joint < 0 || end < 0) continue;
    const Eigen::Vector3d bone = (skin.joints.row(end) - skin.joints.row(joint)).transpose();
    if (bone.norm() < 1e-6) continue;
    Eigen::Quaterniond keep = pose.rotations[static_cast<std::size_t>(joint)];
    for (Eigen::Index d = 0; d < directions.V.rows(); ++d) {
      pose.rotations[static_cast<std::size_t>(joint)] = Eigen::Quaterniond::FromTwoVectors(bone, directions.V.row(d).transpose());
      const double score = truncated_chamfer(skin(pose, placement), S, scan_tree, o.truncation);
      if (score < best) {
        best = score;
        keep = pose.rotations[static_cast<std::size_t>(joint)];
      }
    }
    pose.rotations[static_cast<std::size_t>(joint)] = keep;
  }
  return pose;
}

}  // namespace tstn::geometry
