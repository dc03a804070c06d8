// The record check runs before libtorch reads a checkpoint (issue 29, defects 6 and 7): hand-built
// archives of known shape, each hostile one refused with the record or tensor at fault.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.h"
#include "torch_pickle.h"
#include "zip_writer.h"
#include "tstn/geometry/core/error.h"
#include "tstn/network/model/internal/checkpoint_records.h"

namespace tstn::network {
namespace {

using internal::check_checkpoint_records;
using test::checkpoint_zip;
using test::expect_error;
using test::PickledTensor;
using test::tensors_pickle;
using test::ZipOut;

// A (2, 3) float tensor over a 24-byte record, and a (4, 3) long one over 96 bytes.
std::vector<PickledTensor> good_tensors() {
  return {{"FloatStorage", "0", 6, 0, {2, 3}, {3, 1}}, {"LongStorage", "1", 12, 0, {4, 3}, {3, 1}}};
}
std::vector<ZipOut> good_records() {
  return {{"archive/data/0", std::string(24, '\0'), {}, false}, {"archive/data/1", std::string(96, '\0'), {}, false}};
}

std::string archive_with(const std::vector<PickledTensor>& tensors, const std::vector<ZipOut>& records = good_records()) {
  return checkpoint_zip(tensors_pickle(tensors), records);
}

TEST(CheckpointRecords, AWellFormedArchivePassesAndIsCounted) {
  const auto report = check_checkpoint_records(archive_with(good_tensors()), "m.pt");
  EXPECT_EQ(report.pickles, 1);
  EXPECT_EQ(report.storages, 2);
  EXPECT_EQ(report.tensors, 2);
  // A transposed view (strides 1, 2 over (3, 2)) and a broadcast (stride 0) stay inside: allowed.
  auto views = good_tensors();
  views[0].sizes = {3, 2};
  views[0].strides = {1, 3};
  views[1].sizes = {1000, 3};
  views[1].strides = {0, 1};
  EXPECT_EQ(check_checkpoint_records(archive_with(views), "m.pt").tensors, 2);
  // An empty tensor reads nothing, whatever its strides.
  views[1].sizes = {0, 3};
  views[1].strides = {1000000, 1};
  EXPECT_EQ(check_checkpoint_records(archive_with(views), "m.pt").tensors, 2);
}

// Defect 6: a 16M-element storage on a 46 KB record, shape (5242880, 3) or stride 16M.
TEST(CheckpointRecords, AStorageLargerThanItsRecordIsRefused) {
  auto t = good_tensors();
  t[1].numel = 16 * 1024 * 1024;
  t[1].sizes = {5242880, 3};
  const std::vector<ZipOut> records = {{"archive/data/0", std::string(24, '\0'), {}, false},
                                       {"archive/data/1", std::string(46 * 1024, '\0'), {}, false}};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t, records), "big.pt"); },
                           {"big.pt", "archive/data.pkl", "declares 16777216 elements of 8 bytes",
                            "archive/data/1", "holds 47104 bytes"});
}

TEST(CheckpointRecords, ShapesStridesAndOffsetsOutsideTheStorageAreRefused) {
  auto t = good_tensors();
  t[1].sizes = {5242880, 3};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); },
                           {"m.pt", "tensor 1", "reach element 15728639", "holds 12"});
  t = good_tensors();
  t[1].strides = {16 * 1024 * 1024, 1};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); }, {"tensor 1", "reach element"});
  // Defect 7: a storage offset of 4096.
  t = good_tensors();
  t[1].offset = 4096;
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); }, {"tensor 1", "offset 4096"});
  t = good_tensors();
  t[0].offset = -1;
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); }, {"storage offset -1"});
  t = good_tensors();
  t[0].strides = {-3, 1};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); }, {"non-negative"});
  // Sizes and strides whose reach overflows 64 bits.
  t = good_tensors();
  t[0].sizes = {std::int64_t{1} << 40, std::int64_t{1} << 40};
  t[0].strides = {std::int64_t{1} << 40, std::int64_t{1} << 40};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); }, {"more elements than any file"});
  t = good_tensors();
  t[0].strides = {3};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); }, {"2 sizes and 1 strides"});
}

// Defect 7: archive/data/0 cut to 96 bytes; a record named but absent; a key that is not a number.
TEST(CheckpointRecords, ARecordShorterThanItsStorageOrMissingIsRefused) {
  auto t = good_tensors();
  t[0].numel = 1000;
  t[0].sizes = {10, 3};
  const std::vector<ZipOut> cut = {{"archive/data/0", std::string(96, '\0'), {}, false},
                                   {"archive/data/1", std::string(96, '\0'), {}, false}};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t, cut), "cut.pt"); },
                           {"cut.pt", "declares 1000 elements of 4 bytes", "archive/data/0", "holds 96 bytes"});
  const std::vector<ZipOut> one = {{"archive/data/1", std::string(96, '\0'), {}, false}};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(good_tensors(), one), "m.pt"); },
                           {"archive/data/0", "which the file lacks"});
  t = good_tensors();
  t[0].key = "../data.pkl";
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); }, {"storage '../data.pkl'"});
  t = good_tensors();
  t[0].storage = "StringStorage";
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(t), "m.pt"); }, {"torch.StringStorage"});
}

TEST(CheckpointRecords, MalformedPicklesAndArchivesAreRefused) {
  const std::string pickle = tensors_pickle(good_tensors());
  // Cut short, without STOP, with an opcode libtorch never writes, and nested past any checkpoint.
  expect_error<ModelError>([&] { check_checkpoint_records(checkpoint_zip(pickle.substr(0, 40), good_records()), "m.pt"); },
                           {"m.pt", "archive/data.pkl"});
  expect_error<ModelError>(
      [&] { check_checkpoint_records(checkpoint_zip(pickle.substr(0, pickle.size() - 1), good_records()), "m.pt"); },
      {"without its STOP"});
  expect_error<ModelError>([&] { check_checkpoint_records(checkpoint_zip("\x80\x02\xff.", good_records()), "m.pt"); },
                           {"opcode 0xff"});
  std::string deep = "\x80\x02)";
  for (int k = 0; k < 100000; ++k) deep += '\x85';  // TUPLE1, 100,000 deep
  deep += '.';
  expect_error<ModelError>([&] { check_checkpoint_records(checkpoint_zip(deep, good_records()), "m.pt"); },
                           {"nests tuples deeper than 100"});
  expect_error<ModelError>([&] { check_checkpoint_records(checkpoint_zip("\x80\x02h\x07.", good_records()), "m.pt"); },
                           {"memo entry 7"});
  expect_error<ModelError>([&] { check_checkpoint_records(checkpoint_zip("\x80\x02t.", good_records()), "m.pt"); },
                           {"no MARK"});
  // A LONG_BINPUT of a far key: libtorch reserves twice the key's entries (fuzz_checkpoint found a
  // 4 GiB request). Keys numbered from 0 up pass: an empty tuple stored as 0, then as 1.
  expect_error<ModelError>(
      [&] { check_checkpoint_records(checkpoint_zip(std::string("\x80\x02)r\x00\x00\x00\x10.", 9), good_records()), "m.pt"); },
      {"memo entry 268435456", "after only 0 entries"});
  expect_error<ModelError>(
      [&] { check_checkpoint_records(checkpoint_zip(std::string("\x80\x02)q\x00q\x01q\x03.", 10), good_records()), "m.pt"); },
      {"memo entry 3 after only 2 entries"});
  // A compressed record (a zip bomb's way in), and bytes that are no zip at all.
  std::vector<ZipOut> records = good_records();
  records[0].deflated = true;
  records[0].body = std::string("\x03\x00", 2);  // an empty deflate stream, claiming 24 bytes
  expect_error<ModelError>([&] { check_checkpoint_records(checkpoint_zip(pickle, records), "m.pt"); },
                           {"archive/data/0", "compressed"});
  expect_error<ModelError>([&] { check_checkpoint_records("hello", "text.pt"); }, {"text.pt", "corrupt"});
  const std::string whole = archive_with(good_tensors());
  expect_error<ModelError>([&] { check_checkpoint_records(whole.substr(0, whole.size() / 2), "half.pt"); },
                           {"half.pt", "corrupt"});
}

}  // namespace
// The TorchScript code that libtorch writes for tstn's modules, line shapes taken from real
// checkpoints (a training checkpoint's optimiser state included): all accepted.
constexpr const char* kTstnCode =
    "class Module(Module):\n"
    "  __parameters__ = [\"weight\", \"bias\", ]\n"
    "  __buffers__ = []\n"
    "  __annotations__ = []\n"
    "  meta : str\n"
    "  weight : Tensor\n"
    "  betas : Tuple[float, float]\n"
    "  generator : __torch__.___torch_mangle_0.Module\n"
    "  __annotations__[\"param_groups/size\"] = Tensor\n"
    "  __annotations__[\"0x55a1d47ef1a0\"] = __torch__.___torch_mangle_19.Module\n";

TEST(CheckpointCode, TheDeclarationsTstnWritesPass) {
  EXPECT_NO_THROW(internal::check_checkpoint_code(kTstnCode, "code/__torch__.py", "m.pt"));
  EXPECT_NO_THROW(internal::check_checkpoint_code("", "code/__torch__.py", "m.pt"));
  EXPECT_NO_THROW(internal::check_checkpoint_code("op_version_set = 1\nimport __torch__.x\n\n", "code/a.py", "m.pt"));
}

// Issue 29: libtorch compiles a file's classes, and calls __setstate__ where a pickle builds an
// object through it; TorchScript reaches no file, but can loop or allocate without end. Anything
// but a declaration is refused, with the record and line.
TEST(CheckpointCode, MethodsAndAnythingButDeclarationsAreRefused) {
  const std::string base = kTstnCode;
  expect_error<ModelError>(
      [&] {
        internal::check_checkpoint_code(base + "  def __setstate__(self, state: Tuple[int]) -> None:\n    while True:\n      pass\n",
                                        "code/__torch__.py", "m.pt");
      },
      {"m.pt", "line 11", "code/__torch__.py", "defines a method", "def __setstate__", "not written by tstn"});
  for (const char* line : {"  x : Tensor = torch.zeros([1000000000])", "  __buffers__ = [\"a\"] + [\"b\"]",
                           "  __parameters__ = [\"a\\\", ]", "  __annotations__[\"a\"] = f()", "class M(Module): pass",
                           "x = 1", "   weight : Tensor", "  weight : Tensor  # note", "import os; os.system(\"x\")",
                           "  \x01 : Tensor"}) {
    SCOPED_TRACE(line);
    expect_error<ModelError>([&] { internal::check_checkpoint_code(base + line + "\n", "code/a.py", "m.pt"); },
                             {"line 11", "not an attribute declaration"});
  }
}

// A stored code record is checked with the archive; a deflated one is left to the caller (it
// inflates it through libtorch's reader), and is listed.
TEST(CheckpointCode, StoredCodeIsCheckedWithTheArchiveAndDeflatedCodeListed) {
  auto records = good_records();
  records.push_back({"archive/code/__torch__.py", kTstnCode, {}, false});
  const auto report = check_checkpoint_records(archive_with(good_tensors(), records), "m.pt");
  EXPECT_EQ(report.code_records, 1);
  EXPECT_TRUE(report.deflated_code.empty());
  records.back().data += "  def forward(self) -> int:\n    return 1\n";
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(good_tensors(), records), "m.pt"); },
                           {"archive/code/__torch__.py", "defines a method"});
  const std::string code = kTstnCode;
  records.back() = {"archive/code/__torch__.py", code, test::deflated_as_stored(code), true};
  const auto deflated = check_checkpoint_records(archive_with(good_tensors(), records), "m.pt");
  EXPECT_EQ(deflated.code_records, 0);
  EXPECT_EQ(deflated.deflated_code, std::vector<std::string>{"code/__torch__.py"});
  // libtorch finds records with case ignored: upper-case names are code and pickles all the same
  // (a review found "archive/CODE/....py" compiled unchecked), and two names that differ only in
  // case are one record twice.
  records.back() = {"archive/CODE/__torch__.PY", code + "  def forward(self) -> int:\n    return 1\n", {}, false};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(good_tensors(), records), "m.pt"); },
                           {"archive/code/__torch__.py", "defines a method"});
  records.back() = {"archive/DATA/0", std::string(24, '\0'), {}, false};
  expect_error<ModelError>([&] { check_checkpoint_records(archive_with(good_tensors(), records), "m.pt"); },
                           {"archive/data/0", "twice"});
}

}  // namespace tstn::network
