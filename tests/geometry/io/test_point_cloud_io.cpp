// PCD clouds in all three encodings, PLY and OBJ clouds through allow_point_cloud, and the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/point_cloud_io.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::expect_error;

const char* kHeader =
    "# .PCD v0.7 - Point Cloud Data file format\n"
    "VERSION 0.7\n"
    "FIELDS x y z rgb normal_x normal_y normal_z\n"
    "SIZE 4 4 4 4 4 4 4\n"
    "TYPE F F F U F F F\n"
    "COUNT 1 1 1 1 1 1 1\n"
    "WIDTH 4\n"
    "HEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\n"
    "POINTS 4\n";

// The four points: the third is one of PCL's invalid (NaN) points.
const float kPoints[4][7] = {{0.5f, 1.0f, -2.0f, 0.0f, 0.0f, 0.0f, 1.0f},
                             {1.5f, 0.25f, 3.0f, 0.0f, 1.0f, 0.0f, 0.0f},
                             {NAN, NAN, NAN, 0.0f, 0.0f, 0.0f, 1.0f},
                             {-1.0f, -0.5f, 0.125f, 0.0f, 0.0f, -1.0f, 0.0f}};

std::string record(int i) {
  std::string out(7 * 4, '\0');
  for (int k = 0; k < 7; ++k) {
    if (k == 3) {
      const std::uint32_t rgb = 0x00ff8800u;
      std::memcpy(&out[4 * k], &rgb, 4);
    } else {
      std::memcpy(&out[4 * k], &kPoints[i][k], 4);
    }
  }
  return out;
}

void expect_the_points(const PointCloudFile& cloud) {
  ASSERT_EQ(cloud.points.rows(), 3);
  EXPECT_EQ(cloud.dropped_points, 1);
  ASSERT_EQ(cloud.normals.rows(), 3);
  const int kept[3] = {0, 1, 3};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(cloud.points(r, k), kPoints[kept[r]][k]);
      EXPECT_EQ(cloud.normals(r, k), kPoints[kept[r]][4 + k]);
    }
  }
}

TEST(PointCloudIo, PcdAsciiBinaryAndCompressedGiveTheSamePoints) {
  std::string ascii = std::string(kHeader) + "DATA ascii\n";
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 7; ++k) {
      ascii += (k == 3 ? std::string("4286611456") : (std::isnan(kPoints[i][k]) ? std::string("nan") : std::to_string(kPoints[i][k])));
      ascii += k < 6 ? " " : "\n";
    }
  }
  expect_the_points(parse_pcd(ascii, "a.pcd"));

  std::string binary = std::string(kHeader) + "DATA binary\n";
  for (int i = 0; i < 4; ++i) binary += record(i);
  expect_the_points(parse_pcd(binary, "b.pcd"));

  // binary_compressed: the columns field by field, LZF-coded as literal runs of at most 32 bytes.
  std::string columns;
  for (int k = 0; k < 7; ++k) {
    for (int i = 0; i < 4; ++i) columns += record(i).substr(4 * static_cast<std::size_t>(k), 4);
  }
  std::string lzf;
  for (std::size_t at = 0; at < columns.size(); at += 32) {
    const std::size_t n = std::min<std::size_t>(32, columns.size() - at);
    lzf += static_cast<char>(n - 1);
    lzf += columns.substr(at, n);
  }
  std::string compressed = std::string(kHeader) + "DATA binary_compressed\n";
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), static_cast<std::uint32_t>(columns.size())};
  compressed.append(reinterpret_cast<const char*>(sizes), 8);
  compressed += lzf;
  expect_the_points(parse_pcd(compressed, "c.pcd"));
}

TEST(PointCloudIo, LzfBackReferencesAreFollowed) {
  // Three points with x = y = z = 1: the x column is 12 bytes "abcd" x 3, coded as a literal of
  // 4 bytes and a back reference of length 8 at distance 4; y and z the same.
  const char* header = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary_compressed\n";
  const float one = 1.0f;
  std::string lzf;
  for (int column = 0; column < 3; ++column) {
    lzf += static_cast<char>(3);
    lzf.append(reinterpret_cast<const char*>(&one), 4);
    lzf += static_cast<char>((8 - 2) << 5);  // length 8, high bits of distance - 1 = 0
    lzf += static_cast<char>(3);             // distance 4
  }
  std::string bytes = header;
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), 36u};
  bytes.append(reinterpret_cast<const char*>(sizes), 8);
  bytes += lzf;
  const PointCloudFile cloud = parse_pcd(bytes, "lzf.pcd");
  ASSERT_EQ(cloud.points.rows(), 3);
  EXPECT_TRUE((cloud.points.array() == 1.0).all());
  EXPECT_EQ(cloud.normals.rows(), 0);
}

TEST(PointCloudIo, MalformedPcdNamesTheFileAndLine) {
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  expect_error<InvalidInput>([&] { parse_pcd(head + "DATA ascii\n1 2 3\n", "short.pcd"); }, {"short.pcd", "truncated"});
  expect_error<InvalidInput>([&] { parse_pcd(head + "DATA ascii\n1 2 3\n4 5\n", "few.pcd"); }, {"few.pcd:11", "2 values"});
  expect_error<InvalidInput>([&] { parse_pcd(head + "DATA ascii\n1 2 3\n4 x 6\n", "nan.pcd"); }, {"'x' is not a number"});
  expect_error<InvalidInput>([&] { parse_pcd(head + "DATA binary\n" + std::string(12, '\0'), "bin.pcd"); }, {"bin.pcd", "truncated"});
  expect_error<InvalidInput>([&] { parse_pcd(head + "DATA zip\n", "zip.pcd"); }, {"unknown DATA 'zip'"});
  expect_error<InvalidInput>([&] { parse_pcd("FIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nPOINTS 1\nDATA ascii\n1 2\n", "ab.pcd"); },
                             {"no x, y and z"});
  expect_error<InvalidInput>([&] { parse_pcd("VERSION 0.7\nFIELDS x y z\nSIZE 4 4\n", "size.pcd"); }, {"size.pcd:3", "SIZE has 2 entries"});
  expect_error<InvalidInput>([&] { parse_pcd("hello\n", "text.pcd"); }, {"unexpected header line"});
  expect_error<InvalidInput>([&] { parse_pcd(head + "DATA ascii\nnan nan nan\nnan nan nan\n", "void.pcd"); }, {"no point with finite"});
  const std::string big = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 99999999999\nDATA binary\n";
  expect_error<InvalidInput>([&] { parse_pcd(big, "big.pcd"); }, {"more than the file can hold"});
  const std::string packed = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 1\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {2u, 12u};
  expect_error<InvalidInput>([&] { parse_pcd(packed + std::string(reinterpret_cast<const char*>(sizes), 8) + std::string("\x1f\x00", 2), "lzf.pcd"); },
                             {"corrupt"});
}

// Issue 29, defect 13: a 30 KB binary_compressed file (a field of COUNT 4096 and SIZE 8, POINTS
// 30000) took 1,028 MB before its LZF was found corrupt; an ascii file declaring 3 million points in
// 3 MB took 1.85 times the memory bound. Both are refused from the header.
TEST(PointCloudIo, ADeclaredCountBeyondWhatTheDataCanHoldIsRefusedBeforeAllocating) {
  std::string packed = "FIELDS x y z pad\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 4096\nPOINTS 30000\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {30000u, 30000u * (12u + 4096u * 8u)};
  packed += std::string(reinterpret_cast<const char*>(sizes), 8) + std::string(30000, '\x1f');
  expect_error<InvalidInput>([&] { parse_pcd(packed, "bomb.pcd"); }, {"bomb.pcd:6", "30000 points", "more than the file can hold"});
  std::string ascii = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 3000000\nDATA ascii\n";
  for (int i = 0; i < 100000; ++i) ascii += "1 2 3 4 5 6\n";  // 1.2 MB: at most 200,001 points
  expect_error<InvalidInput>([&] { parse_pcd(ascii, "many.pcd"); }, {"many.pcd:6", "3000000 points"});
  // A compressed size no LZF stream can expand to.
  std::string claim = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 1000\nDATA binary_compressed\n";
  const std::uint32_t claimed[2] = {100u, 12000u};
  claim += std::string(reinterpret_cast<const char*>(claimed), 8) + std::string(100, '\x1f') + std::string(100, ' ');
  expect_error<InvalidInput>([&] { parse_pcd(claim, "claim.pcd"); }, {"claims 12000 bytes from 100"});
}

// Issue 29, defect 23: POINTS 100 over 1993 lines of data dropped the other points in silence.
TEST(PointCloudIo, MorePointsThanDeclaredAreAnError) {
  std::string ascii = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n\n";
  EXPECT_EQ(parse_pcd(ascii, "two.pcd").points.rows(), 2);  // trailing blank lines are fine
  expect_error<InvalidInput>([&] { parse_pcd(ascii + "7 8 9\n", "three.pcd"); },
                             {"three.pcd:10", "more than the 2 points the header declares"});
}

TEST(PointCloudIo, PlyAndObjCloudsReadWithAllowPointCloud) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nend_header\n0 0 1 0 0 1\n1 2 3 1 0 0\n";
  expect_error<InvalidInput>([&] { parse_mesh(ply, MeshFormat::kPly, "cloud.ply"); }, {"no faces", "point cloud"});
  MeshReadOptions o;
  o.allow_point_cloud = true;
  const MeshFile cloud = parse_mesh(ply, MeshFormat::kPly, "cloud.ply", o);
  EXPECT_EQ(cloud.mesh.V.rows(), 2);
  EXPECT_EQ(cloud.mesh.F.rows(), 0);
  ASSERT_EQ(cloud.normals.rows(), 2);
  EXPECT_EQ(cloud.normals.row(1), Eigen::RowVector3d(1, 0, 0));
  EXPECT_EQ(parse_mesh("v 0 0 0\nv 1 1 1\n", MeshFormat::kObj, "cloud.obj", o).mesh.V.rows(), 2);
  expect_error<InvalidInput>([&] { parse_mesh("", MeshFormat::kObj, "empty.obj", o); }, {"empty.obj", "no vertices"});
}

}  // namespace
}  // namespace tstn::geometry
