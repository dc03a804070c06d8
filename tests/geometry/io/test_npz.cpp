#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "npz_writer.h"
#include "tstn/geometry/io/npz.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

// The largest single request to operator new while `watching`: what a reader allocates up front,
// measured inside this process without depending on what other tests left in its high-water mark.
namespace {
std::atomic<bool> watching{false};
std::atomic<std::size_t> largest_request{0};

void* allocate(std::size_t n) {
  if (watching.load(std::memory_order_relaxed)) {
    std::size_t seen = largest_request.load();
    while (n > seen && !largest_request.compare_exchange_weak(seen, n)) {
    }
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The nothrow forms too, so that every plain new and delete of this binary pairs malloc with free.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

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

// The central directory's first entry, found by its signature.
std::size_t central_entry(const std::string& zip) { return zip.find(std::string("PK\x01\x02", 4)); }

void put_u16(std::string& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<char>(v & 0xFF);
  b[at + 1] = static_cast<char>(v >> 8);
}
void put_u32(std::string& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<char>((v >> (8 * k)) & 0xFF);
}

TEST(Npz, ADirectoryWhoseExtraFieldOverrunsTheFileIsCorrupt) {
  TempDir dir;
  test::write_npz(dir / "ok.npz", {{"a", {2, 2}, {1, 2, 3, 4}}}, false);
  std::string zip = test::read_text(dir / "ok.npz");
  const std::size_t entry = central_entry(zip);
  ASSERT_NE(entry, std::string::npos);
  put_u16(zip, entry + 30, 0xFFFF);  // extra_len far past the end: once read past the buffer
  test::write_text(dir / "extra.npz", zip);
  expect_error<InvalidInput>([&] { NpzFile f(dir / "extra.npz"); }, {"extra.npz", "corrupt at entry 0", "past the end"});
}

TEST(Npz, ADeclaredSizeIsNotAllocatedBeforeTheDataBearsItOut) {
  TempDir dir;
  test::write_npz(dir / "ok.npz", {{"a", {64}, std::vector<double>(64, 1.0)}}, true);
  std::string zip = test::read_text(dir / "ok.npz");
  // 60 MB, from a file of a few hundred bytes: under the cap below, so the inflation itself must
  // not trust it (a 10 KB file once declared 1.5 GiB and got it up front).
  const std::uint32_t huge = 60u * 1024u * 1024u;
  put_u32(zip, 22, huge);                       // the local header's uncompressed size
  put_u32(zip, central_entry(zip) + 24, huge);  // and the directory's
  test::write_text(dir / "bomb.npz", zip);
  const NpzFile npz(dir / "bomb.npz");
  largest_request = 0;
  watching = true;
  expect_error<InvalidInput>([&] { npz.array("a"); }, {"bomb.npz", "declared 62914560 bytes"});
  watching = false;
  EXPECT_GT(largest_request.load(), 0u);  // the watch saw the reader's buffers
  // The reader reserves 4 times the compressed bytes and 1 MiB at most.
  EXPECT_LT(largest_request.load(), 2u << 20) << "bytes in one allocation, not the 60 MB declared";
  // Beyond 64 MB, an entry may not claim more than 100 times its compressed bytes.
  put_u32(zip, 22, 1536u * 1024u * 1024u);
  put_u32(zip, central_entry(zip) + 24, 1536u * 1024u * 1024u);
  test::write_text(dir / "bomb.npz", zip);
  expect_error<InvalidInput>([&] { NpzFile(dir / "bomb.npz").array("a"); }, {"bomb.npz", "inflates to 1610612736 bytes"});
}

// Issue 29, defect 14: a 364 KB entry that really inflated to 374 MB (zeros) took 798 MB.
TEST(Npz, AnEntryThatReallyInflatesPastTheCapIsRefusedBeforeInflating) {
  TempDir dir;
  test::write_npz(dir / "zeros.npz", {{"poses", {80000, 128}, std::vector<double>(80000 * 128, 0.0)}}, true);  // 82 MB
  EXPECT_LT(std::filesystem::file_size(dir / "zeros.npz"), 1u << 20);
  const NpzFile npz(dir / "zeros.npz");
  expect_error<InvalidInput>([&] { npz.array("poses"); }, {"zeros.npz", "'poses'", "64 MB + 100:1", "numpy.savez"});
  EXPECT_EQ(npz.leading_rows("poses", 10).shape, (std::vector<std::int64_t>{10, 128}));  // a few rows need little
  test::write_npz(dir / "stored.npz", {{"poses", {80000, 128}, std::vector<double>(80000 * 128, 0.0)}}, false);
  EXPECT_EQ(NpzFile(dir / "stored.npz").array("poses").shape[0], 80000);  // stored: its size is the file's
}

TEST(Npz, LeadingRowsInflateOnlyThoseRows) {
  TempDir dir;
  std::vector<double> big(20000 * 30), small = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i % 977) * 0.25;
  for (bool deflate : {false, true}) {
    SCOPED_TRACE(deflate ? "deflated" : "stored");
    const auto path = dir / (deflate ? "d.npz" : "s.npz");
    test::write_npz(path, {{"c", {20000, 30}, big}, {"f", {4, 3}, small, "<f4", true}}, deflate);
    const NpzFile npz(path);
    const NpyArray five = npz.leading_rows("c", 5);
    EXPECT_EQ(five.shape, (std::vector<std::int64_t>{5, 30}));
    EXPECT_EQ(five.values, std::vector<double>(big.begin(), big.begin() + 150));
    EXPECT_EQ(npz.leading_rows("c", 100000).values, big);  // more rows than the file: all of them
    EXPECT_EQ(npz.leading_rows("c", 0).shape, (std::vector<std::int64_t>{0, 30}));
    const NpyArray fortran = npz.leading_rows("f", 2);  // not a prefix of the data: read whole, then trimmed
    EXPECT_EQ(fortran.values, std::vector<double>(small.begin(), small.begin() + 6));
    const Eigen::MatrixXd m = npz.matrix("c", 3, 30, 3);
    EXPECT_EQ(m(2, 29), big[89]);
    expect_error<InvalidInput>([&] { npz.matrix("c", 20000, 30, 3); }, {"'c' has shape (3, 30), expected (20000, 30)"});
  }
  // Damage the deflate stream near its end: reading it all fails, the first rows never reach it.
  test::write_npz(dir / "damaged.npz", {{"c", {20000, 30}, big}}, true);
  std::string zip = test::read_text(dir / "damaged.npz");
  const std::size_t end = central_entry(zip);
  for (std::size_t k = end - 40; k < end - 8; ++k) zip[k] = static_cast<char>(zip[k] ^ 0x5A);
  test::write_text(dir / "damaged.npz", zip);
  const NpzFile damaged(dir / "damaged.npz");
  expect_error<InvalidInput>([&] { damaged.array("c"); }, {"damaged.npz", "'c'"});
  EXPECT_EQ(damaged.leading_rows("c", 5).values, std::vector<double>(big.begin(), big.begin() + 150));
}

}  // namespace
}  // namespace tstn::geometry
