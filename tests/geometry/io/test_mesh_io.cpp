#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::TempDir;
using test::write_text;

// An icosphere with coordinates that have no short decimal form, so a round trip that loses a bit
// shows.
Mesh awkward_mesh() {
  Mesh m = make_icosphere(2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (Eigen::Index i = 0; i < m.V.size(); ++i) m.V.data()[i] = m.V.data()[i] * M_PI + jitter(rng);
  m.V(0, 0) = 1e-300;
  m.V(1, 1) = -123456789.123456789;
  return m;
}

struct FormatCase {
  const char* file;
  PlyEncoding encoding;
};

class RoundTrip : public ::testing::TestWithParam<FormatCase> {};

TEST_P(RoundTrip, IsExact) {
  TempDir dir;
  const Mesh m = awkward_mesh();
  MeshWriteOptions options;
  options.ply_encoding = GetParam().encoding;
  const auto path = dir / GetParam().file;
  write_mesh(path, m, options);
  const MeshFile back = read_mesh_file(path);
  EXPECT_EQ(back.mesh.V, m.V);
  EXPECT_EQ(back.mesh.F, m.F);
  EXPECT_EQ(back.polygons_split, 0);
  EXPECT_EQ(back.file_vertices, m.num_vertices());
  // Nothing but the target is left in the folder.
  EXPECT_EQ(dir.entries(), std::vector<std::string>{GetParam().file});
}

INSTANTIATE_TEST_SUITE_P(AllFormats, RoundTrip,
                         ::testing::Values(FormatCase{"m.obj", PlyEncoding::kBinary},
                                           FormatCase{"m.ply", PlyEncoding::kBinary},
                                           FormatCase{"m.ply", PlyEncoding::kAscii},
                                           FormatCase{"m.off", PlyEncoding::kBinary},
                                           FormatCase{"UPPER.OBJ", PlyEncoding::kBinary}));

TEST(MeshIo, PlyVertexColoursAndValuesReadBackAsTheSameMesh) {
  TempDir dir;
  const Mesh m = awkward_mesh();
  MeshWriteOptions o;
  o.vertex_colours = Eigen::MatrixXd::Constant(m.V.rows(), 3, 0.5);
  o.vertex_colours(0, 0) = 2.0;  // clamped to 1
  o.vertex_scalars = {{"quality", Eigen::VectorXd::LinSpaced(m.V.rows(), 0.0, 1.0)}};
  o.comment = "a test";
  for (PlyEncoding encoding : {PlyEncoding::kBinary, PlyEncoding::kAscii}) {
    o.ply_encoding = encoding;
    write_mesh(dir / "c.ply", m, o);
    const Mesh back = read_mesh(dir / "c.ply");
    EXPECT_EQ(back.V, m.V);  // coordinates stay exact beside the extra properties
    EXPECT_EQ(back.F, m.F);
    const std::string text = test::read_text(dir / "c.ply");
    EXPECT_NE(text.find("comment a test\n"), std::string::npos);
    EXPECT_NE(text.find("property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"),
              std::string::npos);
  }
  const std::string ascii = test::read_text(dir / "c.ply");
  const std::size_t first = ascii.find("end_header\n") + 11;
  const std::string line = ascii.substr(first, ascii.find('\n', first) - first);
  EXPECT_NE(line.find(" 255 128 128 0"), std::string::npos) << line;  // 0.5 rounds to 128
  o.vertex_scalars[0].values.resize(3);
  test::expect_error<InvalidInput>([&] { write_mesh(dir / "d.ply", m, o); }, {"3 values of 'quality'"});
  EXPECT_FALSE(std::filesystem::exists(dir / "d.ply"));
  o.vertex_scalars.clear();
  test::expect_error<InvalidInput>([&] { write_mesh(dir / "d.obj", m, o); }, {"PLY only"});
}

TEST(MeshIo, AsciiPlyIsText) {
  TempDir dir;
  MeshWriteOptions options;
  options.ply_encoding = PlyEncoding::kAscii;
  write_mesh(dir / "a.ply", make_cube(), options);
  const std::string text = test::read_text(dir / "a.ply");
  EXPECT_NE(text.find("format ascii 1.0"), std::string::npos);
  EXPECT_EQ(text.find('\0'), std::string::npos);
}

TEST(MeshIo, ObjQuadsAndPolygonsAreFanTriangulated) {
  TempDir dir;
  write_text(dir / "q.obj",
             "# a quad and a pentagon, with texture and normal indices\n"
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\n"
             "vt 0 0\nvn 0 0 1\n"
             "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
             "f 1//1 2//1 3//1 5//1 4//1\n");
  const MeshFile f = read_mesh_file(dir / "q.obj");
  ASSERT_EQ(f.mesh.num_faces(), 2 + 3);
  EXPECT_EQ(f.polygons_split, 2);
  Faces expected(5, 3);
  expected << 0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 4, 0, 4, 3;
  EXPECT_EQ(f.mesh.F, expected);
}

TEST(MeshIo, ObjNegativeIndicesAreRelative) {
  TempDir dir;
  write_text(dir / "n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n");
  const Mesh m = read_mesh(dir / "n.obj");
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(MeshIo, ObjGroupSelectionKeepsVertexOrder) {
  TempDir dir;
  write_text(dir / "g.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 5 5\nv 5 6 5\nv 0 0 1\n"
             "g body\nf 1 2 3\nf 1 3 7\ng helper\nf 4 5 6\n");
  MeshReadOptions options;
  options.group = "body";
  const MeshFile body = read_mesh_file(dir / "g.obj", options);
  EXPECT_EQ(body.groups, (std::vector<std::string>{"body", "helper"}));
  EXPECT_EQ(body.file_vertices, 7);
  ASSERT_EQ(body.mesh.num_vertices(), 4);
  EXPECT_EQ(body.mesh.V.row(3), Eigen::RowVector3d(0, 0, 1));
  EXPECT_EQ(body.mesh.F.row(1), Eigen::RowVector3i(0, 2, 3));

  options.group = "helper";
  options.drop_unreferenced = false;
  const Mesh helper = read_mesh(dir / "g.obj", options);
  EXPECT_EQ(helper.num_vertices(), 7);
  EXPECT_EQ(helper.F.row(0), Eigen::RowVector3i(3, 4, 5));

  options.group = "head";
  test::expect_error<InvalidInput>([&] { read_mesh(dir / "g.obj", options); },
                                   {"g.obj", "no group 'head'", "body, helper"});
}

TEST(MeshIo, PlyWithExtraPropertiesElementsAndQuads) {
  TempDir dir;
  write_text(dir / "e.ply",
             "ply\nformat ascii 1.0\ncomment from a scanner\n"
             "element vertex 4\nproperty float nx\nproperty float x\nproperty float y\n"
             "property float z\nproperty uchar red\n"
             "element face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
             "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
             "end_header\n"
             "9 0 0 0 255\n9 1 0 0 255\n9 1 1 0 255\n9 0 1 0 255\n"
             "7 4 0 1 2 3\n"
             "0 1\n");
  const MeshFile f = read_mesh_file(dir / "e.ply");
  EXPECT_EQ(f.mesh.num_vertices(), 4);
  EXPECT_EQ(f.mesh.V.row(2), Eigen::RowVector3d(1, 1, 0));
  EXPECT_EQ(f.mesh.num_faces(), 2);
  EXPECT_EQ(f.polygons_split, 1);
}

TEST(MeshIo, PlyBigEndianFloatAndUshortIndices) {
  TempDir dir;
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar ushort vertex_index\nend_header\n";
  auto put_be = [&bytes](const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    for (std::size_t i = 0; i < n; ++i) bytes += c[n - 1 - i];  // host is little-endian here
  };
  const float xyz[9] = {0, 0, 0, 2.5f, 0, 0, 0, -1.25f, 0};
  for (float v : xyz) put_be(&v, 4);
  bytes += '\3';
  for (uint16_t i : {uint16_t{0}, uint16_t{1}, uint16_t{2}}) put_be(&i, 2);
  write_text(dir / "be.ply", bytes);
  const Mesh m = read_mesh(dir / "be.ply");
  EXPECT_EQ(m.V(1, 0), 2.5);
  EXPECT_EQ(m.V(2, 1), -1.25);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(MeshIo, OffWithCommentsColoursAndPolygons) {
  TempDir dir;
  write_text(dir / "c.off",
             "COFF # coloured\n# a comment line\n4 1 0\n"
             "0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n1 1 0 0 255 0 255\n0 1 0 0 0 255 255\n"
             "4 0 1 2 3 128 128 128\n");
  const MeshFile f = read_mesh_file(dir / "c.off");
  EXPECT_EQ(f.mesh.num_vertices(), 4);
  EXPECT_EQ(f.mesh.num_faces(), 2);
  EXPECT_EQ(f.polygons_split, 1);
}

TEST(MeshIo, OffCountsOnTheHeaderLine) {
  TempDir dir;
  write_text(dir / "h.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(dir / "h.off").num_faces(), 1);
}

TEST(MeshIo, OverwritingReplacesTheFileAtomically) {
  TempDir dir;
  write_mesh(dir / "m.obj", make_cube());
  write_mesh(dir / "m.obj", make_icosphere(1));
  EXPECT_EQ(read_mesh(dir / "m.obj").num_vertices(), 42);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"m.obj"});
}

}  // namespace
}  // namespace tstn::geometry
