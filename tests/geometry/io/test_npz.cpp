#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "npz_writer.h"
#include "tstn/geometry/io/npz.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::expect_error;
using test::NpyOut;
using test::TempDir;

TEST(Npy, DtypesByteOrdersAndFortranOrder) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 6};
  for (const char* dtype : {"<f8", "<f4", ">f8", "<i4", "<u4", "|u1"}) {
    for (bool fortran : {false, true}) {
      SCOPED_TRACE(std::string(dtype) + (fortran ? " F" : " C"));
      const NpyArray a = parse_npy(test::npy_bytes({"x", {2, 3}, v, dtype, fortran}), "x.npy");
      EXPECT_EQ(a.shape, (std::vector<std::int64_t>{2, 3}));
      EXPECT_EQ(a.values, v);  // always C order after reading
    }
  }
  // A 3-D Fortran array.
  std::vector<double> w(24);
  for (int i = 0; i < 24; ++i) w[static_cast<std::size_t>(i)] = i * 0.5;
  EXPECT_EQ(parse_npy(test::npy_bytes({"y", {2, 3, 4}, w, "<f8", true}), "y").values, w);
  const NpyArray flags = parse_npy(test::npy_bytes({"b", {3}, {1, 0, 1}, "|b1"}), "b");
  EXPECT_EQ(flags.values, (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(flags.shape_string(), "(3,)");
}

TEST(Npy, BadArraysAreRefusedByName) {
  std::string bytes = test::npy_bytes({"x", {4, 3}, std::vector<double>(12, 1.0)});
  expect_error<InvalidInput>([&] { parse_npy(bytes.substr(0, bytes.size() - 8), "m.npz:x"); }, {"m.npz:x", "truncated"});
  expect_error<InvalidInput>([&] { parse_npy("PK\x03\x04 not npy", "z"); }, {"magic"});
  std::string text = test::npy_bytes({"s", {2}, {0, 0}, "|u1"});
  text.replace(text.find("|u1"), 3, "<U3");
  expect_error<InvalidInput>([&] { parse_npy(text, "names"); }, {"names", "<U3", "not numeric"});
}

TEST(Npz, StoredAndDeflatedEntries) {
  TempDir dir;
  for (bool deflate : {false, true}) {
    const auto path = dir / (deflate ? "d.npz" : "s.npz");
    test::write_npz(path, {{"a", {2, 2}, {1, 2, 3, 4}}, {"b", {3}, {7, 8, 9}, "<i4"}}, deflate);
    const NpzFile npz(path);
    EXPECT_EQ(npz.keys(), (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(npz.matrix("a", 2, 2)(1, 0), 3.0);
    EXPECT_EQ(npz.matrix("b", 3, 1)(2, 0), 9.0);
    expect_error<InvalidInput>([&] { npz.array("c"); }, {path.string(), "no key 'c'", "a, b"});
    expect_error<InvalidInput>([&] { npz.matrix("a", 3, 2); }, {"'a' has shape (2, 2), expected (3, 2)"});
  }
  test::write_text(dir / "bad.npz", "this is not a zip archive at all, just text");
  expect_error<InvalidInput>([&] { NpzFile f(dir / "bad.npz"); }, {"bad.npz", "not a zip"});
  expect_error<IoError>([&] { NpzFile f(dir / "none.npz"); }, {"none.npz"});
}

// A synthetic SMPL-layout model: an icosphere skin, three joints in a chain, four shape and
// 9 (J - 1) pose blend shapes, random but fixed.

}  // namespace
}  // namespace tstn::geometry
