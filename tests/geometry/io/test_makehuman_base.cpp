// The MakeHuman base mesh of ../shared/data: the counts its README states.
#include <gtest/gtest.h>

#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/mesh/topology_report.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

TEST(MakeHumanBase, WholeFileCounts) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const MeshFile f = read_mesh_file(data / "makehuman" / "base.obj");
  EXPECT_EQ(f.mesh.num_vertices(), 19158);
  EXPECT_EQ(f.groups.size(), 139u);
  EXPECT_GT(f.polygons_split, 0);
}

TEST(MakeHumanBase, BodyGroupIsVertices0To13379) {
  TSTN_REQUIRE_SHARED_DATA(data);
  MeshReadOptions options;
  options.group = "body";
  const MeshFile all = read_mesh_file(data / "makehuman" / "base.obj");
  const MeshFile body = read_mesh_file(data / "makehuman" / "base.obj", options);
  EXPECT_EQ(body.mesh.num_vertices(), 13380);
  EXPECT_EQ(body.mesh.num_faces(), 2 * 13378);  // 13,378 quads, triangulated
  EXPECT_EQ(body.polygons_split, 13378);
  // The body uses the first 13,380 vertices, so dropping the others keeps their indices.
  EXPECT_EQ(body.mesh.V, all.mesh.V.topRows(13380));
  const TopologyReport r = topology_report(body.mesh.F, body.mesh.num_vertices());
  EXPECT_EQ(r.unreferenced_vertices, 0);
  EXPECT_EQ(r.nonmanifold_edges, 0);
}

}  // namespace
}  // namespace tstn::geometry
