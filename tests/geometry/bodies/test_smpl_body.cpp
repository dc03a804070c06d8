#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "npz_writer.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/smpl_body.h"
#include "tstn/geometry/io/npz.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::expect_error;
using test::NpyOut;
using test::TempDir;

// A synthetic SMPL-layout model: an icosphere skin, three joints in a chain, four shape and
// 9 (J - 1) pose blend shapes, random but fixed.
struct Synthetic {
  int N = 42, J = 3, B = 4;
  Mesh mesh = make_icosphere(1, 0.5);
  Eigen::MatrixXd T, S, P, R, W;  // S, P: 3N x B, 3N x 9(J-1); R: J x N; W: N x J
  Synthetic() {
    std::mt19937 g(11);
    std::uniform_real_distribution<double> u(-0.05, 0.05), w(0.0, 1.0);
    T = mesh.V;
    S.resize(3 * N, B);
    P.resize(3 * N, 9 * (J - 1));
    for (Eigen::Index i = 0; i < S.size(); ++i) S.data()[i] = u(g);
    for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] = u(g);
    R = Eigen::MatrixXd::Zero(J, N);
    W.resize(N, J);
    for (int v = 0; v < N; ++v) {
      for (int j = 0; j < J; ++j) W(v, j) = w(g);
      W.row(v) /= W.row(v).sum();
    }
    for (int j = 0; j < J; ++j) {
      for (int k = 0; k < 5; ++k) R(j, (j * 13 + k * 7) % N) = 0.2;  // each joint averages 5 vertices
    }
  }
  void write(const std::filesystem::path& path, bool deflate) const {
    std::vector<NpyOut> a;
    auto flat = [](const Eigen::MatrixXd& m) {  // C order of a row-major view
      std::vector<double> out;
      for (Eigen::Index r = 0; r < m.rows(); ++r) for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
      return out;
    };
    a.push_back({"v_template", {N, 3}, flat(T)});
    a.push_back({"shapedirs", {N, 3, B}, flat(S), "<f8", true});  // Fortran order, as chumpy pickles give
    a.push_back({"posedirs", {N, 3, 9 * (J - 1)}, flat(P), "<f4"});
    a.push_back({"J_regressor", {J, N}, flat(R)});
    a.push_back({"weights", {N, J}, flat(W)});
    a.push_back({"kintree_table", {2, J}, {4294967295.0, 0, 1, 0, 1, 2}, "<u4"});
    Eigen::MatrixXd F = mesh.F.cast<double>();
    a.push_back({"f", {mesh.num_faces(), 3}, flat(F), "<u4"});
    test::write_npz(path, a, deflate);
  }
  // SMPL computed densely, independently of the library: blend shapes, then LBS with 4x4 matrices.
  Eigen::MatrixXd posed(const Eigen::VectorXd& beta, const std::vector<Eigen::Matrix3d>& rot, const Eigen::Vector3d& trans) const {
    Eigen::MatrixXd Pf = P.cast<float>().cast<double>();  // posedirs were stored as float32
    Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(Eigen::Matrix<double, -1, 3, Eigen::RowMajor>(T).data(), 3 * N);
    v += S * beta;
    Eigen::MatrixXd shaped(N, 3);
    for (int i = 0; i < N; ++i) shaped.row(i) = v.segment<3>(3 * i).transpose();
    const Eigen::MatrixXd joints = R * shaped;
    Eigen::VectorXd feature(9 * (J - 1));
    for (int j = 1; j < J; ++j) {
      const Eigen::Matrix3d D = rot[static_cast<std::size_t>(j)] - Eigen::Matrix3d::Identity();
      for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) feature(9 * (j - 1) + 3 * r + c) = D(r, c);
    }
    v += Pf * feature;
    const int parent[3] = {-1, 0, 1};
    std::vector<Eigen::Matrix4d> G(3), A(3);
    for (int j = 0; j < J; ++j) {
      Eigen::Matrix4d L = Eigen::Matrix4d::Identity();
      L.topLeftCorner<3, 3>() = rot[static_cast<std::size_t>(j)];
      L.topRightCorner<3, 1>() = parent[j] < 0 ? Eigen::Vector3d(joints.row(j).transpose() + trans)
                                              : Eigen::Vector3d((joints.row(j) - joints.row(parent[j])).transpose());
      G[static_cast<std::size_t>(j)] = parent[j] < 0 ? L : Eigen::Matrix4d(G[static_cast<std::size_t>(parent[j])] * L);
      Eigen::Matrix4d back = Eigen::Matrix4d::Identity();
      back.topRightCorner<3, 1>() = -joints.row(j).transpose();
      A[static_cast<std::size_t>(j)] = G[static_cast<std::size_t>(j)] * back;
    }
    Eigen::MatrixXd out(N, 3);
    for (int i = 0; i < N; ++i) {
      Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
      for (int j = 0; j < J; ++j) M += W(i, j) * A[static_cast<std::size_t>(j)];
      out.row(i) = (M * Eigen::Vector4d(v(3 * i), v(3 * i + 1), v(3 * i + 2), 1.0)).head<3>().transpose();
    }
    return out;
  }
};

TEST(SmplBody, AgreesWithADirectDenseComputation) {
  TempDir dir;
  const Synthetic s;
  for (bool deflate : {false, true}) {
    const auto path = dir / (deflate ? "d.npz" : "s.npz");
    s.write(path, deflate);
    const auto body = load_body_model("smpl:" + path.string());
    EXPECT_EQ(body->num_vertices(), 42);
    EXPECT_EQ(body->skeleton().parents, (std::vector<int>{-1, 0, 1}));
    EXPECT_EQ(body->faces(), s.mesh.F);
    const Eigen::VectorXd beta = (Eigen::VectorXd(4) << 0.5, -1.0, 2.0, 0.3).finished();
    Pose pose = Pose::identity(3);
    std::vector<Eigen::Matrix3d> rot(3);
    const Eigen::Vector3d axes[3] = {{0, 1, 0}, {1, 0.5, 0}, {0.2, 0.3, 1}};
    for (int j = 0; j < 3; ++j) {
      const Eigen::AngleAxisd aa(0.4 + 0.3 * j, axes[j].normalized());
      pose.rotations[static_cast<std::size_t>(j)] = Eigen::Quaterniond(aa);
      rot[static_cast<std::size_t>(j)] = aa.toRotationMatrix();
    }
    pose.translation = Eigen::Vector3d(0.1, -0.2, 0.3);
    const Vertices got = body->posed_vertices(beta, pose);
    EXPECT_LT((got - s.posed(beta, rot, pose.translation)).cwiseAbs().maxCoeff(), 1e-9);
    // The identity pose has no pose blend shape: the shaped rest mesh.
    EXPECT_LT((body->posed_vertices(beta, Pose::identity(3)) - body->rest_vertices(beta)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(SmplBody, MissingKeysAndWrongShapesNameTheKey) {
  TempDir dir;
  const Synthetic s;
  std::vector<NpyOut> a = {{"v_template", {42, 3}, std::vector<double>(126, 0.0)}};
  test::write_npz(dir / "m.npz", a, false);
  expect_error<InvalidInput>([&] { SmplBody b(dir / "m.npz"); }, {"m.npz", "no key 'shapedirs'"});
  a.push_back({"shapedirs", {42, 2, 4}, std::vector<double>(336, 0.0)});
  test::write_npz(dir / "m.npz", a, false);
  expect_error<InvalidInput>([&] { SmplBody b(dir / "m.npz"); }, {"'shapedirs' has shape (42, 2, 4), expected (42, 3, any)"});
}


}  // namespace
}  // namespace tstn::geometry
