#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tstn/geometry/mesh/bounding_box.h"
#include "tstn/geometry/mesh/centroid.h"
#include "tstn/geometry/mesh/edges.h"
#include "tstn/geometry/mesh/normals.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/geometry/mesh/topology_report.h"
#include "tstn/geometry/mesh/vertex_adjacency.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

struct ClosedCase {
  const char* name;
  Mesh mesh;
  Eigen::Index vertices, faces, edges;
};

std::vector<ClosedCase> closed_meshes() {
  return {{"cube", make_cube(2.0), 8, 12, 18},
          {"icosahedron", make_icosphere(0), 12, 20, 30},
          {"icosphere2", make_icosphere(2), 162, 320, 480},
          {"icosphere3", make_icosphere(3, 0.3), 642, 1280, 1920}};
}

TEST(Topology, ClosedMeshesAreWatertightSpheres) {
  for (const auto& c : closed_meshes()) {
    SCOPED_TRACE(c.name);
    const TopologyReport r = topology_report(c.mesh.F, c.mesh.num_vertices());
    EXPECT_EQ(r.vertices, c.vertices);
    EXPECT_EQ(r.faces, c.faces);
    EXPECT_EQ(r.edges, c.edges);
    EXPECT_EQ(edges(c.mesh.F).rows(), c.edges);
    EXPECT_EQ(r.euler_characteristic, 2);
    EXPECT_EQ(r.components, 1);
    EXPECT_TRUE(r.is_manifold());
    EXPECT_TRUE(r.is_closed());
    EXPECT_TRUE(r.is_watertight());
    // Closed triangle meshes satisfy 3F = 2E.
    EXPECT_EQ(3 * r.faces, 2 * r.edges);
  }
}

TEST(Topology, NormalsPointOutward) {
  for (const auto& c : closed_meshes()) {
    SCOPED_TRACE(c.name);
    const Eigen::RowVector3d center = centroid(c.mesh.V);
    const Vertices FN = face_normals(c.mesh.V, c.mesh.F);
    for (Eigen::Index f = 0; f < c.mesh.num_faces(); ++f) {
      const Eigen::RowVector3d mid = (c.mesh.V.row(c.mesh.F(f, 0)) + c.mesh.V.row(c.mesh.F(f, 1)) +
                                      c.mesh.V.row(c.mesh.F(f, 2))) / 3.0;
      EXPECT_GT(FN.row(f).dot(mid - center), 0.0) << "face " << f;
      EXPECT_NEAR(FN.row(f).norm(), 1.0, 1e-12);
    }
    const Vertices VN = vertex_normals(c.mesh.V, c.mesh.F);
    for (Eigen::Index v = 0; v < c.mesh.num_vertices(); ++v) {
      EXPECT_GT(VN.row(v).dot((c.mesh.V.row(v) - center).normalized()), 0.5) << "vertex " << v;
    }
  }
}

TEST(Topology, SphereVertexNormalsAreRadial) {
  const Mesh m = make_icosphere(3);
  const Vertices VN = vertex_normals(m.V, m.F);
  for (Eigen::Index v = 0; v < m.num_vertices(); ++v) {
    EXPECT_GT(VN.row(v).dot(m.V.row(v).normalized()), 0.999);
  }
}

TEST(Topology, FlippingOneFaceIsCaughtAsMisoriented) {
  Mesh m = make_cube();
  std::swap(m.F(3, 1), m.F(3, 2));
  const TopologyReport r = topology_report(m.F, m.num_vertices());
  EXPECT_EQ(r.misoriented_edges, 3);
  EXPECT_TRUE(r.is_manifold());
  EXPECT_FALSE(r.is_watertight());
}

TEST(Topology, RemovingAFaceOpensTheMesh) {
  Mesh m = make_cube();
  Faces F(11, 3);
  F = m.F.topRows(11);
  const TopologyReport r = topology_report(F, m.num_vertices());
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_FALSE(r.is_closed());
  EXPECT_TRUE(r.is_manifold());
  EXPECT_EQ(r.euler_characteristic, 1);  // a disc
}

TEST(Topology, ThreeFacesOnAnEdgeAreNonManifold) {
  Faces F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  const TopologyReport r = topology_report(F, 5);
  EXPECT_EQ(r.nonmanifold_edges, 1);
  EXPECT_FALSE(r.is_manifold());
}

TEST(Topology, TwoConesTouchingAtOneVertexMakeANonManifoldVertex) {
  // Two closed tetrahedra sharing only vertex 0.
  Faces F(8, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,  //
      0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6;
  const TopologyReport r = topology_report(F, 7);
  EXPECT_EQ(r.nonmanifold_vertices, 1);
  EXPECT_EQ(r.nonmanifold_edges, 0);
  EXPECT_EQ(r.components, 2);
  EXPECT_FALSE(r.is_watertight());
}

TEST(Topology, DegenerateAndUnreferencedAreCounted) {
  Faces F(2, 3);
  F << 0, 1, 2, 2, 2, 3;
  const TopologyReport r = topology_report(F, 6);
  EXPECT_EQ(r.degenerate_faces, 1);
  EXPECT_EQ(r.unreferenced_vertices, 2);
  EXPECT_FALSE(r.is_manifold());
}

TEST(Topology, AdjacencyIsSymmetricSortedAndMatchesEdges) {
  const Mesh m = make_icosphere(2);
  const auto adjacency = vertex_adjacency(m.F, m.num_vertices());
  std::size_t degree_sum = 0;
  for (std::size_t v = 0; v < adjacency.size(); ++v) {
    EXPECT_TRUE(std::is_sorted(adjacency[v].begin(), adjacency[v].end()));
    for (int w : adjacency[v]) {
      const auto& back = adjacency[static_cast<std::size_t>(w)];
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), static_cast<int>(v)));
    }
    degree_sum += adjacency[v].size();
  }
  EXPECT_EQ(degree_sum, 2u * static_cast<std::size_t>(edges(m.F).rows()));
  // The 12 icosahedron corners keep valence 5, every other vertex has 6.
  EXPECT_EQ(std::count_if(adjacency.begin(), adjacency.end(),
                          [](const auto& a) { return a.size() == 5; }), 12);
}

TEST(Topology, EdgesAreUniqueAndOrdered) {
  const Edges E = edges(make_cube().F);
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    EXPECT_LT(E(e, 0), E(e, 1));
    if (e > 0) {
      EXPECT_TRUE(std::make_pair(E(e - 1, 0), E(e - 1, 1)) < std::make_pair(E(e, 0), E(e, 1)));
    }
  }
}

TEST(Geometry, BoundingBoxCentroidAndArea) {
  Mesh m = make_cube(2.0);
  m.V.rowwise() += Eigen::RowVector3d(1.0, 2.0, 3.0);
  const BoundingBox box = bounding_box(m.V);
  EXPECT_FALSE(box.empty);
  EXPECT_TRUE(box.min.isApprox(Eigen::RowVector3d(0, 1, 2)));
  EXPECT_TRUE(box.max.isApprox(Eigen::RowVector3d(2, 3, 4)));
  EXPECT_NEAR(box.diagonal(), 2.0 * std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(centroid(m.V).isApprox(Eigen::RowVector3d(1, 2, 3)));
  EXPECT_TRUE(surface_centroid(m.V, m.F).isApprox(Eigen::RowVector3d(1, 2, 3)));
  EXPECT_NEAR(face_areas(m.V, m.F).sum(), 24.0, 1e-12);
  EXPECT_TRUE(bounding_box(Vertices(0, 3)).empty);
  EXPECT_THROW(centroid(Vertices(0, 3)), InvalidInput);
}

TEST(Geometry, SurfaceCentroidIgnoresSamplingDensity) {
  // Split the cube's +x side into four triangles around an extra vertex: the vertex mean moves
  // towards +x, the area centroid stays at the centre.
  Mesh m = make_cube(2.0);
  m.V.conservativeResize(9, 3);
  m.V.row(8) << 1.0, 0.0, 0.0;
  Faces F(14, 3);
  F.topRows(10) = m.F.topRows(10);
  F.bottomRows(4) << 1, 3, 8, 3, 7, 8, 7, 5, 8, 5, 1, 8;
  m.F = F;
  EXPECT_TRUE(topology_report(m.F, 9).is_watertight());
  EXPECT_NEAR(centroid(m.V)(0), 1.0 / 9.0, 1e-12);
  EXPECT_LT(surface_centroid(m.V, m.F).norm(), 1e-12);
}

TEST(Geometry, IcosphereAreaApproachesTheSphere) {
  const Mesh m = make_icosphere(5);
  EXPECT_NEAR(face_areas(m.V, m.F).sum(), 4.0 * M_PI, 4.0 * M_PI * 2e-3);
  EXPECT_THROW(make_icosphere(9), InvalidInput);
}

}  // namespace
}  // namespace tstn::geometry
