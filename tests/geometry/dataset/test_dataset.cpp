#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/dataset/dataset.h"
#include "tstn/geometry/dataset/dataset_reader.h"
#include "tstn/geometry/motion/motion_source.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

namespace fs = std::filesystem;
using test::expect_error;
using test::TempDir;

DatasetPlanOptions tiny() {
  DatasetPlanOptions o;
  o.body = "procedural:600";
  o.train_identities = 2;
  o.validation_identities = 1;
  o.motions = {"walk", "squat"};
  o.frames_per_motion = 8;
  return o;
}

// One generated dataset shared by the tests that only read it.
const fs::path& tiny_dataset() {
  static TempDir dir;
  static const fs::path path = [] {
    generate_dataset(plan_dataset(tiny()), dir / "ds");
    return dir / "ds";
  }();
  return path;
}

TEST(DatasetPlan, SplitsIdentitiesAndMotions) {
  const DatasetSpec spec = plan_dataset(tiny());
  ASSERT_EQ(spec.identities.size(), 3u);
  EXPECT_EQ(spec.identities[0].split, Split::kTrain);
  EXPECT_EQ(spec.identities[2].split, Split::kValidation);
  EXPECT_NE(spec.identities[0].beta, spec.identities[1].beta);
  ASSERT_EQ(spec.motions.size(), 4u);
  std::set<std::string> names;
  for (const auto& m : spec.motions) names.insert(m.name);
  EXPECT_EQ(names.size(), 4u);
  // The default paper split.
  DatasetPlanOptions paper;
  const DatasetSpec p = plan_dataset(paper);
  int train = 0;
  for (const auto& i : p.identities) train += i.split == Split::kTrain;
  EXPECT_EQ(train, 18);
  EXPECT_EQ(p.identities.size(), 27u);
  DatasetPlanOptions bad = tiny();
  bad.motions = {"moonwalk"};
  EXPECT_THROW(plan_dataset(bad), InvalidInput);
  // Random motions: every third a validation motion, named by their seed.
  DatasetPlanOptions random = tiny();
  random.motions = {"random:1", "random:2", "random:3"};
  const DatasetSpec r = plan_dataset(random);
  ASSERT_EQ(r.motions.size(), 3u);
  EXPECT_EQ(r.motions[1].name, "random-2");
  EXPECT_EQ(r.motions[1].split, Split::kValidation);
  EXPECT_EQ(r.motions[2].source, "random:3");
}

TEST(DatasetPlan, MocapFilesSplitDisjointly) {
  TSTN_REQUIRE_SHARED_DATA(data);
  DatasetPlanOptions o = tiny();
  o.motions = {(data / "mocap" / "cmu").string()};
  const DatasetSpec spec = plan_dataset(o);
  ASSERT_EQ(spec.motions.size(), 5u);
  std::set<std::string> train, val;
  for (const auto& m : spec.motions) (m.split == Split::kTrain ? train : val).insert(m.source);
  EXPECT_EQ(train.size(), 3u);
  EXPECT_EQ(val.size(), 2u);
  for (const auto& s : val) EXPECT_EQ(train.count(s), 0u);
}

TEST(DatasetPlan, MocapSplitsBySubjectAndCountsACaptureOnce) {
  TempDir dir;
  // The same capture in two conventions (CMU's 01_01 and Character Creator's 001_01), and others.
  for (const char* f : {"a/01_01.bvh", "a/131_02.bvh", "b/001_01.bvh", "b/006_03.bvh", "b/002_01.bvh"}) {
    fs::create_directories((dir / f).parent_path());
    test::write_text(dir / f, "not read by the plan\n");
  }
  DatasetPlanOptions o = tiny();
  o.motions = {(dir / "a").string(), (dir / "b").string()};
  o.validation_subjects = {6, 131};
  const DatasetSpec spec = plan_dataset(o);
  std::map<std::string, Split> split;
  for (const auto& m : spec.motions) split[m.name] = m.split;
  EXPECT_EQ(split, (std::map<std::string, Split>{{"01-01", Split::kTrain}, {"131-02", Split::kValidation},
                                                 {"002-01", Split::kTrain}, {"006-03", Split::kValidation}}));
  test::write_text(dir / "b" / "walk.bvh", "x\n");
  expect_error<InvalidInput>([&] { plan_dataset(o); }, {"walk.bvh", "SUBJECT_TRIAL"});
}

// Issue 27: random motions beside the CMU clips of the cpu protocol train; with validation
// subjects, Val stays those subjects' mocap. Without them every third random motion is Val.
TEST(DatasetPlan, RandomMotionsTrainWhenSubjectsSplitTheMocap) {
  TempDir dir;
  fs::create_directories(dir / "a");
  for (const char* f : {"a/01_01.bvh", "a/06_01.bvh"}) test::write_text(dir / f, "not read by the plan\n");
  DatasetPlanOptions o = tiny();
  o.motions = {(dir / "a").string(), "random:1", "random:2", "random:3"};
  o.validation_subjects = {6};
  std::map<std::string, Split> split;
  for (const auto& m : plan_dataset(o).motions) split[m.name] = m.split;
  EXPECT_EQ(split, (std::map<std::string, Split>{{"01-01", Split::kTrain}, {"06-01", Split::kValidation},
                                                 {"random-1", Split::kTrain}, {"random-2", Split::kTrain},
                                                 {"random-3", Split::kTrain}}));
  o.motions = {"random:1", "random:2", "random:3"};
  o.validation_subjects.clear();
  split.clear();
  for (const auto& m : plan_dataset(o).motions) split[m.name] = m.split;
  EXPECT_EQ(split.at("random-2"), Split::kValidation);
  EXPECT_EQ(split.at("random-1"), Split::kTrain);
}

// Performers bound the disk: each motion is performed by P identities in turn, and only pairs of
// its performers are windows and triples.
TEST(Dataset, PerformersLimitTheSequencesAndThePairs) {
  DatasetPlanOptions o = tiny();
  o.train_identities = 3;
  o.motions = {"walk", "squat", "wave"};
  o.performers_per_motion = 2;
  const DatasetSpec spec = plan_dataset(o);
  std::vector<std::vector<std::string>> train_performers;
  for (const auto& m : spec.motions) {
    if (m.split == Split::kTrain) train_performers.push_back(m.performers);
    else EXPECT_TRUE(m.performers.empty());  // one validation identity: all of them
  }
  EXPECT_EQ(train_performers, (std::vector<std::vector<std::string>>{
                                  {"train00", "train01"}, {"train02", "train00"}, {"train01", "train02"}}));
  TempDir dir;
  generate_dataset(spec, dir / "ds");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "ds" / "seq")) files += e.is_regular_file();
  EXPECT_EQ(files, 3u * 2u + 3u);  // 3 training motions x 2 performers, 3 validation motions x 1
  const DatasetReader r(dir / "ds");
  EXPECT_EQ(r.spec().motions[0].performers, spec.motions[0].performers);  // through the manifest
  WindowOptions w;
  w.length = 4;
  w.stride = 4;
  const auto windows = r.windows(Split::kTrain, w);
  EXPECT_EQ(windows.size(), 3u * 2u * 2u);  // each motion: 2 ordered pairs, starts 0 and 4
  for (const auto& x : windows) {
    const auto& who = r.performers(x.motion);
    EXPECT_NE(std::find(who.begin(), who.end(), x.source), who.end());
    EXPECT_NE(std::find(who.begin(), who.end(), x.target), who.end());
    const auto& poses = r.performers(x.identity_motion);
    EXPECT_NE(std::find(poses.begin(), poses.end(), x.target), poses.end());  // a frame it has
    EXPECT_NO_THROW(r.frames(x.target, x.identity_motion, x.identity_frame, 1));
  }
  EXPECT_THROW(r.frames(1, 2, 0, 1), InvalidInput);  // train01 does not perform squat
}

TEST(Dataset, ReaderSeesWhatWasGenerated) {
  const DatasetReader r(tiny_dataset());
  EXPECT_EQ(r.num_identities(), 3);
  EXPECT_EQ(r.num_motions(), 4);
  EXPECT_EQ(r.identities(Split::kTrain), (std::vector<int>{0, 1}));
  EXPECT_EQ(r.identities(Split::kValidation), (std::vector<int>{2}));
  for (int m = 0; m < 4; ++m) EXPECT_EQ(r.num_frames(m), 8);
  EXPECT_NO_THROW(r.verify());
  // Identities only perform their own split's motions.
  EXPECT_THROW(r.frames(2, r.motions(Split::kTrain)[0], 0, 4), InvalidInput);
  EXPECT_THROW(r.frames(0, 0, 6, 4), InvalidInput);
}

TEST(Dataset, FramesAreTheBodyPosedByTheMotion) {
  const DatasetReader r(tiny_dataset());
  const DatasetSpec& spec = r.spec();
  const auto body = load_body_model(spec.body);
  const Eigen::VectorXd beta = Eigen::Map<const Eigen::VectorXd>(spec.identities[1].beta.data(), 10);
  // Rest meshes are float32 copies of the shaped body.
  const Mesh rest = r.rest_mesh(1);
  EXPECT_LT((rest.V - body->rest_vertices(beta)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(rest.F, body->faces());
  // Without dynamics the frames are exactly the posed body (to float precision); dynamics only
  // adds a small secondary offset.
  MotionSourceOptions o;
  o.max_frames = 8;
  o.seconds = 8 / 30.0;
  const Motion walk = load_motion("walk", *body, o);
  const MeshSequence expected = animate(*body, beta, body_poses(walk, *body, beta), 30.0);
  const MeshSequence got = r.sequence(1, 0);
  ASSERT_EQ(got.num_frames(), 8);
  for (int t = 0; t < 8; ++t) {
    const double d = (got.frames[t] - expected.frames[t]).rowwise().norm().maxCoeff();
    EXPECT_LT(d, 0.04) << t;  // the clamp of the secondary motion
  }
  EXPECT_LT((got.frames[0] - expected.frames[0]).cwiseAbs().maxCoeff(), 1e-6);  // starts at rest
}

TEST(Dataset, WindowsCoverPairsMotionsAndStarts) {
  const DatasetReader r(tiny_dataset());
  WindowOptions o;
  o.length = 4;
  o.stride = 2;
  const auto train = r.windows(Split::kTrain, o);
  // 2 identities -> 2 ordered pairs, 2 motions, starts 0, 2, 4.
  EXPECT_EQ(train.size(), 2u * 2u * 3u);
  for (const auto& w : train) {
    EXPECT_NE(w.source, w.target);
    EXPECT_LE(w.first_frame + 4, 8);
    EXPECT_GE(w.identity_motion, 0);
    EXPECT_EQ(r.spec().motions[static_cast<std::size_t>(w.identity_motion)].split, Split::kTrain);
  }
  EXPECT_TRUE(r.windows(Split::kValidation, o).empty());  // one validation identity: no pairs
  o.include_same = true;
  EXPECT_EQ(r.windows(Split::kValidation, o).size(), 2u * 3u);
  // Deterministic, and seeded.
  const auto again = r.windows(Split::kTrain, WindowOptions{4, 2});
  for (std::size_t k = 0; k < train.size(); ++k) EXPECT_EQ(train[k].identity_frame, again[k].identity_frame);
  o.include_same = false;
  o.rest_identity = true;
  for (const auto& w : r.windows(Split::kTrain, o)) EXPECT_EQ(w.identity_motion, -1);
}

TEST(Dataset, RegenerationFromTheManifestIsBitIdentical) {
  TempDir dir;
  generate_dataset(read_dataset_spec(tiny_dataset()), dir / "again");
  for (const auto& e : fs::recursive_directory_iterator(tiny_dataset())) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), tiny_dataset());
    EXPECT_EQ(test::read_text(e.path()), test::read_text(dir / "again" / rel)) << rel;
  }
}

// A new dataset drops a BVH file's reference frame unless told to keep it, and says which in its
// manifest; a manifest from before the choice existed kept it, and reads so, so that its frames
// regenerate as they were made.
TEST(Dataset, TheManifestSaysWhetherTheReferenceFrameWasKept) {
  TempDir dir;
  fs::copy(tiny_dataset(), dir / "ds", fs::copy_options::recursive);
  const fs::path file = dir / "ds" / "manifest.json";
  nlohmann::json manifest = nlohmann::json::parse(test::read_text(file));
  auto& motions = manifest["spec"]["motions"];
  ASSERT_GE(motions.size(), 2u);
  EXPECT_FALSE(motions[0].at("keep_reference_frame").get<bool>());
  motions[0].erase("keep_reference_frame");
  motions[1]["keep_reference_frame"] = true;
  test::write_text(file, manifest.dump(1));
  const DatasetSpec spec = read_dataset_spec(dir / "ds");
  EXPECT_TRUE(spec.motions[0].keep_reference_frame);
  EXPECT_TRUE(spec.motions[1].keep_reference_frame);
  for (std::size_t k = 2; k < spec.motions.size(); ++k) EXPECT_FALSE(spec.motions[k].keep_reference_frame);
}

// Issue 29, defect 26: a NaN in a frame file whose checksum was made to match was reported by
// evaluation as "set A has NaN" and by export as the output mesh's fault, with no dataset file.
TEST(Dataset, ANonFiniteFrameIsReportedWithTheFileAndFrame) {
  TempDir dir;
  fs::copy(tiny_dataset(), dir / "ds", fs::copy_options::recursive);
  const fs::path seq = dir / "ds" / "seq" / "train00_walk.f32";
  std::string bytes = test::read_text(seq);
  const DatasetReader clean(dir / "ds");
  const std::size_t frame_floats = static_cast<std::size_t>(clean.num_vertices()) * 3;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&bytes[(2 * frame_floats + 3 * 5 + 1) * sizeof(float)], &nan, sizeof nan);  // frame 2, vertex 5
  test::write_text(seq, bytes);
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64, as the manifest keeps it
  for (const unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  nlohmann::json manifest = nlohmann::json::parse(test::read_text(dir / "ds" / "manifest.json"));
  manifest["files"]["seq/train00_walk.f32"]["fnv1a64"] = hex;
  test::write_text(dir / "ds" / "manifest.json", manifest.dump(1));
  const DatasetReader r(dir / "ds");
  const int identity = 0;
  const int motion = 0;
  ASSERT_EQ(r.spec().identities[identity].name, "train00");
  ASSERT_EQ(r.spec().motions[motion].name, "walk");
  expect_error<ModelError>([&] { r.verify(); }, {"train00_walk.f32", "frame 2", "vertex 5", "NaN", "regenerate"});
  expect_error<ModelError>([&] { r.sequence(identity, motion); }, {"train00_walk.f32", "frame 2", "vertex 5"});
  EXPECT_NO_THROW(r.rest_mesh(identity));
}

TEST(Dataset, DamageIsReportedWithTheFile) {
  TempDir dir;
  fs::copy(tiny_dataset(), dir / "ds", fs::copy_options::recursive);
  const fs::path seq = dir / "ds" / "seq" / "train00_walk.f32";
  std::string bytes = test::read_text(seq);
  bytes[100] = static_cast<char>(bytes[100] ^ 0x40);
  test::write_text(seq, bytes);
  const DatasetReader flipped(dir / "ds");
  expect_error<ModelError>([&] { flipped.verify(); }, {"train00_walk.f32", "checksum"});
  test::write_text(seq, bytes.substr(0, bytes.size() - 12));
  expect_error<ModelError>([&] { DatasetReader r(dir / "ds"); }, {"train00_walk.f32", "bytes", "manifest"});
  fs::remove(seq);
  expect_error<IoError>([&] { DatasetReader r(dir / "ds"); }, {"train00_walk.f32"});
  test::write_text(dir / "ds" / "manifest.json", "{\"schema\": \"tstn-dataset/1\", \"spec\": {\"body\": 3}}");
  expect_error<InvalidInput>([&] { read_dataset_spec(dir / "ds"); }, {"manifest.json", "'body'"});
  test::write_text(dir / "ds" / "manifest.json", "{\"schema\": ");
  expect_error<InvalidInput>([&] { read_dataset_spec(dir / "ds"); }, {"manifest.json:1:", "JSON"});
}

TEST(Dataset, AManifestOfNoVerticesIsRefusedNotADivisionByZero) {
  TempDir dir;
  fs::copy(tiny_dataset(), dir / "ds", fs::copy_options::recursive);
  std::string manifest = test::read_text(dir / "ds" / "manifest.json");
  const std::string key = "\"vertices\": ";
  const auto at = manifest.find(key);
  ASSERT_NE(at, std::string::npos);
  const auto end = manifest.find(',', at);
  for (const char* count : {"0", "-5"}) {
    std::string edited = manifest;
    edited.replace(at + key.size(), end - at - key.size(), count);
    test::write_text(dir / "ds" / "manifest.json", edited);
    expect_error<ModelError>([&] { DatasetReader r(dir / "ds"); },
                             {"manifest.json", std::string("'vertices' is ") + count, "from 3"});
  }
}

TEST(Dataset, AMotionThatCannotBeReadLeavesNoPartialFolder) {
  TempDir dir;
  DatasetSpec bad = plan_dataset(tiny());
  std::string deep = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int d = 1; d <= 5000; ++d) deep += "JOINT J" + std::to_string(d) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  test::write_text(dir / "deep.bvh", deep);
  bad.motions[3].source = (dir / "deep.bvh").string();
  EXPECT_THROW(generate_dataset(bad, dir / "ds"), InvalidInput);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"deep.bvh"});  // no dataset and no partial folder
}

TEST(Dataset, ANumberBeyondDoubleInTheManifestIsAnError) {
  // Found by fuzz_manifest: nlohmann throws out_of_range, not parse_error, for -1e819, and it
  // escaped as an internal error.
  expect_error<InvalidInput>([] { parse_dataset_spec("{\"schema\": -1.43692731474E819}", "m.json"); },
                             {"m.json", "not valid JSON", "overflow"});
  expect_error<InvalidInput>([] { parse_dataset_spec("[1, 2]", "m.json"); }, {"m.json", "not a JSON object"});
}

TEST(Dataset, FailedOrRefusedGenerationLeavesNothing) {
  TempDir dir;
  expect_error<IoError>([&] { generate_dataset(plan_dataset(tiny()), tiny_dataset()); }, {"exists"});
  DatasetSpec bad = plan_dataset(tiny());
  bad.motions[3].source = (dir / "missing.bvh").string();
  EXPECT_THROW(generate_dataset(bad, dir / "ds"), IoError);
  EXPECT_TRUE(dir.entries().empty());  // no dataset and no partial folder
}

// Issue 29, defect 1: a manifest name of ../../../victim/PWNED wrote three files outside the folder.
TEST(Dataset, NamesThatWouldLeaveTheFolderAreRefusedBeforeAnyWrite) {
  TempDir dir;
  for (const std::string& name : std::vector<std::string>{"../../../victim/PWNED", "a/b", "..", ".hidden", "", std::string(200, 'x')}) {
    DatasetSpec bad = plan_dataset(tiny());
    bad.identities[0].name = name;
    EXPECT_THROW(generate_dataset(bad, dir / "ds"), InvalidInput) << name;
    bad = plan_dataset(tiny());
    bad.motions[0].name = name;
    EXPECT_THROW(generate_dataset(bad, dir / "ds"), InvalidInput) << name;
  }
  EXPECT_TRUE(dir.entries().empty());
  // The same names read from a manifest: refused naming it.
  std::string manifest = test::read_text(tiny_dataset() / "manifest.json");
  const auto at = manifest.find("\"train00\"");
  ASSERT_NE(at, std::string::npos);
  manifest.replace(at, 9, "\"../../../victim/PWNED\"");
  expect_error<InvalidInput>([&] { parse_dataset_spec(manifest, "m.json"); }, {"m.json", "not a plain name"});
}

// Issue 29, defect 20: numbers in a manifest were cast, truncated and wrapped: beta and fps 1e308
// made non-finite frames, vertices 501.9 read as 501, frames_per_motion 4294967304 as 8, seed -1 as
// 2^64 - 1, and vertices 1e300 was an undefined cast; first_frame 1e10 blamed the clip's length.
TEST(Dataset, ManifestNumbersMustBeInRangeAndWholeWhereCountsAreMeant) {
  const nlohmann::json manifest = nlohmann::json::parse(test::read_text(tiny_dataset() / "manifest.json"));
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit, std::vector<std::string> needles) {
    nlohmann::json j = manifest;
    edit(j);
    needles.insert(needles.begin(), "m.json");
    expect_error<InvalidInput>([&] { parse_dataset_spec(j.dump(), "m.json"); }, needles);
  };
  refused([](nlohmann::json& j) { j["spec"]["fps"] = 1e308; }, {"'fps' is 1e+308", "finite number"});
  refused([](nlohmann::json& j) { j["spec"]["identities"][0]["beta"][1] = 1e308; }, {"identities[0].beta[1]"});
  refused([](nlohmann::json& j) { j["spec"]["frames_per_motion"] = 4294967304ull; }, {"'frames_per_motion' is 4294967304"});
  refused([](nlohmann::json& j) { j["spec"]["frames_per_motion"] = 8.5; }, {"'frames_per_motion' is 8.5", "whole number"});
  refused([](nlohmann::json& j) { j["spec"]["decimate"] = 1e300; }, {"'decimate'", "whole number"});
  refused([](nlohmann::json& j) { j["spec"]["seed"] = -1; }, {"'seed' is -1"});
  refused([](nlohmann::json& j) { j["spec"]["seed"] = 1.5; }, {"'seed' is 1.5"});
  refused([](nlohmann::json& j) { j["spec"]["motions"][0]["first_frame"] = 1e10; }, {"motions[0].first_frame"});
  refused([](nlohmann::json& j) { j["spec"]["motions"][0]["speed"] = -1; }, {"motions[0].speed"});
  refused([](nlohmann::json& j) { j["spec"]["motions"][0]["speed"] = "fast"; }, {"motions[0].speed", "a number"});
  // The full range of the seed is valid.
  nlohmann::json j = manifest;
  j["spec"]["seed"] = 18446744073709551615ull;
  EXPECT_EQ(parse_dataset_spec(j.dump(), "m.json").seed, 18446744073709551615ull);
  // The reader's own numbers: the template's vertex count and each file's size.
  TempDir dir;
  fs::copy(tiny_dataset(), dir / "ds", fs::copy_options::recursive);
  for (const char* vertices : {"501.9", "1e300", "-3"}) {
    nlohmann::json edited = manifest;
    edited["vertices"] = nlohmann::json::parse(vertices);
    test::write_text(dir / "ds" / "manifest.json", edited.dump());
    expect_error<ModelError>([&] { DatasetReader r(dir / "ds"); }, {"manifest.json", "'vertices'", "whole number"});
  }
  nlohmann::json edited = manifest;
  edited["files"]["faces.i32"]["bytes"] = 12.5;
  test::write_text(dir / "ds" / "manifest.json", edited.dump());
  expect_error<ModelError>([&] { DatasetReader r(dir / "ds"); }, {"files.faces.i32.bytes"});
}

// Issue 29, defect 1: a manifest `files` entry of /etc/hostname was read by verify(); a linked
// sequence file was followed outside the folder.
TEST(Dataset, TheReaderStaysInsideTheFolder) {
  TempDir dir;
  fs::copy(tiny_dataset(), dir / "ds", fs::copy_options::recursive);
  const std::string manifest = test::read_text(dir / "ds" / "manifest.json");
  const std::string key = "\"faces.i32\"";
  const auto at = manifest.find(key);
  ASSERT_NE(at, std::string::npos);
  for (const char* outside : {"/etc/hostname", "../outside.f32", "seq/../../x.f32"}) {
    std::string edited = manifest;
    edited.insert(at, "\"" + std::string(outside) + "\": {\"bytes\": 1, \"fnv1a64\": \"0\"}, ");
    test::write_text(dir / "ds" / "manifest.json", edited);
    expect_error<ModelError>([&] { DatasetReader r(dir / "ds"); }, {"manifest.json", "not a dataset file name"});
  }
  test::write_text(dir / "ds" / "manifest.json", manifest);
  const fs::path seq = dir / "ds" / "seq" / "train00_walk.f32";
  fs::rename(seq, dir / "elsewhere.f32");
  fs::create_symlink(dir / "elsewhere.f32", seq);
  expect_error<IoError>([&] { DatasetReader r(dir / "ds"); }, {"train00_walk.f32", "symbolic link"});
  fs::remove(seq);
  // Defect 10: a FIFO in place of a frame file hung the reader.
  ASSERT_EQ(::mkfifo(seq.c_str(), 0600), 0);
  expect_error<IoError>([&] { DatasetReader r(dir / "ds"); }, {"train00_walk.f32", "not a regular file"});
}

// Issue 29, defect 2: generate --force deleted a folder holding a user's thesis.tex.
TEST(Dataset, ReplaceRemovesOnlyADatasetTstnWrote) {
  TempDir dir;
  fs::create_directories(dir / "work" / "src");
  test::write_text(dir / "work" / "thesis.tex", "chapter 1");
  test::write_text(dir / "work" / "src" / "notes.txt", "notes");
  expect_error<IoError>([&] { generate_dataset(plan_dataset(tiny()), dir / "work", {}, /*replace=*/true); },
                        {"work", "not a tstn dataset", "did not write"});
  EXPECT_EQ(test::read_text(dir / "work" / "thesis.tex"), "chapter 1");
  EXPECT_EQ(test::read_text(dir / "work" / "src" / "notes.txt"), "notes");
  // A dataset with a stranger inside is not replaced either.
  fs::copy(tiny_dataset(), dir / "ds", fs::copy_options::recursive);
  test::write_text(dir / "ds" / "seq" / "mine.txt", "mine");
  expect_error<IoError>([&] { generate_dataset(plan_dataset(tiny()), dir / "ds", {}, true); }, {"mine.txt"});
  EXPECT_EQ(test::read_text(dir / "ds" / "seq" / "mine.txt"), "mine");
  // A dataset tstn wrote is replaced, and so is an empty folder.
  fs::remove(dir / "ds" / "seq" / "mine.txt");
  generate_dataset(plan_dataset(tiny()), dir / "ds", {}, true);
  EXPECT_NO_THROW(DatasetReader r(dir / "ds"));
  fs::create_directories(dir / "empty");
  generate_dataset(plan_dataset(tiny()), dir / "empty", {}, true);
  EXPECT_NO_THROW(DatasetReader r(dir / "empty"));
}

// Review of issue 29's fix: names of up to 96 characters each make a sequence stem of up to 193,
// which the reader must accept; and two sequences may never share a file.
TEST(Dataset, LongNamesReadBackAndSharedFileNamesAreRefused) {
  TempDir dir;
  DatasetSpec spec = plan_dataset(tiny());
  spec.motions.resize(2);
  spec.motions[0].name = std::string(96, 'm');
  generate_dataset(spec, dir / "ds");
  EXPECT_NO_THROW(DatasetReader r(dir / "ds"));
  spec = plan_dataset(tiny());
  spec.identities[0].name = "a_b";
  spec.identities[1].name = "a";
  spec.motions[0].name = "c";
  spec.motions[1].name = "b_c";
  expect_error<InvalidInput>([&] { generate_dataset(spec, dir / "clash"); }, {"seq/a_b_c.f32"});
  EXPECT_FALSE(fs::exists(dir / "clash"));
}

}  // namespace
}  // namespace tstn::geometry
