#include "tstn/geometry/bodies/procedural_body.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

#include "tstn/geometry/core/error.h"
#include "marching_tetrahedra.h"
#include "tstn/geometry/bodies/internal/cgal_mesh_ops.h"
#include "tstn/geometry/mesh/normals.h"
#include "tstn/geometry/mesh/vertex_adjacency.h"

namespace tstn::geometry {
namespace {

using Vec3 = Eigen::Vector3d;

struct JointSpec {
  const char* name;
  int parent;
  Vec3 position;  // rest, metres
  Vec3 tail;      // end of the bone that this joint rotates (for the bone axis and its length)
};

// A 21-joint T-pose skeleton, Y up, facing +Z, the body's left on +X, feet on y = 0.
std::vector<JointSpec> joint_specs() {
  std::vector<JointSpec> j = {
      {"pelvis", -1, {0, 0.95, 0}, {0, 1.08, 0}},
      {"spine", 0, {0, 1.08, 0}, {0, 1.25, -0.005}},
      {"chest", 1, {0, 1.25, -0.005}, {0, 1.47, -0.01}},
      {"neck", 2, {0, 1.47, -0.01}, {0, 1.57, 0}},
      {"head", 3, {0, 1.57, 0}, {0, 1.76, 0.01}},
  };
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l_" : "r_";
    const int base = static_cast<int>(j.size());
    j.push_back({nullptr, 2, {s * 0.03, 1.42, -0.01}, {s * 0.19, 1.43, -0.02}});
    j.push_back({nullptr, base, {s * 0.19, 1.43, -0.02}, {s * 0.46, 1.43, -0.02}});
    j.push_back({nullptr, base + 1, {s * 0.46, 1.43, -0.02}, {s * 0.71, 1.43, -0.01}});
    j.push_back({nullptr, base + 2, {s * 0.71, 1.43, -0.01}, {s * 0.89, 1.43, -0.01}});
  }
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    const int base = static_cast<int>(j.size());
    j.push_back({nullptr, 0, {s * 0.10, 0.92, 0}, {s * 0.10, 0.50, 0.01}});
    j.push_back({nullptr, base, {s * 0.10, 0.50, 0.01}, {s * 0.10, 0.085, -0.02}});
    j.push_back({nullptr, base + 1, {s * 0.10, 0.085, -0.02}, {s * 0.10, 0.02, 0.11}});
    j.push_back({nullptr, base + 2, {s * 0.10, 0.02, 0.11}, {s * 0.10, 0.02, 0.18}});
  }
  return j;
}

const char* const kJointNames[21] = {
    "pelvis",     "spine",   "chest",   "neck",    "head",    "l_clavicle", "l_shoulder",
    "l_elbow",    "l_wrist", "r_clavicle", "r_shoulder", "r_elbow", "r_wrist", "l_hip",
    "l_knee",     "l_ankle", "l_toe",   "r_hip",   "r_knee",  "r_ankle",    "r_toe"};

enum Joint {
  kPelvis = 0, kSpine, kChest, kNeck, kHead, kLClavicle, kLShoulder, kLElbow, kLWrist,
  kRClavicle, kRShoulder, kRElbow, kRWrist, kLHip, kLKnee, kLAnkle, kLToe, kRHip, kRKnee,
  kRAnkle, kRToe, kNumJoints
};

// One piece of the implicit body: a round cone (capsule with two radii) or an ellipsoid, owned by
// the joint whose bone it moves with.
struct Primitive {
  bool ellipsoid;
  Vec3 a, b;        // capsule ends, or ellipsoid centre (a) and radii (b)
  double ra, rb;    // capsule radii at a and b
  int joint;

  double distance(const Vec3& p) const {
    if (ellipsoid) {
      const Vec3 q = (p - a).cwiseQuotient(b);
      return (q.norm() - 1.0) * b.minCoeff();
    }
    const Vec3 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * ab)).norm() - (ra + t * (rb - ra));
  }
};

std::vector<Primitive> primitives(const std::vector<JointSpec>& J) {
  auto capsule = [](Vec3 a, Vec3 b, double ra, double rb, int joint) {
    return Primitive{false, a, b, ra, rb, joint};
  };
  auto ellipsoid = [](Vec3 c, Vec3 r, int joint) { return Primitive{true, c, r, 0, 0, joint}; };
  std::vector<Primitive> p = {
      ellipsoid({0, 1.31, 0}, {0.16, 0.15, 0.105}, kChest),
      ellipsoid({0, 1.12, 0.005}, {0.135, 0.13, 0.095}, kSpine),      // abdomen
      ellipsoid({0, 0.95, -0.005}, {0.16, 0.11, 0.105}, kPelvis),
      ellipsoid({0.075, 0.90, -0.055}, {0.085, 0.09, 0.075}, kPelvis),   // buttocks
      ellipsoid({-0.075, 0.90, -0.055}, {0.085, 0.09, 0.075}, kPelvis),
      capsule({0, 1.42, -0.01}, {0, 1.58, 0}, 0.060, 0.052, kNeck),
      ellipsoid({0, 1.665, 0.01}, {0.08, 0.105, 0.097}, kHead),
      ellipsoid({0, 1.605, 0.035}, {0.06, 0.05, 0.062}, kHead),       // jaw
  };
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    const int clav = side == 0 ? kLClavicle : kRClavicle;
    const Vec3 shoulder = J[clav + 1].position, elbow = J[clav + 2].position,
               wrist = J[clav + 3].position;
    p.push_back(capsule({0, 1.40, -0.015}, {s * 0.17, 1.42, -0.02}, 0.065, 0.055, clav));
    p.push_back(capsule(shoulder, elbow, 0.048, 0.038, clav + 1));
    p.push_back(capsule(elbow, wrist, 0.037, 0.027, clav + 2));
    p.push_back(ellipsoid(wrist + Vec3(s * 0.085, -0.005, 0.0), {0.085, 0.022, 0.045}, clav + 3));
    p.push_back(capsule(wrist + Vec3(s * 0.03, -0.005, 0.03), wrist + Vec3(s * 0.08, -0.01, 0.065),
                        0.014, 0.011, clav + 3));  // thumb
    const int hip = side == 0 ? kLHip : kRHip;
    const Vec3 knee = J[hip + 1].position, ankle = J[hip + 1 + 1].position;
    p.push_back(capsule({s * 0.10, 0.90, 0}, knee, 0.075, 0.052, hip));
    p.push_back(capsule(knee, ankle + Vec3(0, 0.02, 0), 0.050, 0.034, hip + 1));
    p.push_back(ellipsoid({s * 0.10, 0.36, -0.025}, {0.045, 0.10, 0.045}, hip + 1));  // calf
    p.push_back(ellipsoid({s * 0.10, 0.045, 0.03}, {0.042, 0.04, 0.10}, hip + 2));    // foot
    p.push_back(ellipsoid({s * 0.10, 0.03, 0.13}, {0.045, 0.028, 0.05}, hip + 3));    // toes
  }
  return p;
}

// Polynomial smooth minimum (Quilez): blends surfaces within `k` of each other.
double smooth_min(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1.0 - h);
}

// The first kTorsoPieces primitives (trunk, neck and head) blend widely into one smooth body; limbs
// join it with a narrower blend so that they keep their shape.
constexpr std::size_t kTorsoPieces = 8;
constexpr double kTorsoBlend = 0.06;  // metres
constexpr double kLimbBlend = 0.02;   // metres

double body_field(const std::vector<Primitive>& prims, const Vec3& p) {
  double d = prims.front().distance(p);
  for (std::size_t i = 1; i < prims.size(); ++i) {
    d = smooth_min(d, prims[i].distance(p), i < kTorsoPieces ? kTorsoBlend : kLimbBlend);
  }
  return d;
}

// Moves each vertex onto the zero set with a few Newton steps along the numerical gradient.
void project_to_surface(const std::vector<Primitive>& prims, Vertices& V) {
  const double h = 1e-4;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    Vec3 p = V.row(v).transpose();
    for (int it = 0; it < 4; ++it) {
      const double f = body_field(prims, p);
      if (std::abs(f) < 1e-7) break;
      Vec3 g;
      for (int k = 0; k < 3; ++k) {
        Vec3 e = Vec3::Zero();
        e(k) = h;
        g(k) = (body_field(prims, p + e) - body_field(prims, p - e)) / (2 * h);
      }
      const double g2 = g.squaredNorm();
      if (g2 < 1e-12) break;
      p -= f * g / g2;
    }
    V.row(v) = p.transpose();
  }
}

double gaussian(double d, double sigma) { return std::exp(-0.5 * (d * d) / (sigma * sigma)); }

}  // namespace

struct ProceduralBody::Data {
  Skeleton skeleton;
  std::vector<JointSpec> joints;
  Mesh rest;              // the template at beta = 0
  Vertices rest_normals;  // its vertex normals, for normal offsets
  SkinWeights weights;
  std::vector<int> labels;
  double ground = 0.0;    // the template's lowest y
};

namespace {

// The template: the field's zero level set polygonised, remeshed to about the target count and
// projected back onto the surface. `edge` gets the remeshing's target edge length.
Mesh template_mesh(const std::vector<Primitive>& prims, int target_vertices, double& edge) {
  const auto field = [&prims](const Vec3& p) { return body_field(prims, p); };
  // The grid follows the edge length the target count needs over a typical body's ~1.9 m^2; the
  // remeshing then uses the polygonised surface's own area: an equilateral mesh of V vertices has
  // F = 2V triangles of area sqrt(3)/4 L^2 each.
  const double typical_edge = std::sqrt(2.0 * 1.9 / (std::sqrt(3.0) * target_vertices));
  const double spacing = std::clamp(typical_edge / 2.5, 0.005, 0.012);
  const Mesh raw = internal::largest_component(internal::marching_tetrahedra(
      field, Vec3(-1.0, -0.03, -0.22), Vec3(1.0, 1.80, 0.27), spacing));
  // CGAL's isotropic remeshing gives about 17% more vertices than that ideal; a count still more
  // than 4% off is corrected by one more pass.
  const double area = face_areas(raw.V, raw.F).sum();
  edge = std::sqrt(2.0 * area * 1.17 / (std::sqrt(3.0) * target_vertices));
  Mesh mesh = internal::isotropic_remesh(raw, edge, 3);
  const double ratio = static_cast<double>(mesh.V.rows()) / target_vertices;
  if (std::abs(ratio - 1.0) > 0.04) {
    edge *= std::sqrt(ratio);
    mesh = internal::isotropic_remesh(raw, edge, 3);
  }
  project_to_surface(prims, mesh.V);
  return mesh;
}

// Skinning: each vertex starts fully bound to the joint of the primitive it lies on, then the
// weights diffuse over the surface (not through space, so the thighs do not bind to each other)
// across a band of about 5 cm around each joint. `edge` is the mesh's edge length.
Eigen::MatrixXd diffused_weights(const Mesh& rest, const std::vector<Primitive>& prims, double edge) {
  const Eigen::Index nv = rest.V.rows();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(nv, kNumJoints);
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Vec3 p = rest.V.row(v).transpose();
    double best = 1e9;
    int owner = 0;
    for (const Primitive& q : prims) {
      const double dist = q.distance(p);
      if (dist < best) {
        best = dist;
        owner = q.joint;
      }
    }
    W(v, owner) = 1.0;
  }
  const auto adjacency = vertex_adjacency(rest.F, nv);
  const int iterations = std::clamp(static_cast<int>(std::ceil(2.0 * std::pow(0.05 / edge, 2))), 3, 80);
  Eigen::MatrixXd next(nv, kNumJoints);
  for (int it = 0; it < iterations; ++it) {
    for (Eigen::Index v = 0; v < nv; ++v) {
      Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(kNumJoints);
      for (int w : adjacency[static_cast<std::size_t>(v)]) mean += W.row(w);
      mean /= std::max<std::size_t>(1, adjacency[static_cast<std::size_t>(v)].size());
      next.row(v) = 0.5 * W.row(v) + 0.5 * mean;
    }
    W.swap(next);
  }
  return W;
}

// The four largest weights per vertex, renormalised.
SkinWeights sparse_weights(const Eigen::MatrixXd& W) {
  const Eigen::Index nv = W.rows();
  std::vector<Eigen::Triplet<double>> triplets;
  for (Eigen::Index v = 0; v < nv; ++v) {
    std::array<int, kNumJoints> order;
    for (int j = 0; j < kNumJoints; ++j) order[static_cast<std::size_t>(j)] = j;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return W(v, a) > W(v, b); });
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) sum += W(v, order[static_cast<std::size_t>(k)]);
    for (int k = 0; k < 4; ++k) {
      const int j = order[static_cast<std::size_t>(k)];
      if (W(v, j) > 1e-4 * sum) triplets.emplace_back(static_cast<int>(v), j, W(v, j));
    }
  }
  SkinWeights weights(nv, kNumJoints);
  weights.setFromTriplets(triplets.begin(), triplets.end());
  for (Eigen::Index v = 0; v < nv; ++v) {
    const double sum = weights.row(v).sum();
    for (SkinWeights::InnerIterator it(weights, v); it; ++it) it.valueRef() /= sum;
  }
  return weights;
}

}  // namespace

ProceduralBody::ProceduralBody(const ProceduralBodyOptions& options) : data_(std::make_unique<Data>()) {
  if (options.target_vertices < 500 || options.target_vertices > 15000) {
    throw InvalidInput("the procedural body's resolution must lie in [500, 15000] vertices, got " +
                       std::to_string(options.target_vertices));
  }
  Data& d = *data_;
  d.joints = joint_specs();
  d.skeleton = procedural_skeleton();
  const std::vector<Primitive> prims = primitives(d.joints);
  double edge = 0.0;
  d.rest = template_mesh(prims, options.target_vertices, edge);
  d.rest_normals = vertex_normals(d.rest.V, d.rest.F);
  d.ground = d.rest.V.col(1).minCoeff();
  d.weights = sparse_weights(diffused_weights(d.rest, prims, edge));
  d.labels = dominant_joints(d.weights);
}

ProceduralBody::~ProceduralBody() = default;

Skeleton procedural_skeleton() {
  const std::vector<JointSpec> joints = joint_specs();
  Skeleton skeleton;
  for (int j = 0; j < kNumJoints; ++j) {
    skeleton.names.emplace_back(kJointNames[j]);
    skeleton.parents.push_back(joints[static_cast<std::size_t>(j)].parent);
  }
  skeleton.validate("procedural body");
  return skeleton;
}

JointPositions procedural_rest_joints() {
  const std::vector<JointSpec> joints = joint_specs();
  JointPositions P(kNumJoints, 3);
  for (int j = 0; j < kNumJoints; ++j) P.row(j) = joints[static_cast<std::size_t>(j)].position.transpose();
  return P;
}

const Skeleton& ProceduralBody::skeleton() const { return data_->skeleton; }
const Faces& ProceduralBody::faces() const { return data_->rest.F; }
Eigen::Index ProceduralBody::num_vertices() const { return data_->rest.V.rows(); }
const SkinWeights& ProceduralBody::skin_weights() const { return data_->weights; }
const std::vector<int>& ProceduralBody::part_labels() const { return data_->labels; }

std::vector<std::string> ProceduralBody::shape_parameter_names() const {
  return {"height", "leg_length", "arm_length", "shoulder_width", "hip_width",
          "girth",  "belly",      "chest",      "muscularity",    "head_size"};
}

namespace {

// The shape of one bone: scale lambda along its axis, world-axis scale rho across it, and a
// muscle bulge that peaks mid-bone.
struct BoneShape {
  double along = 1.0;
  Vec3 across = Vec3::Ones();
  double bulge = 0.0;
};

struct ShapedBody {
  Vertices V;
  JointPositions P;
};

// Each bone's shape for the parameters beta (any length up to kNumParameters; the rest are 0).
std::vector<BoneShape> bone_shapes(const Eigen::VectorXd& beta_in) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(ProceduralBody::kNumParameters);
  beta.head(beta_in.size()) = beta_in;
  auto b = [&beta](int i) { return beta(i); };
  std::vector<BoneShape> bone(kNumJoints);
  const double H = 1.0 + 0.06 * b(ProceduralBody::kHeight);
  for (auto& s : bone) {
    s.along = H;
    s.across = Vec3::Constant(H);
  }
  for (int j : {kLHip, kLKnee, kRHip, kRKnee}) bone[j].along *= 1.0 + 0.08 * b(ProceduralBody::kLegLength);
  for (int j : {kLShoulder, kLElbow, kLWrist, kRShoulder, kRElbow, kRWrist}) {
    bone[j].along *= 1.0 + 0.08 * b(ProceduralBody::kArmLength);
  }
  for (int j : {kLClavicle, kRClavicle}) bone[j].along *= 1.0 + 0.2 * b(ProceduralBody::kShoulderWidth);
  bone[kPelvis].across.x() *= 1.0 + 0.1 * b(ProceduralBody::kHipWidth);
  const double girth = b(ProceduralBody::kGirth);
  for (int j : {kPelvis, kSpine, kChest}) {
    bone[j].across.x() *= 1.0 + 0.10 * girth;
    bone[j].across.z() *= 1.0 + 0.12 * girth;
  }
  for (int j : {kNeck, kLClavicle, kRClavicle}) bone[j].across *= 1.0 + 0.05 * girth;
  for (int j : {kLShoulder, kLElbow, kRShoulder, kRElbow, kLHip, kLKnee, kRHip, kRKnee}) {
    bone[j].across *= 1.0 + 0.07 * girth;
    bone[j].bulge = 0.12 * b(ProceduralBody::kMuscularity);
  }
  bone[kHead].along *= 1.0 + 0.08 * b(ProceduralBody::kHeadSize);
  bone[kHead].across *= 1.0 + 0.08 * b(ProceduralBody::kHeadSize);
  return bone;
}

// Each bone's frame (unit axis and length at rest) and linear map lambda a a^T + diag(rho) (I - a a^T).
struct BoneMaps {
  std::vector<Vec3> axis;
  std::vector<double> length;
  std::vector<Eigen::Matrix3d> M;
};

BoneMaps bone_maps(const std::vector<JointSpec>& J, const std::vector<BoneShape>& bone) {
  BoneMaps out{std::vector<Vec3>(kNumJoints), std::vector<double>(kNumJoints), std::vector<Eigen::Matrix3d>(kNumJoints)};
  for (int j = 0; j < kNumJoints; ++j) {
    const Vec3 d = J[j].tail - J[j].position;
    out.length[j] = d.norm();
    out.axis[j] = d / out.length[j];
    const Eigen::Matrix3d along = out.axis[j] * out.axis[j].transpose();
    out.M[j] = bone[j].along * along + bone[j].across.asDiagonal() * (Eigen::Matrix3d::Identity() - along);
  }
  return out;
}

ShapedBody shape_body(const Mesh& rest, const Vertices& normals, const SkinWeights& W,
                      const std::vector<JointSpec>& J, double ground, const Eigen::VectorXd& beta_in) {
  const std::vector<BoneShape> bone = bone_shapes(beta_in);
  const BoneMaps maps = bone_maps(J, bone);
  JointPositions P(kNumJoints, 3);
  P.row(0) = J[0].position.transpose();
  for (int j = 1; j < kNumJoints; ++j) {
    const int p = J[j].parent;
    P.row(j) = P.row(p) + (maps.M[p] * (J[j].position - J[p].position)).transpose();
  }

  const double belly = beta_in.size() > ProceduralBody::kBelly ? std::max(-1.0, beta_in(ProceduralBody::kBelly)) : 0.0;
  const double chest = beta_in.size() > ProceduralBody::kChest ? std::max(-1.0, beta_in(ProceduralBody::kChest)) : 0.0;
  Vertices V(rest.V.rows(), 3);
  for (Eigen::Index v = 0; v < rest.V.rows(); ++v) {
    Vec3 u = rest.V.row(v).transpose();
    const Vec3 n = normals.row(v).transpose();
    const double front = std::max(0.0, n.z());
    if (belly != 0.0) u += 0.035 * belly * front * gaussian((u - Vec3(0, 1.06, 0.09)).norm(), 0.09) * n;
    if (chest != 0.0) {
      const double g = gaussian((u - Vec3(0.075, 1.30, 0.09)).norm(), 0.06) +
                       gaussian((u - Vec3(-0.075, 1.30, 0.09)).norm(), 0.06);
      u += 0.022 * chest * front * g * n;
    }
    Vec3 out = Vec3::Zero();
    for (SkinWeights::InnerIterator it(W, v); it; ++it) {
      const int j = static_cast<int>(it.col());
      const Vec3 r = u - J[j].position;
      Vec3 mapped = maps.M[j] * r;
      if (bone[j].bulge != 0.0) {
        const double s = std::clamp(r.dot(maps.axis[j]) / maps.length[j], 0.0, 1.0);
        const Vec3 radial = mapped - mapped.dot(maps.axis[j]) * maps.axis[j];
        mapped += bone[j].bulge * std::sin(M_PI * s) * radial;
      }
      out += it.value() * (P.row(j).transpose() + mapped);
    }
    V.row(v) = out.transpose();
  }
  // Stand on the ground: the lowest point stays where the template's is.
  const double shift = ground - V.col(1).minCoeff();
  V.col(1).array() += shift;
  P.col(1).array() += shift;
  return {std::move(V), std::move(P)};
}

}  // namespace

Vertices ProceduralBody::rest_vertices(const Eigen::VectorXd& beta) const {
  check_beta(beta);
  return shape_body(data_->rest, data_->rest_normals, data_->weights, data_->joints, data_->ground, beta).V;
}

JointPositions ProceduralBody::joints(const Eigen::VectorXd& beta) const {
  check_beta(beta);
  return shape_body(data_->rest, data_->rest_normals, data_->weights, data_->joints, data_->ground, beta).P;
}

}  // namespace tstn::geometry
