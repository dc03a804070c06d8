// Every kind of bad input gets the right error type, and its message names the file and the line.
#include <gtest/gtest.h>

#include "tstn/geometry/core/log.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::expect_error;
using test::TempDir;
using test::write_text;

// Writes `text` to dir/name and expects reading it to throw E naming the file and `needles`.
template <typename E>
void expect_read_error(const TempDir& dir, const std::string& name, const std::string& text,
                       std::vector<std::string> needles) {
  write_text(dir / name, text);
  needles.push_back((dir / name).string());
  expect_error<E>([&] { read_mesh(dir / name); }, needles);
}

TEST(MeshIoErrors, MissingFile) {
  TempDir dir;
  for (const char* name : {"none.obj", "none.ply", "none.off"}) {
    expect_error<IoError>([&] { read_mesh(dir / name); }, {(dir / name).string(), "no such file"});
  }
}

TEST(MeshIoErrors, FolderInsteadOfFile) {
  TempDir dir;
  std::filesystem::create_directories(dir / "x.obj");
  expect_error<IoError>([&] { read_mesh(dir / "x.obj"); }, {"x.obj", "folder"});
}

TEST(MeshIoErrors, ALinkToADeviceIsRefusedNotReadForEver) {
  TempDir dir;
  std::filesystem::create_symlink("/dev/zero", dir / "zero.obj");  // once grew until memory ran out
  expect_error<IoError>([&] { read_mesh(dir / "zero.obj"); }, {"zero.obj", "not a regular file"});
}

TEST(MeshIoErrors, MessagesQuoteBadBytesPrintably) {
  TempDir dir;
  // A NUL byte once cut the message short; raw bytes that are not UTF-8 were echoed as they were.
  const std::string text = std::string("v 0 0 0\nv 1 0 0\nv 0 1 ") + std::string("x\0y\xff", 4) + "\nf 1 2 3\n";
  const std::string what = expect_error<InvalidInput>([&] {
    write_text(dir / "nul.obj", text);
    read_mesh(dir / "nul.obj");
  }, {"nul.obj:3:", "'x\\x00y\\xff' is not a number"});
  EXPECT_EQ(what.find('\0'), std::string::npos);
  expect_read_error<InvalidInput>(dir, "empty.off", "", {"empty.off:1:", "empty"});
}

TEST(MeshIoErrors, PlyFloatFaceIndicesMustBeWholeNumbers) {
  TempDir dir;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n";
  expect_read_error<InvalidInput>(dir, "frac.ply", head + "3 0 1 2.7\n", {"frac.ply:13:", "2.7", "whole number"});
  expect_read_error<InvalidInput>(dir, "big.ply", head + "3 0 1 3e10\n", {"big.ply:13:", "whole number in range"});
  const std::string float_count = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                  "property float z\nelement face 1\nproperty list float int vertex_indices\nend_header\n"
                                  "0 0 0\n1 0 0\n0 1 0\n";
  expect_read_error<InvalidInput>(dir, "nan_count.ply", float_count + "nan 0 1 2\n", {"nan_count.ply:13:", "invalid list length"});
  write_text(dir / "ok.ply", head + "3 0 1 2\n");
  EXPECT_EQ(read_mesh(dir / "ok.ply").F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(MeshIoErrors, UnsupportedExtension) {
  TempDir dir;
  expect_error<InvalidInput>([&] { read_mesh(dir / "m.3ds"); }, {"m.3ds", "'.3ds'", ".obj, .ply, .off or .stl"});
  expect_error<InvalidInput>([&] { write_mesh(dir / "m.3ds", make_cube()); }, {"m.3ds"});
  // The one-file sequence formats are named as such, not as unknown.
  expect_error<InvalidInput>([&] { write_mesh(dir / "m.glb", make_cube()); }, {"m.glb", ".glb holds a sequence"});
  EXPECT_TRUE(dir.entries().empty());
}

TEST(MeshIoErrors, ObjGarbledAndTruncated) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir, "a.obj", "v 0 0 0\nv 1 x 0\n", {"a.obj:2:", "'x'"});
  expect_read_error<InvalidInput>(dir, "b.obj", "v 0 0 0\nv 1 0 0\nv 0 1", {"b.obj:3:", "truncated"});
  expect_read_error<InvalidInput>(dir, "c.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", {":4:", "corner"});
  expect_read_error<InvalidInput>(dir, "d.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 q\n", {":4:", "'q'"});
}

TEST(MeshIoErrors, ObjFaceIndexOutOfRange) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir, "r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n",
                                  {"r.obj:5:", "index 4", "out of range"});
  expect_read_error<InvalidInput>(dir, "z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
                                  {":4:", "index 0"});
  expect_read_error<InvalidInput>(dir, "n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n",
                                  {":4:", "-4"});
}

TEST(MeshIoErrors, ObjNanAndInf) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir, "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
                                  {"nan.obj:2:", "NaN or infinite"});
  expect_read_error<InvalidInput>(dir, "inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n",
                                  {"inf.obj:3:", "NaN or infinite"});
}

TEST(MeshIoErrors, EmptyMeshes) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir, "e.obj", "", {"no vertices"});
  expect_read_error<InvalidInput>(dir, "p.obj", "v 0 0 0\nv 1 0 0\n", {"no faces"});
  expect_read_error<InvalidInput>(dir, "e.off", "", {"empty"});
  expect_read_error<InvalidInput>(
      dir, "e.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n", {"no vertices"});
}

TEST(MeshIoErrors, PlyHeaderProblems) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir, "a.ply", "plx\n", {"a.ply:1:", "not a PLY"});
  expect_read_error<InvalidInput>(dir, "b.ply", "ply\nformat ascii 1.0\nelement vertex 3\n",
                                  {"b.ply:", "end_header", "truncated"});
  expect_read_error<InvalidInput>(dir, "c.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n",
                                  {"c.ply:4:", "unknown property type 'flot'"});
  expect_read_error<InvalidInput>(dir, "d.ply", "ply\nformat utf8 1.0\nend_header\n",
                                  {"d.ply:2:", "unknown PLY format"});
  expect_read_error<InvalidInput>(
      dir, "f.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
      {"f.ply:3:", "lacks an x, y or z"});
}

std::string ply_header(const char* format, int vertices, int faces) {
  return std::string("ply\nformat ") + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

TEST(MeshIoErrors, PlyAsciiBodyProblems) {
  TempDir dir;
  const std::string head = ply_header("ascii", 3, 1);  // 9 header lines
  expect_read_error<InvalidInput>(dir, "t.ply", head + "0 0 0\n1 0 0\n",
                                  {"t.ply", "vertex 2 of 3", "truncated"});
  expect_read_error<InvalidInput>(dir, "g.ply", head + "0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n",
                                  {"g.ply:11:", "'zz'"});
  expect_read_error<InvalidInput>(dir, "r.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                                  {"r.ply:13:", "uses vertex 3", "3 vertices"});
  expect_read_error<InvalidInput>(dir, "n.ply", head + "0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n",
                                  {"n.ply:12:", "NaN or infinite"});
  expect_read_error<InvalidInput>(dir, "s.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
                                  {"s.ply:13:", "too few values"});
}

TEST(MeshIoErrors, PlyBinaryTruncated) {
  TempDir dir;
  write_mesh(dir / "full.ply", make_cube());
  const std::string bytes = test::read_text(dir / "full.ply");
  for (std::size_t cut : {bytes.size() - 1, bytes.size() - 40, bytes.find("end_header") + 11 + 30}) {
    expect_read_error<InvalidInput>(dir, "cut.ply", bytes.substr(0, cut), {"cut.ply", "truncated"});
  }
}

TEST(MeshIoErrors, PlyBinaryElementsWithoutPropertiesTakeNoTime) {
  TempDir dir;
  write_mesh(dir / "cube.ply", make_cube());
  std::string bytes = test::read_text(dir / "cube.ply");
  // An element with no properties and a count of 2^64 - 1 before the data: once a hang.
  const std::string marker = "end_header\n";
  bytes.insert(bytes.find(marker), "element nothing 18446744073709551615\n");
  write_text(dir / "empty_items.ply", bytes);
  const Mesh m = read_mesh(dir / "empty_items.ply");
  EXPECT_EQ(m.V, make_cube().V);
  EXPECT_EQ(m.F, make_cube().F);
}

TEST(MeshIoErrors, PlyBinaryIndexOutOfRangeAndNan) {
  TempDir dir;
  Mesh m = make_cube();
  write_mesh(dir / "ok.ply", m);
  std::string bytes = test::read_text(dir / "ok.ply");
  // Patch the first face's first index (after the 8 doubles x 3 and the list count) to 99.
  const std::size_t data = bytes.find("end_header\n") + 11;
  std::string bad = bytes;
  const int32_t big = 99;
  std::memcpy(&bad[data + 8 * 24 + 1], &big, 4);
  expect_read_error<InvalidInput>(dir, "range.ply", bad, {"range.ply", "face 0 of 12", "uses vertex 99"});
  bad = bytes;
  const double nan = std::nan("");
  std::memcpy(&bad[data + 8 * 3], &nan, 8);
  expect_read_error<InvalidInput>(dir, "nan.ply", bad, {"nan.ply", "vertex 1", "NaN"});
}

TEST(MeshIoErrors, OffProblems) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir, "a.off", "PFF\n3 1 0\n", {"a.off:1:", "not an OFF"});
  expect_read_error<InvalidInput>(dir, "b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n",
                                  {"b.off:", "2 of 3 vertices", "truncated"});
  expect_read_error<InvalidInput>(dir, "c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n",
                                  {"c.off:6:", "uses vertex 5"});
  expect_read_error<InvalidInput>(dir, "d.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n",
                                  {"d.off:5:", "NaN or infinite"});
  expect_read_error<InvalidInput>(dir, "e.off", "OFF\nthree 1 0\n", {"e.off:2:", "counts"});
  expect_read_error<InvalidInput>(dir, "f.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n", {"f.off", "0 of 1 faces"});
  // Counts far beyond the file once threw std::bad_alloc, reported as an internal error.
  expect_read_error<InvalidInput>(dir, "huge.off", "OFF\n4000000000 1 0\n0 0 0\n",
                                  {"huge.off:2:", "4000000000 vertices", "truncated"});
  expect_read_error<InvalidInput>(dir, "huger.off", "OFF\n9200000000000000000 0 0\n", {"huger.off", "more than"});
}

TEST(MeshIoErrors, DegenerateFacesAreAWarningNotAnError) {
  TempDir dir;
  write_text(dir / "d.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 3\n");
  std::vector<std::string> warnings;
  log::ScopedSink sink([&](log::Level l, std::string_view m) {
    if (l == log::Level::kWarn) warnings.emplace_back(m);
  });
  const MeshFile f = read_mesh_file(dir / "d.obj");
  EXPECT_EQ(f.degenerate_faces, 2);  // a collinear one and a repeated-index one
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("d.obj"), std::string::npos);
  EXPECT_NE(warnings[0].find("2 degenerate"), std::string::npos);
  EXPECT_NE(warnings[0].find("face 1"), std::string::npos);
}

TEST(MeshIoErrors, WritingAnInvalidMeshIsRefusedAndWritesNothing) {
  TempDir dir;
  Mesh m = make_cube();
  m.F(5, 2) = 8;
  expect_error<InvalidInput>([&] { write_mesh(dir / "bad.obj", m); }, {"bad.obj", "face 5", "vertex 8"});
  m = make_cube();
  m.V(2, 1) = std::numeric_limits<double>::infinity();
  expect_error<InvalidInput>([&] { write_mesh(dir / "bad.ply", m); }, {"bad.ply", "vertex 2"});
  EXPECT_TRUE(dir.entries().empty());
}

TEST(MeshIoErrors, WritingIntoAMissingFolder) {
  TempDir dir;
  expect_error<IoError>([&] { write_mesh(dir / "no" / "m.obj", make_cube()); },
                        {"m.obj", "does not exist"});
}

}  // namespace
}  // namespace tstn::geometry
