// The CGAL and PCL adapters: exact, order-preserving round trips, clear refusals, and the same
// answers as the core.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "tstn/cgal/fit_template.h"
#include "tstn/cgal/surface_mesh.h"
#include "tstn/geometry/fitting/synthetic_scan.h"
#include "tstn/geometry/baselines/deformation_transfer.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/pcl/fit_template.h"
#include "tstn/pcl/polygon_mesh.h"
#include "planted_hand.h"
#include "test_support.h"

namespace tstn {
namespace {
using test::expect_error;

geometry::Mesh odd_mesh() {
  geometry::Mesh m = geometry::make_icosphere(2);
  // Coordinates that are not round in binary, so any lossy step shows.
  for (Eigen::Index v = 0; v < m.num_vertices(); ++v) m.V.row(v) *= 1.0 + 1e-3 * std::sqrt(static_cast<double>(v + 2));
  return m;
}

template <typename Kernel>
void surface_mesh_round_trip() {
  using Point = typename Kernel::Point_3;
  const geometry::Mesh m = odd_mesh();
  const CGAL::Surface_mesh<Point> sm = cgal::to_surface_mesh<Point>(m);
  ASSERT_EQ(static_cast<Eigen::Index>(sm.number_of_vertices()), m.num_vertices());
  const geometry::Mesh back = cgal::to_mesh(sm);
  EXPECT_EQ(back.V, m.V);  // exact, same order
  EXPECT_EQ(back.F, m.F);
  const auto again = cgal::with_positions(sm, back.V * 2.0);
  EXPECT_EQ(cgal::to_mesh(again).V, geometry::Vertices(m.V * 2.0));
}

TEST(CgalAdapter, RoundTripIsExactAndKeepsOrderForBothKernels) {
  surface_mesh_round_trip<CGAL::Simple_cartesian<double>>();
  surface_mesh_round_trip<CGAL::Exact_predicates_inexact_constructions_kernel>();
}

TEST(CgalAdapter, RemovedVerticesAreSkippedInOrderAndPolygonsRefused) {
  using Point = CGAL::Simple_cartesian<double>::Point_3;
  using SM = CGAL::Surface_mesh<Point>;
  SM sm;
  const auto a = sm.add_vertex(Point(0, 0, 0)), b = sm.add_vertex(Point(1, 0, 0)), c = sm.add_vertex(Point(1, 1, 0));
  const auto gone = sm.add_vertex(Point(5, 5, 5));
  const auto d = sm.add_vertex(Point(0, 1, 0));
  sm.add_face(a, b, c);
  sm.add_face(a, c, d);
  sm.remove_vertex(gone);  // garbage: live vertices keep their relative order
  const geometry::Mesh m = cgal::to_mesh(sm);
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.V.row(3), Eigen::RowVector3d(0, 1, 0));
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 2, 3));
  SM quad;
  const auto q0 = quad.add_vertex(Point(0, 0, 0)), q1 = quad.add_vertex(Point(1, 0, 0)),
             q2 = quad.add_vertex(Point(1, 1, 0)), q3 = quad.add_vertex(Point(0, 1, 0));
  quad.add_face(q0, q1, q2, q3);
  expect_error<InvalidInput>([&] { cgal::to_mesh(quad, "the scan"); }, {"the scan", "face 0 has 4 vertices", "triangulate"});
  expect_error<InvalidInput>([&] { cgal::to_mesh(SM{}); }, {"no vertices"});
}

TEST(CgalAdapter, PerVertexErrorIsAPropertyMap) {
  using Point = CGAL::Simple_cartesian<double>::Point_3;
  const geometry::Mesh m = odd_mesh();
  auto result = cgal::to_surface_mesh<Point>(m);
  geometry::Vertices moved = m.V;
  moved(4, 2) += 0.25;
  const auto truth = cgal::to_surface_mesh<Point>({moved, m.F});
  const auto map = cgal::add_per_vertex_error(result, truth);
  const auto found = result.property_map<CGAL::Surface_mesh<Point>::Vertex_index, double>("v:tstn_error");
  ASSERT_TRUE(found.second);  // CGAL 5.5: {map, found}
  EXPECT_NEAR(map[CGAL::Surface_mesh<Point>::Vertex_index(4)], 0.25, 1e-15);
  EXPECT_EQ(map[CGAL::Surface_mesh<Point>::Vertex_index(5)], 0.0);
}

const geometry::ProceduralBody& body() {
  static const geometry::ProceduralBody b(geometry::ProceduralBodyOptions{600});
  return b;
}

TEST(CgalAdapter, DeformationTransferMatchesTheCoreBitForBit) {
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  Eigen::VectorXd thin = Eigen::VectorXd::Zero(10), broad = thin;
  thin(geometry::ProceduralBody::kGirth) = -0.8;
  broad(geometry::ProceduralBody::kGirth) = 1.3;
  broad(geometry::ProceduralBody::kHeight) = 0.6;
  const geometry::Mesh source = body().rest_mesh(thin), target = body().rest_mesh(broad);
  std::vector<CGAL::Surface_mesh<Point>> motion;
  std::vector<geometry::Vertices> poses;
  for (int t = 0; t < 3; ++t) {
    poses.push_back(body().posed_vertices(thin, test::shoulder_down(body(), 20.0 * t)));
    motion.push_back(cgal::to_surface_mesh<Point>({poses.back(), body().faces()}));
  }
  const auto identity = cgal::to_surface_mesh<Point>(target);
  const auto rest = cgal::to_surface_mesh<Point>(source);
  const auto out = cgal::transfer_shape(identity, motion, "dt", {}, &rest);
  const geometry::DeformationTransferSolver core(source, target.V);
  ASSERT_EQ(out.size(), 3u);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(cgal::to_mesh(out[static_cast<std::size_t>(t)]).V, core.transfer(poses[static_cast<std::size_t>(t)]));
  // A motion frame of another size is refused with both counts.
  motion[1] = cgal::to_surface_mesh<Point>(geometry::make_icosphere(1));
  cgal::SurfaceMeshTransfer<Point> dt("dt");
  dt.set_source_rest(rest);
  expect_error<InvalidInput>([&] { dt.transfer(identity, motion); }, {"42 vertices", std::to_string(source.num_vertices())});
}

TEST(PclAdapter, RoundTripIsExactAndKeepsOrder) {
  geometry::Mesh m = odd_mesh();
  m.V = m.V.cast<float>().cast<double>();  // PolygonMesh clouds hold floats
  const ::pcl::PolygonMesh pm = tstn::pcl::to_polygon_mesh(m);
  const geometry::Mesh back = tstn::pcl::to_mesh(pm);
  EXPECT_EQ(back.V, m.V);
  EXPECT_EQ(back.F, m.F);
  const ::pcl::PolygonMesh moved = tstn::pcl::with_positions(pm, geometry::Vertices(back.V * 0.5));
  EXPECT_EQ(tstn::pcl::to_mesh(moved).V, geometry::Vertices(m.V * 0.5));
  expect_error<InvalidInput>([&] { tstn::pcl::with_positions(pm, m.V.topRows(3)); }, {"3"});
}

TEST(PclAdapter, DoubleFieldsAndExtraFieldsSurvive) {
  // A cloud laid out as x y z (FLOAT64) then an intensity the adapter must leave alone.
  ::pcl::PolygonMesh pm;
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (int k = 0; k < 4; ++k) {
    ::pcl::PCLPointField f;
    f.name = names[k];
    f.offset = static_cast<std::uint32_t>(8 * k);
    f.datatype = k < 3 ? ::pcl::PCLPointField::FLOAT64 : ::pcl::PCLPointField::FLOAT32;
    f.count = 1;
    pm.cloud.fields.push_back(f);
  }
  pm.cloud.point_step = 32;
  pm.cloud.width = 3;
  pm.cloud.height = 1;
  pm.cloud.data.assign(96, 0);
  const double xyz[3][3] = {{0.1, 0.2, 0.3}, {1.0 / 3, 0, 0}, {0, 1, 2}};
  for (int i = 0; i < 3; ++i) {
    std::memcpy(pm.cloud.data.data() + 32 * i, xyz[i], 24);
    const float intensity = 7.0f + static_cast<float>(i);
    std::memcpy(pm.cloud.data.data() + 32 * i + 24, &intensity, 4);
  }
  ::pcl::Vertices tri;
  tri.vertices = {0, 1, 2};
  pm.polygons.push_back(tri);
  const geometry::Mesh m = tstn::pcl::to_mesh(pm);
  EXPECT_EQ(m.V(1, 0), 1.0 / 3);  // doubles stay doubles
  const ::pcl::PolygonMesh out = tstn::pcl::with_positions(pm, geometry::Vertices(m.V * 3.0));
  float intensity;
  std::memcpy(&intensity, out.cloud.data.data() + 32 * 2 + 24, 4);
  EXPECT_EQ(intensity, 9.0f);
  EXPECT_EQ(tstn::pcl::to_mesh(out).V(1, 0), 1.0);
  pm.polygons[0].vertices = {0, 1, 2, 0};
  expect_error<InvalidInput>([&] { tstn::pcl::to_mesh(pm, "the scan"); }, {"the scan", "polygon 0 has 4 vertices"});
  pm.polygons[0].vertices = {0, 1, 9};
  expect_error<InvalidInput>([&] { tstn::pcl::to_mesh(pm); }, {"point 9 of 3"});
  if constexpr (std::is_signed_v<::pcl::index_t>) {  // Debian's PCL: a negative index is no huge one
    pm.polygons[0].vertices = {0, 1, -1};
    expect_error<InvalidInput>([&] { tstn::pcl::to_mesh(pm); }, {"point -1 of 3"});
  }
  pm.cloud.fields.pop_back();
  pm.cloud.fields.pop_back();
  expect_error<InvalidInput>([&] { tstn::pcl::to_mesh(pm); }, {"no \"z\" field"});
}

TEST(PclAdapter, ShapeTransferInPclStyle) {
  Eigen::VectorXd thin = Eigen::VectorXd::Zero(10), broad = thin;
  broad(geometry::ProceduralBody::kGirth) = 1.0;
  const geometry::Mesh source = body().rest_mesh(thin), target = body().rest_mesh(broad);
  auto ptr = [](const geometry::Mesh& m) { return ::pcl::PolygonMesh::ConstPtr(new ::pcl::PolygonMesh(tstn::pcl::to_polygon_mesh(m))); };
  tstn::pcl::ShapeTransfer::Ptr transfer(new tstn::pcl::ShapeTransfer("dt"));
  std::vector<::pcl::PolygonMesh> out;
  expect_error<InvalidInput>([&] { transfer->compute(out); }, {"setInputIdentity"});
  transfer->setInputIdentity(ptr(target));
  const geometry::Vertices pose = body().posed_vertices(thin, test::shoulder_down(body(), 30));
  transfer->setInputMotion({ptr({pose, body().faces()})});
  transfer->setSourceRest(ptr(source));
  transfer->compute(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].polygons.size(), static_cast<std::size_t>(body().faces().rows()));
  // The core's answer on the same meshes as PCL holds them (float coordinates), to float precision
  // (issue 30: the vertices were never compared).
  const auto as_pcl = [](const geometry::Mesh& m) { return tstn::pcl::to_mesh(tstn::pcl::to_polygon_mesh(m)); };
  const geometry::Mesh pcl_source = as_pcl(source), pcl_target = as_pcl(target), pcl_pose = as_pcl({pose, body().faces()});
  const geometry::Vertices core = geometry::DeformationTransferSolver(pcl_source, pcl_target.V).transfer(pcl_pose.V);
  const geometry::Mesh result = tstn::pcl::to_mesh(out[0]);
  ASSERT_EQ(result.V.rows(), core.rows());
  EXPECT_LT((result.V - core).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GT((result.V - pose).cwiseAbs().maxCoeff(), 1e-3);  // the identity's shape, not the pose's
  EXPECT_EQ(transfer->getTimings().frame_seconds.size(), 1u);
}

// A posed, shaped body whose template positions the fit must find from a scan in another topology.
geometry::Mesh fitting_truth() {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(10);
  beta(geometry::ProceduralBody::kGirth) = 0.5;
  return {body().posed_vertices(beta, test::shoulder_down(body(), 60)), body().faces()};
}

double rmsd(const geometry::Vertices& a, const geometry::Vertices& b) { return std::sqrt((a - b).rowwise().squaredNorm().mean()); }

TEST(CgalAdapter, FitsTheTemplateToASurfaceMeshScan) {
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  const geometry::Mesh truth = fitting_truth();
  const geometry::Scan remeshed = geometry::synthetic_scan(truth, {});
  const CGAL::Surface_mesh<Point> scan = cgal::to_surface_mesh<Point>(geometry::Mesh{remeshed.points, remeshed.faces});
  const geometry::FitTemplateResult fit = cgal::fit_template(body(), scan);
  EXPECT_LT(rmsd(fit.fitted.V, truth.V), 0.005);
  EXPECT_FALSE(fit.report.poor) << fit.report.problem;
  const CGAL::Surface_mesh<Point> fitted = cgal::fitted_surface_mesh<Point>(fit);
  ASSERT_EQ(static_cast<Eigen::Index>(fitted.number_of_vertices()), body().num_vertices());
  EXPECT_EQ(cgal::to_mesh(fitted).V, fit.fitted.V);
  const auto [residual, found] = fitted.property_map<CGAL::Surface_mesh<Point>::Vertex_index, double>("v:tstn_fit_residual");
  ASSERT_TRUE(found);
  Eigen::Index i = 0;
  for (auto v : fitted.vertices()) EXPECT_EQ(residual[v], fit.report.residual(i++));
}

// The fitting truth sampled as a PCL cloud with normals, and one point of NaN after them.
::pcl::PointCloud<::pcl::PointNormal> cloud_with_an_invalid_point(const geometry::Scan& sampled) {
  ::pcl::PointCloud<::pcl::PointNormal> cloud;
  for (Eigen::Index i = 0; i < sampled.points.rows(); ++i) {
    ::pcl::PointNormal p;
    p.x = static_cast<float>(sampled.points(i, 0));
    p.y = static_cast<float>(sampled.points(i, 1));
    p.z = static_cast<float>(sampled.points(i, 2));
    p.normal_x = static_cast<float>(sampled.normals(i, 0));
    p.normal_y = static_cast<float>(sampled.normals(i, 1));
    p.normal_z = static_cast<float>(sampled.normals(i, 2));
    cloud.push_back(p);
  }
  ::pcl::PointNormal invalid;
  invalid.x = invalid.y = invalid.z = std::numeric_limits<float>::quiet_NaN();
  cloud.push_back(invalid);
  return cloud;
}

geometry::Scan sampled_truth() {
  geometry::SyntheticScanOptions o;
  o.cloud_points = 8000;
  o.cloud_normals = true;
  return geometry::synthetic_scan(fitting_truth(), o);
}

// The conversions apart from the fit, so that they also run under the sanitizers, where the fits
// are left out (scripts/sanitize.sh).
TEST(PclAdapter, ToScanDropsInvalidPointsKeepsNormalsAndRefusesNoFinitePoint) {
  const geometry::Scan sampled = sampled_truth();
  const geometry::Scan scan = tstn::pcl::to_scan(cloud_with_an_invalid_point(sampled));
  EXPECT_EQ(scan.points.rows(), sampled.points.rows());
  EXPECT_TRUE(scan.oriented);  // the cloud's own normals
  EXPECT_LT((scan.points - sampled.points).cwiseAbs().maxCoeff(), 1e-6);
  // A PolygonMesh with no polygons is a bare cloud; one with no finite point is refused.
  ::pcl::PolygonMesh bare = tstn::pcl::to_polygon_mesh(fitting_truth());
  bare.polygons.clear();
  EXPECT_TRUE(tstn::pcl::to_scan(bare).is_point_cloud());
  ::pcl::PointCloud<::pcl::PointXYZ> none;
  none.push_back(::pcl::PointXYZ(std::nanf(""), 0.0f, 0.0f));
  expect_error<InvalidInput>([&] { tstn::pcl::to_scan(none, "the kinect cloud"); }, {"the kinect cloud", "no point with finite"});
}

TEST(PclAdapter, FitsTheTemplateToAPointCloudAndDropsInvalidPoints) {
  const geometry::FitTemplateResult fit = tstn::pcl::fit_template(body(), cloud_with_an_invalid_point(sampled_truth()));
  EXPECT_LT(rmsd(fit.fitted.V, fitting_truth().V), 0.008);
}

}  // namespace
}  // namespace tstn
