// Real checkpoints, taken apart into their zip records, damaged and put back together (issue 29,
// defects 6 to 8): each damage is refused naming the file, before libtorch reads out of bounds, and
// the metadata, faces and training state are covered by the checksums.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <iostream>
#include <map>
#include <random>

#include "network_fixtures.h"
#include "test_support.h"
#include "zip_writer.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/zip_directory.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/internal/checkpoint_archive.h"
#include "tstn/network/model/tensor_convert.h"
#include "tstn/network/training/trainer.h"

namespace tstn::network {
namespace {

using test::expect_error;
using test::quick;
using test::synthetic;
using test::TempDir;
using test::tiny;

// A checkpoint's records in file order, as name and bytes.
std::vector<test::ZipOut> records_of(const std::filesystem::path& path) {
  const std::string bytes = test::read_text(path);
  std::vector<test::ZipOut> out;
  for (const auto& e : geometry::internal::read_zip_directory(bytes, path.string(), "")) {
    const std::size_t start = geometry::internal::zip_entry_data(bytes, e, e.name, path.string());
    const std::string body = bytes.substr(start, static_cast<std::size_t>(e.compressed));
    if (e.method == 0) {
      out.push_back({e.name, body, {}, false});
    } else {  // libtorch deflates its code records: copied as they are, with their CRC
      const auto crc = geometry::internal::le32(bytes, static_cast<std::size_t>(e.local_offset) + 14);
      out.push_back({e.name, {}, body, true, crc, e.uncompressed});
    }
  }
  return out;
}

test::ZipOut& record(std::vector<test::ZipOut>& records, const std::string& name) {
  for (auto& r : records) {
    if (r.name == name) return r;
  }
  throw std::runtime_error("no record " + name);
}

// The metadata text in data.pkl is one BINUNICODE: its 4-byte length, then the text.
void replace_meta(std::vector<test::ZipOut>& records, const std::string& from, const std::string& to) {
  std::string& pkl = record(records, "archive/data.pkl").data;
  auto with_length = [](const std::string& s) {
    std::string out = "X";
    for (int k = 0; k < 4; ++k) out += static_cast<char>((s.size() >> (8 * k)) & 0xff);
    return out + s;
  };
  const std::size_t at = pkl.find(with_length(from));
  ASSERT_NE(at, std::string::npos);
  pkl.replace(at, from.size() + 5, with_length(to));
}

std::string meta_of(const std::filesystem::path& path) {
  torch::serialize::InputArchive in;
  in.load_from(path.string());
  c10::IValue meta;
  in.read("meta", meta);
  return meta.toStringRef();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

class CheckpointDamage : public ::testing::Test {
 protected:
  void SetUp() override {
    Trainer t(tiny(), quick(1, 2), synthetic());
    t.run({}, {});
    t.save(dir / "m.pt");
    records = records_of(dir / "m.pt");
  }
  std::filesystem::path write(const std::string& name, const std::vector<test::ZipOut>& r) {
    test::write_text(dir / name, test::zip_bytes(r));
    return dir / name;
  }
  Trainer fresh() const { return Trainer(tiny(), quick(1, 2), synthetic()); }

  TempDir dir;
  std::vector<test::ZipOut> records;
};

// The control: the records put back unchanged load and resume, so each refusal below is the damage's.
TEST_F(CheckpointDamage, TheRecordsPutBackUnchangedLoadAndResume) {
  const auto same = write("same.pt", records);
  EXPECT_EQ(load_model(same).faces, load_model(dir / "m.pt").faces);
  Trainer t = fresh();
  t.resume(same);
  EXPECT_EQ(t.steps_taken(), 2);
}

// Defect 7: the faces storage (archive/data/0) cut to 96 bytes; defect 6: a weight record cut so
// that its storage, as declared, runs past it.
TEST_F(CheckpointDamage, ACutRecordIsRefusedBeforeLibtorchReadsIt) {
  auto cut = records;
  record(cut, "archive/data/0").data.resize(96);
  expect_error<ModelError>([&] { load_model(write("cut.pt", cut)); },
                           {"cut.pt", "archive/data/0", "holds 96 bytes"});
  auto weight = records;
  record(weight, "archive/data/3").data.resize(8);
  expect_error<ModelError>([&] { load_model(write("weight.pt", weight)); }, {"weight.pt", "archive/data/3", "holds 8 bytes"});
  Trainer t = fresh();
  expect_error<ModelError>([&] { t.resume(dir / "weight.pt"); }, {"weight.pt", "holds 8 bytes"});
}

// A method in the code of a real checkpoint, stored or deflated (libtorch deflates the larger code
// records), is refused before libtorch compiles it.
TEST_F(CheckpointDamage, CodeThatDefinesAMethodIsRefusedStoredOrDeflated) {
  std::string name;
  for (const auto& r : records) {
    if (!r.deflated && r.name.find("/code/") != std::string::npos && r.name.size() > 3 &&
        r.name.compare(r.name.size() - 3, 3, ".py") == 0) {
      name = r.name;
      break;
    }
  }
  ASSERT_FALSE(name.empty());
  const std::string original = record(records, name).data;
  ASSERT_EQ(original.rfind("class Module(Module):", 0), 0u) << original;
  const std::string method = "  def __setstate__(self, state: Tuple[str, Tensor]) -> None:\n    while True:\n      pass\n";
  auto stored = records;
  record(stored, name).data += method;
  expect_error<ModelError>([&] { load_model(write("stored.pt", stored)); }, {"stored.pt", name, "defines a method"});
  auto deflated = records;
  test::ZipOut& r = record(deflated, name);
  r = {name, original + method, test::deflated_as_stored(original + method), true};
  expect_error<ModelError>([&] { load_model(write("deflated.pt", deflated)); },
                           {"deflated.pt", name.substr(name.find('/') + 1), "defines a method"});
  Trainer t = fresh();
  expect_error<ModelError>([&] { t.resume(dir / "deflated.pt"); }, {"deflated.pt", "defines a method"});
  // libtorch finds records with case ignored, so an upper-case folder is still code.
  auto upper = records;
  test::ZipOut& u = record(upper, name);
  u.name.replace(u.name.find("/code/"), 6, "/CODE/");
  u.data += method;
  expect_error<ModelError>([&] { load_model(write("upper.pt", upper)); }, {"upper.pt", "defines a method"});
  // The control: the same record deflated without the method loads.
  r = {name, original, test::deflated_as_stored(original), true};
  EXPECT_EQ(load_model(write("same.pt", deflated)).faces, load_model(dir / "m.pt").faces);
}

// Defect 8: the metadata is covered by the checksum.
TEST_F(CheckpointDamage, EditedMetadataIsCaughtByTheChecksum) {
  const std::string meta = meta_of(dir / "m.pt");
  auto epoch = records;
  replace_meta(epoch, meta, replaced(meta, "epoch=1\n", "epoch=9\n"));  // once resumed as "trained 9 epochs"
  expect_error<ModelError>([&] { load_model(write("epoch.pt", epoch)); }, {"epoch.pt", "do not match its checksum"});
  Trainer t = fresh();
  expect_error<ModelError>([&] { t.resume(dir / "epoch.pt"); }, {"epoch.pt", "checksum"});
  // Renaming the checksum's key once turned verification off.
  auto renamed = records;
  replace_meta(renamed, meta, replaced(meta, "\nchecksum=", "\nchecksuX="));
  expect_error<ModelError>([&] { load_model(write("renamed.pt", renamed)); }, {"renamed.pt", "has no checksum"});
  // The faces are covered too: two vertices of one face swapped.
  auto faces = records;
  std::string& f = record(faces, "archive/data/0").data;
  std::swap_ranges(f.begin(), f.begin() + 8, f.begin() + 8);
  expect_error<ModelError>([&] { load_model(write("faces.pt", faces)); }, {"faces.pt", "checksum"});
}

// The discriminator and both optimisers' state are covered by the training checksum; an inference
// load does not need them.
TEST_F(CheckpointDamage, DamagedTrainingStateIsCaughtOnResume) {
  const std::string meta = meta_of(dir / "m.pt");
  const std::string key = "training_checksum=";
  const std::size_t at = meta.find(key);
  ASSERT_NE(at, std::string::npos);
  // A training checksum that differs, with the model checksum made to match again: only the
  // training checksum can catch it.
  std::string changed = meta;
  char& digit = changed[at + key.size()];
  digit = digit == '0' ? '1' : '0';
  const LoadedModel m = load_model(dir / "m.pt");
  std::string covered = changed.substr(0, changed.find("checksum=", at + key.size()));
  const std::string sum = internal::model_checksum(covered, to_tensor(m.faces), m.generator);
  changed = covered + "checksum=" + sum + "\n";
  auto r = records;
  replace_meta(r, meta, changed);
  const auto path = write("training.pt", r);
  EXPECT_EQ(load_model(path).info.step, 2);
  Trainer t = fresh();
  expect_error<ModelError>([&] { t.resume(path); }, {"training.pt", "training checksum"});
  // Without the line at all (and the model checksum matching), a schema-2 training checkpoint is damaged.
  std::string without = meta.substr(0, at) + meta.substr(meta.find('\n', at) + 1);
  covered = without.substr(0, without.find("checksum="));
  without = covered + "checksum=" + internal::model_checksum(covered, to_tensor(m.faces), m.generator) + "\n";
  auto w = records;
  replace_meta(w, meta, without);
  Trainer u = fresh();
  expect_error<ModelError>([&] { u.resume(write("untracked.pt", w)); }, {"untracked.pt", "no training checksum"});
}

// The libtorch side fuzzed in process: seeded random damage to the pickle's integers and bytes and
// to the records, each checkpoint loaded and resumed. Only tstn's errors may come out; a crash or
// another exception fails. (libtorch is not built with the sanitizers, so a silent out-of-bounds
// read is found by the record tests above, not here.)
TEST_F(CheckpointDamage, RandomDamageGivesOnlyTstnErrors) {
  std::mt19937_64 rng(29);
  auto pick = [&rng](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  int refused = 0, loaded = 0;
  for (int trial = 0; trial < 120; ++trial) {
    auto r = records;
    std::string& pkl = record(r, "archive/data.pkl").data;
    switch (trial % 4) {
      case 0: {  // an integer operand of BININT1, BININT2 or BININT set to a random value
        std::vector<std::size_t> at;
        for (std::size_t i = 2; i + 5 < pkl.size(); ++i) {
          if (pkl[i] == 'K' || pkl[i] == 'M' || pkl[i] == 'J') at.push_back(i);
        }
        const std::size_t i = at[pick(at.size())];
        const int width = pkl[i] == 'K' ? 1 : pkl[i] == 'M' ? 2 : 4;
        for (int k = 1; k <= width; ++k) pkl[i + static_cast<std::size_t>(k)] = static_cast<char>(rng());
        break;
      }
      case 1: pkl[pick(pkl.size())] = static_cast<char>(rng()); break;
      case 2: {  // a storage record cut short
        std::vector<std::size_t> data;
        for (std::size_t k = 0; k < r.size(); ++k) {
          if (r[k].name.rfind("archive/data/", 0) == 0 && !r[k].data.empty()) data.push_back(k);
        }
        std::string& d = r[data[pick(data.size())]].data;
        d.resize(pick(d.size()));
        break;
      }
      default: {  // a byte of any stored record
        auto& e = r[pick(r.size())];
        if (!e.deflated && !e.data.empty()) e.data[pick(e.data.size())] = static_cast<char>(rng());
      }
    }
    const auto path = write("damaged.pt", r);
    try {
      load_model(path);
      Trainer t = fresh();
      t.resume(path);
      ++loaded;  // a byte that changed nothing libtorch reads (a debug record, a code comment)
    } catch (const Error&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": " << e.what();
    }
  }
  EXPECT_GT(refused, 100);  // most damage is caught; the rest hit bytes libtorch never reads
  std::cout << refused << " refused, " << loaded << " harmless\n";
}

}  // namespace
}  // namespace tstn::network
