#include "tstn/geometry/fitting/body_model_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "tstn/geometry/core/log.h"
#include "tstn/geometry/core/median.h"
#include "tstn/geometry/fitting/internal/correspondences.h"
#include "tstn/geometry/fitting/limb_search.h"
#include "tstn/geometry/mesh/normals.h"
#include "tstn/geometry/motion/joint_map.h"

namespace tstn::geometry {
namespace {

using internal::PairRules;

constexpr double kMaxJointStep = 0.3;  // radians a joint may turn in one step

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Vector3d log_so3(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q.normalized());
  return aa.angle() * aa.axis();
}

// The model's state in the optimisation: shape, per-joint rotation vectors (the root's stays as
// given) and the placement.
struct State {
  Eigen::VectorXd beta;
  std::vector<Eigen::Vector3d> phi;
  Eigen::Quaterniond root = Eigen::Quaterniond::Identity();
  Similarity placement;

  Pose pose() const {
    Pose p = Pose::identity(static_cast<int>(phi.size()));
    p.rotations[0] = root;
    for (std::size_t j = 1; j < phi.size(); ++j) p.rotations[j] = Eigen::Quaterniond(exp_so3(phi[j]));
    return p;
  }
};

// The body's vertices in model space for a state, by plain skinning (the optimisation's model).
struct Skinner {
  const BodyModel& body;
  Vertices rest;
  JointPositions joints;
  Eigen::VectorXd rest_beta;

  Vertices operator()(const State& s) {
    if (rest.rows() == 0 || rest_beta.size() != s.beta.size() || rest_beta != s.beta) {
      rest = body.rest_vertices(s.beta);
      joints = body.joints(s.beta);
      rest_beta = s.beta;
    }
    return linear_blend_skinning(rest, body.skeleton(), joints, body.skin_weights(), s.pose());
  }
};

// One residual row: sw * (n . sum_k b_k y_{v_k} - target), y the placed vertices.
struct Row {
  Eigen::Index v[3];
  double b[3];
  Eigen::Vector3d n;
  double target;
  double sw;
};

struct Problem {
  std::vector<Row> rows;
  double weight_sum = 0.0;  // the pairs' total weight: the energy is a weighted mean
};

void add_pair(Problem& p, const Eigen::Index v[3], const double b[3], const Eigen::Vector3d& target,
              const Eigen::Vector3d& normal, double w) {
  auto row = [&](const Eigen::Vector3d& n, double sw) {
    Row r{{v[0], v[1], v[2]}, {b[0], b[1], b[2]}, n, n.dot(target), sw};
    p.rows.push_back(r);
  };
  if (!normal.isZero()) row(normal, std::sqrt(w));
  const double pp = std::sqrt(0.1 * w);
  for (int k = 0; k < 3; ++k) row(Eigen::Vector3d::Unit(k), pp);
  p.weight_sum += w;
}

double row_value(const Row& r, const Vertices& Y) {
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) y += r.b[k] * Y.row(r.v[k]).transpose();
  return r.sw * (r.n.dot(y) - r.target);
}

// Each joint's prior weight: the extremity prior for feet and hands and everything below them.
std::vector<double> joint_priors(const Skeleton& skeleton, const BodyFitOptions& o) {
  const SkeletonAnchors a = find_anchors(skeleton);
  std::vector<char> extremity(static_cast<std::size_t>(skeleton.size()), 0);
  for (int side = 0; side < 2; ++side) {
    for (int j : {a.foot[side], a.toe[side], a.hand[side]}) {
      if (j >= 0) extremity[static_cast<std::size_t>(j)] = 1;
    }
  }
  for (int j = 1; j < skeleton.size(); ++j) {  // parents come first: one pass marks every descendant
    if (extremity[static_cast<std::size_t>(skeleton.parents[static_cast<std::size_t>(j)])]) extremity[static_cast<std::size_t>(j)] = 1;
  }
  std::vector<double> w(static_cast<std::size_t>(skeleton.size()), o.pose_prior);
  for (std::size_t j = 0; j < w.size(); ++j) {
    if (extremity[j]) w[j] = o.extremity_prior;
  }
  return w;
}

double prior_energy(const State& s, const BodyFitOptions& o, const std::vector<double>& joint_prior) {
  double e = o.shape_prior * s.beta.squaredNorm() + o.scale_prior * std::pow(std::log(s.placement.scale), 2);
  for (std::size_t j = 1; j < s.phi.size(); ++j) e += joint_prior[j] * s.phi[j].squaredNorm();
  return e;
}

double energy(const Problem& p, const Vertices& Y, const State& s, const BodyFitOptions& o, const std::vector<double>& joint_prior) {
  double e = 0.0;
  for (const Row& r : p.rows) e += row_value(r, Y) * row_value(r, Y);
  return e / std::max(p.weight_sum, 1e-12) + prior_energy(s, o, joint_prior);
}

// Welsch weights exp(-d^2 / 2 sigma^2), sigma = max(min_sigma, 2 x median distance).
double robust_sigma(const std::vector<internal::TemplateToScan>& a, const std::vector<internal::ScanToTemplate>& b, double floor) {
  std::vector<double> d;
  for (const auto& p : a) d.push_back(p.distance);
  for (const auto& p : b) d.push_back(p.distance);
  return d.empty() ? floor : std::max(floor, 2.0 * median(d));
}

double welsch(double d, double sigma) { return std::exp(-d * d / (2.0 * sigma * sigma)); }

Problem build_problem(const Vertices& Y, const Faces& F, const Scan& scan, const SurfaceSearch& search,
                      const std::vector<Eigen::Index>& tmpl, const std::vector<Eigen::Index>& pts, const BodyFitOptions& o,
                      double sigma_floor) {
  const Vertices N = vertex_normals(Y, F);
  PairRules rules;
  rules.max_normal_angle = o.max_normal_angle;
  rules.oriented = scan.oriented;
  const auto t2s = internal::pair_template_to_scan(Y, N, tmpl, search, rules);
  const auto s2t = internal::pair_scan_to_template(scan, pts, Mesh{Y, F}, rules);
  const double sigma = robust_sigma(t2s, s2t, sigma_floor);
  Problem p;
  for (const auto& c : t2s) {
    const Eigen::Index v[3] = {c.vertex, c.vertex, c.vertex};
    const double b[3] = {1.0, 0.0, 0.0};
    add_pair(p, v, b, c.target, c.normal, welsch(c.distance, sigma));
  }
  for (const auto& c : s2t) {
    const Eigen::Index v[3] = {c.corners(0), c.corners(1), c.corners(2)};
    const double b[3] = {c.barycentric(0), c.barycentric(1), c.barycentric(2)};
    add_pair(p, v, b, scan.points.row(c.point).transpose(), c.normal, welsch(c.distance, sigma));
  }
  return p;
}

// Parameters of a step: [log scale, rotation (3), translation (3), beta..., joint 1..J-1 (3 each)].
struct Layout {
  static constexpr int kScale = 0, kRotation = 1, kTranslation = 4, kBody = 7;
  int shape = 0, joints = 0;
  int size() const { return kBody + shape + 3 * joints; }
  int beta(int k) const { return kBody + k; }
  int joint(int j) const { return kBody + shape + 3 * j; }  // joint j + 1's first component
};

State stepped(const State& s, const Eigen::VectorXd& d, const Layout& L, const Eigen::Vector3d& pivot) {
  State n = s;
  const double grow = std::exp(d(Layout::kScale));
  const Eigen::Matrix3d turn = exp_so3(d.segment<3>(Layout::kRotation));
  n.placement.scale = s.placement.scale * grow;
  n.placement.rotation = turn * s.placement.rotation;
  n.placement.translation = grow * (turn * (s.placement.translation - pivot)) + pivot + d.segment<3>(Layout::kTranslation);
  for (int k = 0; k < L.shape; ++k) n.beta(k) += d(L.beta(k));
  for (int j = 0; j < L.joints; ++j) n.phi[static_cast<std::size_t>(j + 1)] += d.segment<3>(L.joint(j));
  return n;
}

// The state that `start` gives: its shape (as many coefficients as the body has), its pose (the
// root's rotation kept as given), its placement.
State initial_state(const BodyModel& body, const BodyFitStart& start) {
  const int J = body.skeleton().size();
  State s;
  s.beta = Eigen::VectorXd::Zero(body.num_shape_parameters());
  const Eigen::Index given = std::min(s.beta.size(), start.beta.size());
  if (given > 0) s.beta.head(given) = start.beta.head(given);
  s.phi.assign(static_cast<std::size_t>(J), Eigen::Vector3d::Zero());
  if (static_cast<int>(start.pose.rotations.size()) == J) {
    s.root = start.pose.rotations[0];
    for (int j = 1; j < J; ++j) s.phi[static_cast<std::size_t>(j)] = log_so3(start.pose.rotations[static_cast<std::size_t>(j)]);
  }
  s.placement = start.placement;
  return s;
}

// dY/dparameter for every placed vertex Y (the body's vertices X placed by s): the placement's in
// closed form, about `pivot`; the body's by forward differences through the skinning.
std::vector<Vertices> vertex_jacobian(Skinner& skin, const State& s, const Vertices& X, const Vertices& Y,
                                      const Layout& L, const Eigen::Vector3d& pivot) {
  const int P = L.size();
  std::vector<Vertices> dY(static_cast<std::size_t>(P));
  const Vertices rel = Y.rowwise() - pivot.transpose();
  dY[Layout::kScale] = rel;
  for (int k = 0; k < 3; ++k) {
    Vertices d(Y.rows(), 3);
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    for (Eigen::Index i = 0; i < Y.rows(); ++i) d.row(i) = e.cross(rel.row(i).transpose()).transpose();
    dY[static_cast<std::size_t>(Layout::kRotation + k)] = d;
    Vertices t = Vertices::Zero(Y.rows(), 3);
    t.col(k).setOnes();
    dY[static_cast<std::size_t>(Layout::kTranslation + k)] = t;
  }
  const Eigen::Matrix3d sR = s.placement.scale * s.placement.rotation;
  for (int q = Layout::kBody; q < P; ++q) {
    const bool shape = q < L.joint(0);
    const double h = shape ? 1e-3 : 1e-4;
    State moved = s;
    if (shape) moved.beta(q - Layout::kBody) += h;
    else moved.phi[static_cast<std::size_t>(1 + (q - L.joint(0)) / 3)]((q - L.joint(0)) % 3) += h;
    dY[static_cast<std::size_t>(q)] = ((skin(moved) - X) / h) * sR.transpose();
  }
  return dY;
}

// The Gauss-Newton normal equations H d = -g of the problem's rows at Y, divided by the pairs'
// total weight (the energy is their weighted mean).
void normal_equations(const Problem& p, const Vertices& Y, const std::vector<Vertices>& dY, Eigen::MatrixXd& H,
                      Eigen::VectorXd& g) {
  const int P = static_cast<int>(dY.size());
  H = Eigen::MatrixXd::Zero(P, P);
  g = Eigen::VectorXd::Zero(P);
  Eigen::VectorXd jr(P);
  for (const Row& r : p.rows) {
    for (int q = 0; q < P; ++q) {
      const Vertices& D = dY[static_cast<std::size_t>(q)];
      double v = 0.0;
      for (int k = 0; k < 3; ++k) {
        if (r.b[k] != 0.0) v += r.b[k] * r.n.dot(D.row(r.v[k]).transpose());
      }
      jr(q) = r.sw * v;
    }
    H.selfadjointView<Eigen::Lower>().rankUpdate(jr);
    g += jr * row_value(r, Y);
  }
  H = H.selfadjointView<Eigen::Lower>();
  const double norm = 1.0 / std::max(p.weight_sum, 1e-12);
  H *= norm;
  g *= norm;
}

// The priors' curvature and gradient (prior_energy's) added to the normal equations.
void add_priors(const State& s, const Layout& L, const BodyFitOptions& o, const std::vector<double>& joint_prior,
                Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  H(Layout::kScale, Layout::kScale) += o.scale_prior;
  g(Layout::kScale) += o.scale_prior * std::log(s.placement.scale);
  for (int k = 0; k < L.shape; ++k) {
    H(L.beta(k), L.beta(k)) += o.shape_prior;
    g(L.beta(k)) += o.shape_prior * s.beta(k);
  }
  for (int j = 0; j < L.joints; ++j) {
    const double w = joint_prior[static_cast<std::size_t>(j + 1)];
    for (int c = 0; c < 3; ++c) {
      H(L.joint(j) + c, L.joint(j) + c) += w;
      g(L.joint(j) + c) += w * s.phi[static_cast<std::size_t>(j + 1)](c);
    }
  }
}

// What the optimisation carries from step to step.
struct Iterate {
  State s;
  Vertices X, Y;         // the body's vertices for s, and placed
  double lambda = 1e-3;  // Levenberg-Marquardt damping
};

// Levenberg-Marquardt: up to six damped steps of H d = -g, the first that lowers the energy taken
// (the damping then falls), each refused one raising the damping. False when none lowered it.
bool damped_step(Iterate& at, Skinner& skin, const Problem& p, const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                 const Layout& L, const Eigen::Vector3d& pivot, const BodyFitOptions& o,
                 const std::vector<double>& joint_prior, double& e0) {
  e0 = energy(p, at.Y, at.s, o, joint_prior);
  for (int tries = 0; tries < 6; ++tries) {
    // Marquardt's scaling by the curvature, with a floor: a joint few vertices follow (a finger)
    // has almost none, and would otherwise take long steps that the energy then refuses, which
    // drives the damping of every parameter up.
    Eigen::MatrixXd A = H;
    const double curvature_floor = 1e-3 * H.diagonal().mean();
    for (int q = 0; q < L.size(); ++q) A(q, q) += at.lambda * std::max(H(q, q), curvature_floor) + 1e-12;
    Eigen::VectorXd d = -A.ldlt().solve(g);
    if (!d.allFinite()) return false;
    // A trust region per joint: a joint that few vertices follow (a toe) has little curvature, so
    // the damping barely holds it, and one long step can fold it into its neighbour.
    for (int j = 0; j < L.joints; ++j) {
      auto step = d.segment<3>(L.joint(j));
      if (step.norm() > kMaxJointStep) step *= kMaxJointStep / step.norm();
    }
    const State trial = stepped(at.s, d, L, pivot);
    const Vertices Xt = skin(trial);
    const Vertices Yt = trial.placement.apply(Xt);
    if (energy(p, Yt, trial, o, joint_prior) < e0) {
      at.s = trial;
      at.X = Xt;
      at.Y = Yt;
      at.lambda = std::max(1e-7, at.lambda / 3.0);
      return true;
    }
    at.lambda *= 10.0;
  }
  return false;
}

}  // namespace

double symmetric_fit_score(const Mesh& placed, const Scan& scan, const SurfaceSearch& search, int samples) {
  PairRules rules;  // no rejection: the score sees everything but the worst tenth
  rules.max_normal_angle = 180.0;
  const Vertices N = vertex_normals(placed.V, placed.F);
  const auto t2s = internal::pair_template_to_scan(placed.V, N, internal::even_samples(placed.V, samples), search, rules);
  const auto s2t = internal::pair_scan_to_template(scan, internal::even_samples(scan.points, samples), placed, rules);
  std::vector<double> d;
  for (const auto& p : t2s) d.push_back(p.distance);
  for (const auto& p : s2t) d.push_back(p.distance);
  if (d.empty()) return 0.0;
  std::sort(d.begin(), d.end());
  const std::size_t keep = std::max<std::size_t>(1, d.size() * 9 / 10);
  double sum = 0.0;
  for (std::size_t i = 0; i < keep; ++i) sum += d[i];
  return sum / static_cast<double>(keep);
}

BodyFit fit_body_model(const BodyModel& body, const Scan& scan, const SurfaceSearch& search, const BodyFitStart& start,
                       const BodyFitOptions& o) {
  const int J = body.skeleton().size();
  const Faces& F = body.faces();
  const std::vector<double> joint_prior = joint_priors(body.skeleton(), o);
  Skinner skin{body, {}, {}, {}};
  Iterate at;
  at.s = initial_state(body, start);
  const auto tmpl = internal::even_samples(body.rest_vertices(at.s.beta), o.template_samples);
  const auto pts = internal::even_samples(scan.points, o.scan_samples);
  at.X = skin(at.s);
  at.Y = at.s.placement.apply(at.X);
  int it = 0;
  for (; it < o.iterations; ++it) {
    Layout L;
    if (it >= o.rigid_iterations) {
      L.shape = o.fit_shape ? static_cast<int>(at.s.beta.size()) : 0;
      L.joints = o.fit_pose ? J - 1 : 0;
    }
    if (it == o.rigid_iterations && o.fit_pose && o.search_limbs) {
      const Pose searched = search_limbs(body, at.s.beta, at.s.pose(), at.s.placement, scan);
      for (int j = 1; j < J; ++j) at.s.phi[static_cast<std::size_t>(j)] = log_so3(searched.rotations[static_cast<std::size_t>(j)]);
      at.X = skin(at.s);
      at.Y = at.s.placement.apply(at.X);
    }
    const double floor = std::max(o.min_sigma, o.start_sigma * std::pow(o.sigma_decay, it));
    const Problem p = build_problem(at.Y, F, scan, search, tmpl, pts, o, floor);
    if (p.rows.empty()) break;
    const Eigen::Vector3d pivot = at.Y.colwise().mean().transpose();
    Eigen::MatrixXd H;
    Eigen::VectorXd g;
    normal_equations(p, at.Y, vertex_jacobian(skin, at.s, at.X, at.Y, L, pivot), H, g);
    add_priors(at.s, L, o, joint_prior, H, g);
    double e0 = 0.0;
    const bool accepted = damped_step(at, skin, p, H, g, L, pivot, o, joint_prior, e0);
    log::debug("body fit step ", it, ": energy ", e0, accepted ? "" : " (no step lowered it)", ", damping ", at.lambda,
               ", scale ", at.s.placement.scale);
    if (!accepted && it >= o.rigid_iterations) break;
  }
  BodyFit fit;
  fit.placement = at.s.placement;
  fit.beta = at.s.beta;
  fit.pose = at.s.pose();
  fit.vertices = at.s.placement.apply(body.posed_vertices(at.s.beta, fit.pose));
  fit.score = symmetric_fit_score(Mesh{fit.vertices, F}, scan, search, std::max(o.template_samples, o.scan_samples));
  fit.iterations = it;
  return fit;
}

}  // namespace tstn::geometry
