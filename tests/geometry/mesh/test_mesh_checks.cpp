// What every mesh passes on its way in (validate_mesh), and the centroid alignment that every
// results table applies before measuring.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/centroid.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/geometry/mesh/validate_mesh.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {
using test::expect_error;

TEST(ValidateMesh, RefusesEmptyOutOfRangeAndNonFiniteNamingTheFileAndTheElement) {
  const ErrorLocation where{"body.obj"};
  Mesh cube = make_cube();
  EXPECT_EQ(validate_mesh(cube, where).degenerate_faces, 0);
  EXPECT_EQ(validate_mesh(cube, where).first_degenerate, -1);
  expect_error<InvalidInput>([&] { validate_mesh(Mesh{}, where); }, {"body.obj", "no vertices"});
  Mesh cloud = cube;
  cloud.F.resize(0, 3);
  expect_error<InvalidInput>([&] { validate_mesh(cloud, where); }, {"body.obj", "no faces (8 vertices)", "point cloud"});
  Mesh out_of_range = cube;
  out_of_range.F(3, 1) = 8;
  expect_error<InvalidInput>([&] { validate_mesh(out_of_range, where); }, {"body.obj", "face 3 uses vertex 8", "8 vertices"});
  out_of_range.F(3, 1) = -1;
  expect_error<InvalidInput>([&] { validate_mesh(out_of_range, where); }, {"face 3 uses vertex -1"});
  Mesh nan = cube;
  nan.V(5, 2) = std::numeric_limits<double>::quiet_NaN();
  expect_error<InvalidInput>([&] { validate_mesh(nan, where); }, {"body.obj", "vertex 5", "NaN or infinite"});
  nan.V(5, 2) = std::numeric_limits<double>::infinity();
  expect_error<InvalidInput>([&] { validate_points(nan.V, where); }, {"vertex 5"});
  expect_error<InvalidInput>([&] { validate_points(Vertices(0, 3), where); }, {"no vertices"});
}

TEST(ValidateMesh, CountsRepeatedIndexAndZeroAreaFacesAndKeepsThem) {
  Mesh m = make_cube();
  m.F(2, 2) = m.F(2, 0);  // a repeated index
  m.V.row(m.F(6, 2)) = m.V.row(m.F(6, 0)) + 0.5 * (m.V.row(m.F(6, 1)) - m.V.row(m.F(6, 0)));  // on its edge: no area
  Eigen::Index count = 0, first = -1;  // by the definition: a repeated index or zero area
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if (m.F(f, 0) == m.F(f, 1) || m.F(f, 1) == m.F(f, 2) || m.F(f, 0) == m.F(f, 2) || (b - a).cross(c - a).norm() == 0) {
      if (first < 0) first = f;
      ++count;
    }
  }
  const MeshValidation v = validate_mesh(m, {}, false);
  EXPECT_GE(v.degenerate_faces, 2);
  EXPECT_EQ(v.degenerate_faces, count);
  EXPECT_EQ(v.first_degenerate, first);
  EXPECT_EQ(validate_mesh(m, {}, true).degenerate_faces, count);  // the warning changes nothing
}

TEST(AlignCentroids, MovesEachFrameOntoTheReferencesCentroidAndNothingElse) {
  const Mesh sphere = make_icosphere(1);
  MeshSequence reference, moved;
  reference.F = moved.F = sphere.F;
  for (int t = 0; t < 3; ++t) {
    Vertices r = sphere.V, m = 1.5 * sphere.V;  // a different shape, so that only a translation is removed
    r.rowwise() += Eigen::RowVector3d(0.1 * t, 1.0, 0.0);
    m.rowwise() += Eigen::RowVector3d(-2.0, 3.0 * t, 0.5);
    reference.frames.push_back(r);
    moved.frames.push_back(m);
  }
  moved.fps = 24;
  const MeshSequence aligned = align_centroids(reference, moved);
  ASSERT_EQ(aligned.num_frames(), 3);
  EXPECT_EQ(aligned.F, moved.F);
  EXPECT_EQ(aligned.fps, 24);
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_LT((aligned.frames[t].colwise().mean() - reference.frames[t].colwise().mean()).norm(), 1e-12) << t;
    // The same translation for every vertex of the frame: differences between vertices are kept.
    const Vertices before = moved.frames[t].rowwise() - moved.frames[t].row(0);
    const Vertices after = aligned.frames[t].rowwise() - aligned.frames[t].row(0);
    EXPECT_LT((before - after).cwiseAbs().maxCoeff(), 1e-12) << t;
  }
  MeshSequence short_one = moved;
  short_one.frames.pop_back();
  expect_error<InvalidInput>([&] { align_centroids(reference, short_one); }, {"3", "2"});
}

TEST(Centroid, VertexMeanAndAreaWeightedSurface) {
  Mesh cube = make_cube();
  cube.V.rowwise() += Eigen::RowVector3d(1, 2, 3);
  EXPECT_LT((centroid(cube.V) - Eigen::RowVector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((surface_centroid(cube.V, cube.F) - Eigen::RowVector3d(1, 2, 3)).norm(), 1e-12);
  // One big and one small triangle: the surface centroid lies in the big one's direction, the vertex
  // mean does not weigh them.
  Vertices V(6, 3);
  V << 0, 0, 0, 2, 0, 0, 0, 2, 0,  // area 2, centroid (2/3, 2/3)
      10, 0, 0, 10.1, 0, 0, 10, 0.1, 0;  // area 0.005
  Faces F(2, 3);
  F << 0, 1, 2, 3, 4, 5;
  const Eigen::RowVector3d expected = (2.0 * Eigen::RowVector3d(2.0 / 3, 2.0 / 3, 0) +
                                       0.005 * Eigen::RowVector3d(10 + 0.1 / 3, 0.1 / 3, 0)) / 2.005;
  EXPECT_LT((surface_centroid(V, F) - expected).norm(), 1e-12);
  EXPECT_LT((centroid(V) - V.colwise().mean()).norm(), 1e-12);
  expect_error<InvalidInput>([] { centroid(Vertices(0, 3)); }, {});
  Vertices flat = V;
  flat.col(1).setZero();
  expect_error<InvalidInput>([&] { surface_centroid(flat, F); }, {"area"});
}

}  // namespace
}  // namespace tstn::geometry
