// The tstn command line, driven in-process: exit codes, help, info, convert and demo.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <gif_lib.h>
#include <nlohmann/json.hpp>
#include <sstream>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <regex>
#include <thread>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "progress.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/dataset/dataset_reader.h"
#include "tstn/geometry/fitting/synthetic_scan.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/geometry/motion/biovision.h"
#include "tstn/geometry/motion/procedural_clips.h"
#include "tstn/network/training/trainer.h"
#include "test_support.h"
#include "tstn/methods/default_model.h"
#include "tstn/methods/evaluate_methods.h"

namespace tstn::cli {
namespace {

using test::TempDir;

struct Result {
  int code;
  std::string out;
  std::string err;
};

Result tstn(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run(args, out, err);
  return {code, out.str(), err.str()};
}

bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

TEST(Cli, VersionAndOverview) {
  const Result v = tstn({"--version"});
  EXPECT_EQ(v.code, kSuccess);
  EXPECT_TRUE(contains(v.out, "tstn 0."));
  const Result h = tstn({"--help"});
  EXPECT_EQ(h.code, kSuccess);
  for (const char* c : {"info", "convert", "demo"}) EXPECT_TRUE(contains(h.out, c)) << c;
  EXPECT_EQ(tstn({}).code, kBadArguments);
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* c : {"info", "convert", "demo"}) {
    const Result r = tstn({c, "--help"});
    EXPECT_EQ(r.code, kSuccess) << c;
    EXPECT_TRUE(contains(r.out, "--help")) << c;
    EXPECT_TRUE(contains(r.out, "--verbose")) << c;
  }
}

TEST(Cli, BadArgumentsExitWith2) {
  EXPECT_EQ(tstn({"frobnicate"}).code, kBadArguments);
  EXPECT_EQ(tstn({"info"}).code, kBadArguments);  // missing input
  EXPECT_EQ(tstn({"info", "a.obj", "--bogus"}).code, kBadArguments);
  EXPECT_EQ(tstn({"info", "a.obj", "--fps", "fast"}).code, kBadArguments);
  EXPECT_EQ(tstn({"info", "a.obj", "-v", "-q"}).code, kBadArguments);
  TempDir dir;
  geometry::write_mesh(dir / "c.obj", geometry::make_cube());
  const Result r = tstn({"convert", (dir / "c.obj").string(), (dir / "c.ply").string(), "--ply", "utf8"});
  EXPECT_EQ(r.code, kBadArguments);
  EXPECT_TRUE(contains(r.err, "--ply")) << r.err;
}

// A value no command can use is a bad argument, found before any work: exit 2, the option named,
// nothing written.
TEST(Cli, SemanticallyBadOptionsExitWith2BeforeAnyWork) {
  TempDir dir;
  const std::string out = (dir / "out").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"animate", "--fps", "0", "--out", out}, "--fps 0"},
      {{"animate", "--seconds", "nan", "--out", out}, "--seconds"},
      {{"animate", "--body", "foo", "--out", out}, "unknown body model 'foo'"},
      {{"animate", "--body", "procedural:10", "--out", out}, "500 to 15000"},
      {{"animate", "--beta", "1,x", "--out", out}, "--beta 1,x"},
      {{"animate", "--decimate", "-5", "--out", out}, "--decimate -5: takes 0 or more"},
      {{"transfer", "--method", "dt", "--body", "procedural:600", "--identity-beta", "0", "--motion", "wave",
        "--device", "tpu", "--out", out}, "--device tpu"},
      {{"transfer", "--method", "dt", "--body", "procedural:600", "--identity-beta", "0", "--motion", "wave",
        "--threads", "-3", "--out", out}, "--threads -3"},
      {{"transfer", "--identity-beta", "0", "--motion", "wave", "--smooth", "-2", "--out", out}, "--smooth -2: takes 0 or more"},
      {{"evaluate", "--data", (dir / "no-data").string(), "--smooth", "inf"}, "--smooth inf"},
      {{"transfer", "--identity-beta", "0", "--motion", "wave", "--per-frame-rest", "--estimate-rest", "--out", out},
       "--per-frame-rest and --estimate-rest"},
      {{"evaluate", "--data", (dir / "no-data").string(), "--per-frame-rest", "--estimate-rest"},
       "--per-frame-rest and --estimate-rest"},
      {{"train", "--data", (dir / "no-data").string(), "--width", "5", "--out", (dir / "m.pt").string()}, "width must be at least 8"},
      {{"train", "--data", (dir / "no-data").string(), "--given-rest", "--out", (dir / "m.pt").string()}, "add --carry-source"},
      {{"render", (dir / "none.obj").string(), "--width", "0", "--out", (dir / "x.png").string()}, "--width 0"},
      // Issue 29, defects 11 and 21: a thread count that hung, and NaN angles and scales that drew
      // blank or all-red images with exit 0.
      {{"transfer", "--identity-beta", "0", "--motion", "wave", "--threads", "100000", "--out", out}, "--threads 100000"},
      {{"render", (dir / "none.obj").string(), "--yaw", "nan", "--out", (dir / "x.png").string()}, "--yaw nan"},
      {{"render", (dir / "none.obj").string(), "--max-value", "nan", "--out", (dir / "x.png").string()}, "--max-value nan"},
      {{"evaluate", "--data", (dir / "no-data").string(), "--heat-max", "nan"}, "--heat-max nan"},
      // Defect 29: a plot size out of range exited 1 after reading the logs.
      {{"plot", (dir / "none.jsonl").string(), "--width", "10000", "--out", (dir / "x.png").string()}, "--width 10000"},
      // Defect 17: 16 frames at 4096 x 4096 took 924 MB and 43 s.
      {{"render", (dir / "none.obj").string(), "--frames", "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15", "--width", "4096",
        "--height", "4096", "--out", (dir / "x.png").string()},
       "268 megapixels, more than 64"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args[0] + " " + message);
    const Result r = tstn(args);
    EXPECT_EQ(r.code, kBadArguments);
    EXPECT_TRUE(contains(r.err, message)) << r.err;
  }
  EXPECT_TRUE(dir.entries().empty());
}

// File names that are not UTF-8: --json output replaces the bytes, a manifest refuses them up front.
TEST(Cli, FileNamesThatAreNotUtf8) {
  TempDir dir;
  const std::string odd = (dir / "odd\xff.obj").string();
  geometry::write_mesh(odd, geometry::make_cube());
  const Result info = tstn({"info", odd, "--json"});
  ASSERT_EQ(info.code, kSuccess) << info.err;
  EXPECT_NO_THROW(nlohmann::json::parse(info.out));
  const auto body = geometry::load_body_model("procedural:600");
  geometry::write_biovision(dir / "walk\xfe.bvh",
                            geometry::procedural_clip("walk", body->skeleton(), body->joints(Eigen::VectorXd())));
  const Result gen = tstn({"generate", "--body", "procedural:600", "--identities", "1+0", "--motions",
                           (dir / "walk\xfe.bvh").string(), "--frames", "4", "--out", (dir / "ds").string(), "-q"});
  EXPECT_EQ(gen.code, kFailure);
  EXPECT_TRUE(contains(gen.err, "not valid UTF-8")) << gen.err;
  EXPECT_TRUE(contains(gen.err, "\\xfe")) << gen.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "ds"));
  for (const auto& name : dir.entries()) EXPECT_EQ(name.find(".ds.partial"), std::string::npos) << name;
}

// An output folder that cannot be made (under /proc) is an error naming it, not an internal one.
TEST(Cli, UnwritableOutputFoldersAreNamed) {
  TempDir dir;
  const std::string data = (dir / "data").string();
  ASSERT_EQ(tstn({"generate", "--body", "procedural:600", "--identities", "2+0", "--frames", "4", "--motions", "walk",
                  "--out", data, "-q"}).code, kSuccess);
  const std::vector<std::vector<std::string>> cases = {
      {"generate", "--body", "procedural:600", "--identities", "1+0", "--frames", "2", "--motions", "walk", "--out", "/proc/tstn-ds"},
      {"evaluate", "--data", data, "--pairs", "1", "dt", "--out", "/proc/tstn-eval"},
      {"animate", "--frames", "2", "--out", "/proc/tstn-frames"}};
  for (const auto& args : cases) {
    SCOPED_TRACE(args[0]);
    const Result r = tstn(args);
    EXPECT_EQ(r.code, kFailure);
    EXPECT_TRUE(contains(r.err, "/proc/tstn-")) << r.err;
    EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
  }
}

// Issue 29, defect 25: no message a user can cause is an "internal error"; with defects 10, 21, 24
// and 26: a FIFO or a folder as plot's log, a non-number or huge epoch, a frame pattern holding a
// newline, a control byte in a joint map, a damaged checkpoint.
TEST(Cli, NoMessageAUserCanCauseIsAnInternalError) {
  TempDir dir;
  test::write_text(dir / "type.jsonl", "{\"epoch\": \"x\", \"val_rmsd\": 1}\n");
  test::write_text(dir / "huge.jsonl", "{\"epoch\": 1.7e308, \"val_rmsd\": 1}\n{\"epoch\": -1.7e308, \"val_rmsd\": 2}\n");
  ASSERT_EQ(::mkfifo((dir / "fifo.jsonl").c_str(), 0600), 0);
  test::write_text(dir / "map.txt", "pelvis Hips\nl_hip \x01\xff\n");
  const std::string model = test::read_text(std::filesystem::path(test::source_dir()) / "data" / "models" / "tstn-procedural.pt");
  test::write_text(dir / "cut.pt", model.substr(0, model.size() - 1000));
  const std::string png = (dir / "p.png").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"plot", (dir / "type.jsonl").string(), "--out", png}, "type.jsonl:1"},
      {{"plot", (dir / "huge.jsonl").string(), "--out", png}, "epoch 1.7e+308 is out of range"},
      {{"plot", (dir / "fifo.jsonl").string(), "--out", png}, "not a regular file"},
      {{"plot", dir.path().string(), "--out", png}, "is a folder"},
      {{"animate", "--seconds", "0.2", "--frame-pattern", "a\n%04d.ply", "--out", (dir / "o.txt").string()},
       "holds control characters"},
      {{"animate", "--seconds", "0.2", "--joint-map", (dir / "map.txt").string(), "--out", (dir / "o").string() + "/"},
       "map.txt:2"},
      {{"transfer", "--body", "procedural:1000", "--identity-beta", "0,1", "--motion", "walk", "--seconds", "0.2",
        "--model", (dir / "cut.pt").string(), "--out", (dir / "t").string() + "/"},
       "cut.pt"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args[0] + " " + message);
    const Result r = tstn(args);
    EXPECT_EQ(r.code, kFailure);
    EXPECT_TRUE(contains(r.err, message)) << r.err;
    EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
  }
  // Nothing was written but the inputs.
  std::vector<std::string> left = dir.entries();
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"cut.pt", "fifo.jsonl", "huge.jsonl", "map.txt", "type.jsonl"}));
}

TEST(Cli, FailuresExitWith1AndNameTheFile) {
  TempDir dir;
  const Result r = tstn({"info", (dir / "missing.obj").string()});
  EXPECT_EQ(r.code, kFailure);
  EXPECT_TRUE(contains(r.err, "missing.obj")) << r.err;
  EXPECT_TRUE(contains(r.err, "no such file")) << r.err;
  test::write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  const Result b = tstn({"info", (dir / "bad.obj").string()});
  EXPECT_EQ(b.code, kFailure);
  EXPECT_TRUE(contains(b.err, "bad.obj:4:")) << b.err;
}

TEST(Cli, InfoOnAMesh) {
  TempDir dir;
  geometry::write_mesh(dir / "s.ply", geometry::make_icosphere(2));
  const Result r = tstn({"info", (dir / "s.ply").string()});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_TRUE(contains(r.out, "vertices:    162")) << r.out;
  EXPECT_TRUE(contains(r.out, "faces:       320")) << r.out;
  EXPECT_TRUE(contains(r.out, "edges:       480")) << r.out;
  EXPECT_TRUE(contains(r.out, "watertight:  yes")) << r.out;
  EXPECT_TRUE(contains(r.out, "manifold:    yes")) << r.out;
}

TEST(Cli, InfoJsonOnAnOpenMesh) {
  TempDir dir;
  geometry::Mesh m = geometry::make_cube();
  m.F.conservativeResize(11, 3);
  geometry::write_mesh(dir / "open.obj", m);
  const Result r = tstn({"info", (dir / "open.obj").string(), "--json"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "mesh");
  EXPECT_EQ(j["vertices"], 8);
  EXPECT_EQ(j["faces"], 11);
  EXPECT_EQ(j["boundary_edges"], 3);
  EXPECT_EQ(j["watertight"], false);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_DOUBLE_EQ(j["bounding_box"]["max"][0].get<double>(), 0.5);
}

TEST(Cli, InfoOnASequenceAndAGroup) {
  TempDir dir;
  geometry::MeshSequence seq;
  seq.F = geometry::make_cube().F;
  for (int t = 0; t < 3; ++t) seq.push_back(geometry::make_cube(1.0 + t).V);
  geometry::write_sequence((dir / "seq").string(), seq);
  const Result r = tstn({"info", (dir / "seq").string(), "--json", "--fps", "25"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "sequence");
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["fps"], 25.0);
  EXPECT_DOUBLE_EQ(j["bounding_box"]["max"][1].get<double>(), 1.5);

  test::write_text(dir / "g.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\ng a\nf 1 2 3\ng b\nf 2 3 4\n");
  const Result g = tstn({"info", (dir / "g.obj").string(), "--group", "a"});
  ASSERT_EQ(g.code, kSuccess) << g.err;
  EXPECT_TRUE(contains(g.out, "vertices:    3")) << g.out;
  EXPECT_TRUE(contains(g.out, "4 vertices in the file")) << g.out;
}

TEST(Cli, ConvertBetweenEveryFormat) {
  TempDir dir;
  const geometry::Mesh m = geometry::make_icosphere(1);
  geometry::write_mesh(dir / "a.obj", m);
  ASSERT_EQ(tstn({"convert", (dir / "a.obj").string(), (dir / "b.ply").string(), "--ply", "ascii"}).code, kSuccess);
  ASSERT_EQ(tstn({"convert", (dir / "b.ply").string(), (dir / "c.off").string()}).code, kSuccess);
  ASSERT_EQ(tstn({"convert", (dir / "c.off").string(), (dir / "d.obj").string()}).code, kSuccess);
  const geometry::Mesh back = geometry::read_mesh(dir / "d.obj");
  EXPECT_EQ(back.V, m.V);
  EXPECT_EQ(back.F, m.F);
  EXPECT_TRUE(contains(test::read_text(dir / "b.ply"), "format ascii"));
}

TEST(Cli, ConvertSequences) {
  TempDir dir;
  geometry::MeshSequence seq;
  seq.F = geometry::make_cube().F;
  for (int t = 0; t < 4; ++t) seq.push_back(geometry::make_cube(1.0 + t).V);
  geometry::write_sequence((dir / "in").string(), seq);
  const Result r = tstn({"convert", (dir / "in").string(), (dir / "out" / "f_%03d.obj").string()});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "f_003.obj"));
  ASSERT_EQ(tstn({"convert", (dir / "out" / "f_%03d.obj").string(), (dir / "l.txt").string()}).code, kSuccess);
  const geometry::MeshSequence back = geometry::read_sequence((dir / "l.txt").string());
  ASSERT_EQ(back.num_frames(), 4);
  EXPECT_EQ(back.frames[3], seq.frames[3]);
  // A sequence cannot go into one file, nor a mesh into a folder.
  EXPECT_EQ(tstn({"convert", (dir / "in").string(), (dir / "one.obj").string()}).code, kFailure);
  EXPECT_EQ(tstn({"convert", (dir / "in" / "frame_0000.ply").string(), (dir / "dir").string()}).code, kFailure);
}

TEST(Cli, GenerateTrainTransfer) {
  TempDir dir;
  const std::string data = (dir / "ds").string(), model = (dir / "m.pt").string();
  ASSERT_EQ(tstn({"generate", "--body", "procedural:600", "--identities", "2+1", "--frames", "8", "--motions", "walk",
                  "--out", data, "-q"}).code, kSuccess);
  const Result t = tstn({"train", "--data", data, "--out", model, "--epochs", "2", "--steps", "3", "--width", "16",
                         "--global-hidden", "16", "--lstm-hidden", "8", "--lstm-layers", "1", "--validation", "2",
                         "--threads", "1", "-q"});
  ASSERT_EQ(t.code, kSuccess) << t.err;
  EXPECT_EQ(test::read_text(model + ".jsonl").find("\"epoch\":2") != std::string::npos, true);
  // Asking a resume for another architecture is refused, naming the option.
  const Result bad = tstn({"train", "--data", data, "--out", model, "--resume", "--width", "32", "-q"});
  EXPECT_EQ(bad.code, kFailure);
  EXPECT_TRUE(contains(bad.err, "width 16")) << bad.err;
  // The identity by shape, the motion a clip on the model's own body.
  const Result r = tstn({"transfer", "--model", model, "--identity-beta", "1,0,0,0,0,1", "--motion", "walk",
                         "--frames", "6", "--out", (dir / "out").string(), "--threads", "1"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  const geometry::MeshSequence out = geometry::read_sequence((dir / "out").string());
  EXPECT_EQ(out.num_frames(), 6);
  // --smooth (2 by default for a model that is not carry-source, as this one) reaches the network: the same frame count, and frames that differ from
  // the raw ones.
  const Result unsmoothed = tstn({"transfer", "--model", model, "--identity-beta", "1,0,0,0,0,1", "--motion", "walk",
                                  "--frames", "6", "--smooth", "0", "--out", (dir / "raw").string(), "--threads", "1"});
  ASSERT_EQ(unsmoothed.code, kSuccess) << unsmoothed.err;
  const geometry::MeshSequence raw = geometry::read_sequence((dir / "raw").string());
  ASSERT_EQ(raw.num_frames(), 6);
  double moved = 0;
  for (int f = 0; f < 6; ++f) moved = std::max(moved, (raw.frames[f] - out.frames[f]).cwiseAbs().maxCoeff());
  EXPECT_GT(moved, 0.0);
  // A motion of another template is refused with both vertex counts.
  ASSERT_EQ(tstn({"animate", "--body", "procedural:800", "--frames", "4", "-o", (dir / "other").string()}).code, kSuccess);
  const Result m = tstn({"transfer", "--model", model, "--identity", (dir / "other" / "frame_0000.ply").string(),
                         "--motion", (dir / "other").string(), "--out", (dir / "x").string()});
  EXPECT_EQ(m.code, kFailure);
  // It names the model's body, and how to make meshes on it (issue 31: the README's first
  // transfer failed on meshes of the default body, with no way out named).
  EXPECT_TRUE(contains(m.err, "the motion has")) << m.err;
  EXPECT_TRUE(contains(m.err, "was trained on a template of")) << m.err;
  EXPECT_TRUE(contains(m.err, "tstn body and tstn animate with --body")) << m.err;
  EXPECT_TRUE(contains(m.err, "--method dt")) << m.err;
  // An identity of another template than the motion is refused before the network runs.
  const Result id = tstn({"transfer", "--model", model, "--identity-beta", "0", "--motion", (dir / "other").string(),
                          "--out", (dir / "x").string()});
  EXPECT_EQ(id.code, kFailure);
  EXPECT_TRUE(contains(id.err, "the identity has")) << id.err;
  const Result none = tstn({"transfer", "--model", (dir / "none.pt").string(), "--identity-beta", "0", "--motion", "walk",
                            "--out", (dir / "y").string()});
  EXPECT_EQ(none.code, kFailure);
  EXPECT_TRUE(contains(none.err, "none.pt")) << none.err;
  // Without --model, a body no shipped model was trained on is refused with the list of them.
  const Result unshipped = tstn({"transfer", "--body", "procedural:3000", "--identity-beta", "0", "--motion", "walk",
                                 "--out", (dir / "z").string()});
  EXPECT_EQ(unshipped.code, kFailure);
  EXPECT_TRUE(contains(unshipped.err, "no shipped model was trained on the body procedural:3000")) << unshipped.err;
  EXPECT_TRUE(contains(unshipped.err, "tstn-procedural.pt: --body procedural")) << unshipped.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "z"));
}

// The shipped model was trained on a procedural template built by an earlier build: the body built
// now must have exactly its triangles, or out-of-the-box transfer breaks.
TEST(ShippedModel, MatchesTheProceduralTemplateBuiltToday) {
  const std::filesystem::path path = std::filesystem::path(test::source_dir()) / "data" / "models" / "tstn-procedural.pt";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const network::LoadedModel model = network::load_model(path);
  ASSERT_FALSE(model.info.body.empty());
  const auto body = geometry::load_body_model(model.info.body, model.info.decimate);
  EXPECT_EQ(body->num_vertices(), model.info.network.num_vertices);
  EXPECT_EQ(body->faces(), model.faces);
  EXPECT_LE(std::filesystem::file_size(path), 20u * 1024 * 1024);
}

// Every other shipped model fits its body as built today, at most 20 MB. A MakeHuman model names
// the folder it was trained from on the machine that trained it; the shared data stands in for it.
TEST(ShippedModel, EveryShippedModelMatchesItsBody) {
  const auto shared = test::shared_data();
  ASSERT_TRUE(shared || !test::under_ci()) << "shared data folder not found under CI, where it is always beside the clone";
  int checked = 0;
  for (const auto& path : shipped_model_paths()) {
    SCOPED_TRACE(path.string());
    EXPECT_LE(std::filesystem::file_size(path), 20u * 1024 * 1024);
    const network::LoadedModel model = network::load_model(path);
    std::string spec = model.info.body;
    if (spec.rfind("makehuman:", 0) == 0) {
      if (!shared) continue;  // said below
      spec = "makehuman:" + (*shared / "makehuman").string();
    }
    const auto body = geometry::load_body_model(spec, model.info.decimate);
    EXPECT_EQ(body->num_vertices(), model.info.network.num_vertices);
    EXPECT_EQ(body->faces(), model.faces);
    ++checked;
  }
  EXPECT_GE(checked, 1);
  if (!shared) std::cout << "[ note ] shared data absent: MakeHuman models were checked for size only\n";
}

TEST(Cli, DemoRunsOnBuiltInDefaults) {
  TempDir dir;
  const Result r = tstn({"demo", "--out", (dir / "demo").string(), "--frames", "6", "--vertices", "600"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_TRUE(contains(r.out, "checksums verified")) << r.out;
  EXPECT_EQ(geometry::read_sequence((dir / "demo" / "train00_jump").string()).num_frames(), 6);
  EXPECT_TRUE(std::filesystem::exists(dir / "demo" / "identities.png"));
  EXPECT_EQ(tstn({"demo", "--frames", "0"}).code, kBadArguments);
  // On the shipped model's body the transfer runs and is drawn beside the truth (issue 31: the
  // demo promised renders and wrote only the identities).
  const Result shipped = tstn({"demo", "--out", (dir / "shipped").string(), "--frames", "6"});
  ASSERT_EQ(shipped.code, kSuccess) << shipped.err;
  EXPECT_TRUE(contains(shipped.out, "RMSD to the ground truth")) << shipped.out;
  const std::string png = test::read_text(dir / "shipped" / "transfer.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // IHDR: width 1200, height 3 rows of 400, big-endian at bytes 16 and 20.
  const auto be32 = [&png](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 1200u);
  EXPECT_EQ(be32(20), 1200u);
  // And every frame of it as an animation (issue 31, item 5).
  int error = 0;
  GifFileType* gif = DGifOpenFileName((dir / "shipped" / "transfer.gif").c_str(), &error);
  ASSERT_NE(gif, nullptr) << GifErrorString(error);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK);
  EXPECT_EQ(gif->ImageCount, 6);
  EXPECT_EQ(gif->SWidth, 600);
  DGifCloseFile(gif, &error);
}

TEST(Cli, CompareExitsByTolerance) {
  TempDir dir;
  const geometry::Mesh a = geometry::make_icosphere(2);
  geometry::Mesh b = a;
  b.V.row(7) += Eigen::RowVector3d(0.0, 0.01, 0.0);
  geometry::write_mesh(dir / "a.ply", a);
  geometry::write_mesh(dir / "b.ply", b);
  const std::string A = (dir / "a.ply").string(), B = (dir / "b.ply").string();
  const Result within = tstn({"compare", A, B, "--max-hausdorff", "0.02", "--max-rmsd", "0.01"});
  EXPECT_EQ(within.code, kSuccess) << within.err;
  EXPECT_TRUE(contains(within.out, "within")) << within.out;
  const Result beyond = tstn({"compare", A, B, "--max-hausdorff", "0.001"});
  EXPECT_EQ(beyond.code, kFailure);
  EXPECT_TRUE(contains(beyond.out, "BEYOND")) << beyond.out;
  const Result json = tstn({"compare", A, B, "--json", "--max-edge-error", "1"});
  ASSERT_EQ(json.code, kSuccess) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_TRUE(j["within"].get<bool>());
  EXPECT_GT(j["hausdorff"].get<double>(), 0.0);
  EXPECT_EQ(tstn({"compare", A, (dir / "missing.ply").string(), "--report"}).code, kBadArguments);
  // Issue 31: with no tolerance, nothing was checked and 25 cm passed as "within"; now it is a bad
  // argument, and --report measures without a verdict.
  const Result unchecked = tstn({"compare", A, B});
  EXPECT_EQ(unchecked.code, kBadArguments);
  EXPECT_TRUE(contains(unchecked.err, "give a tolerance")) << unchecked.err;
  const Result measured = tstn({"compare", A, B, "--report"});
  EXPECT_EQ(measured.code, kSuccess) << measured.err;
  EXPECT_TRUE(contains(measured.out, "measured: ")) << measured.out;
  EXPECT_FALSE(contains(measured.out, "within")) << measured.out;
  const Result measured_json = tstn({"compare", A, B, "--report", "--json"});
  ASSERT_EQ(measured_json.code, kSuccess) << measured_json.err;
  EXPECT_FALSE(nlohmann::json::parse(measured_json.out).contains("within"));
  EXPECT_EQ(tstn({"compare", A, B, "--report", "--max-rmsd", "1"}).code, kBadArguments);
  geometry::write_mesh(dir / "c.ply", geometry::make_icosphere(1));
  const Result mismatch = tstn({"compare", A, (dir / "c.ply").string(), "--max-rmsd", "0.1"});
  EXPECT_EQ(mismatch.code, kBadArguments);
  EXPECT_TRUE(contains(mismatch.err, "same vertex count")) << mismatch.err;
  // NaN compares false with everything: it once let sequences 1 cm apart pass as "within".
  for (const char* bad : {"nan", "inf", "-0.5"}) {
    const Result r = tstn({"compare", A, B, "--max-rmsd", bad});
    EXPECT_EQ(r.code, kBadArguments) << bad;
    EXPECT_TRUE(contains(r.err, "--max-rmsd must be a finite number of 0 or more")) << r.err;
  }
}

TEST(Cli, EvaluateWritesTheTableForEveryMethod) {
  TempDir dir;
  const std::string data = (dir / "data").string();
  ASSERT_EQ(tstn({"generate", "--body", "procedural:600", "--identities", "2+2", "--frames", "6", "--out", data, "-q"}).code,
            kSuccess);
  const Result r = tstn({"evaluate", "--data", data, "--pairs", "1", "--out", (dir / "eval").string(), "-q", "dt",
                         "cpst", "shipped=tstn", "truth"});
  // The shipped model's template is not this 600-vertex body: that column fails with both counts,
  // the others are filled, and the exit code says something failed.
  EXPECT_EQ(r.code, kFailure);
  EXPECT_TRUE(contains(r.out, "shipped (tstn) failed")) << r.out;
  for (const char* ext : {".md", ".csv", ".json"}) EXPECT_TRUE(std::filesystem::exists(dir / "eval" / (std::string("table") + ext)));
  const auto j = nlohmann::json::parse(test::read_text(dir / "eval" / "table.json"));
  EXPECT_EQ(j["methods"], (nlohmann::json{"dt", "cpst", "shipped", "truth", "pose-copy", "identity-copy"}));
  // The oracle: the library's protocol on the same dataset, in this process, gives the same figures.
  eval::EvaluationOptions options;
  options.pairs = 1;
  const auto library = evaluate_methods(eval::EvaluationProtocol(data, options), "T",
                                        {parse_method_spec("dt"), parse_method_spec("cpst")}).table;
  ASSERT_EQ(j["rows"].size(), eval::table_one_rows().size());
  for (std::size_t ri = 0; ri < j["rows"].size(); ++ri) {
    const auto& row = j["rows"][ri];
    const std::vector<std::pair<const char*, std::size_t>> columns = {{"dt", 0}, {"cpst", 1}, {"pose-copy", 2}, {"identity-copy", 3}};
    for (const auto& [method, column] : columns) {
      for (std::size_t si = 0; si < 2; ++si) {
        const char* split = si == 0 ? "Train" : "Val";
        ASSERT_FALSE(row["values"][method][split].is_null()) << row["metric"] << " " << method << " " << split;
        if (ri == eval::kTimeRow) continue;  // a measured time, not a figure
        EXPECT_NEAR(row["values"][method][split].get<double>(), library.get(ri, column, si), 1e-6)
            << row["metric"] << " " << method << " " << split;
      }
    }
    EXPECT_TRUE(row["values"]["shipped"]["Val"].is_null());
    // The truth against itself: exact on every shape and motion row, all contacts kept.
    const std::string metric = row["metric"];
    if (metric == "HDF" || metric == "RMSD" || metric == "velocity L2") {
      EXPECT_EQ(row["values"]["truth"]["Val"].get<double>(), 0.0);
    }
    if (metric == "contact F1") {
      EXPECT_EQ(row["values"]["truth"]["Train"].get<double>(), 1.0);
    }
  }
  EXPECT_FALSE(std::filesystem::is_empty(dir / "eval" / "heat_maps"));
  const Result unknown = tstn({"evaluate", "--data", data, "--pairs", "1", "-q", "nope"});
  EXPECT_EQ(unknown.code, kFailure);
  EXPECT_TRUE(contains(unknown.out, "known methods are tstn, npt, dt, cpst, pose-copy, identity-copy")) << unknown.out;
}

TEST(Cli, RenderAContactSheet) {
  test::TempDir dir;
  ASSERT_EQ(tstn({"animate", "--body", "procedural:600", "--frames", "3", "-o", (dir / "a").string(), "-q"}).code, kSuccess);
  const std::string a = (dir / "a").string(), png = (dir / "sheet.png").string();
  const Result r = tstn({"render", a, a, "--frames", "0,2", "--width", "64", "--height", "32", "--out", png});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_TRUE(contains(r.out, "64x64, 2 rows of 2 meshes")) << r.out;
  EXPECT_TRUE(std::filesystem::exists(png));
  const Result out_of_range = tstn({"render", a, "--frames", "0,9", "--out", (dir / "x.png").string()});
  EXPECT_EQ(out_of_range.code, kFailure);
  EXPECT_TRUE(contains(out_of_range.err, "frame 9 is out of range")) << out_of_range.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
  EXPECT_EQ(tstn({"render", a, "--frames", "1,x", "--out", (dir / "y.png").string()}).code, kBadArguments);
  // Column labels: one an input.
  const Result labelled = tstn({"render", a, a, "--labels", "truth,dt", "--width", "64", "--height", "32", "--out", png});
  EXPECT_EQ(labelled.code, kSuccess) << labelled.err;
  const Result miscounted = tstn({"render", a, a, "--labels", "truth", "--out", (dir / "z.png").string()});
  EXPECT_EQ(miscounted.code, kBadArguments);
  EXPECT_TRUE(contains(miscounted.err, "1 labels for 2 inputs")) << miscounted.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "z.png"));
}

// Issue 31, item 5: render --animate writes every frame of the longest input as a looping GIF,
// the shorter input holding its last frame; --out and --animate exclude each other.
TEST(Cli, RenderAnimatesSequencesSideBySide) {
  test::TempDir dir;
  ASSERT_EQ(tstn({"animate", "--body", "procedural:600", "--frames", "6", "-o", (dir / "a.npz").string(), "-q"}).code, kSuccess);
  ASSERT_EQ(tstn({"animate", "--body", "procedural:600", "--motion", "wave", "--frames", "4", "-o", (dir / "b.npz").string(),
                  "-q"}).code, kSuccess);
  const std::string gif = (dir / "ab.gif").string();
  const Result r = tstn({"render", (dir / "a.npz").string(), (dir / "b.npz").string(), "--animate", gif, "--width", "80",
                         "--height", "48", "--fps", "10"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_TRUE(contains(r.out, "6 frames of 80x48 at 10 fps, 2 inputs")) << r.out;
  int error = 0;
  GifFileType* file = DGifOpenFileName(gif.c_str(), &error);
  ASSERT_NE(file, nullptr) << GifErrorString(error);
  ASSERT_EQ(DGifSlurp(file), GIF_OK);
  EXPECT_EQ(file->ImageCount, 6);
  EXPECT_EQ(file->SWidth, 80);
  EXPECT_EQ(file->SHeight, 48);
  GraphicsControlBlock control;
  ASSERT_EQ(DGifSavedExtensionToGCB(file, 5, &control), GIF_OK);
  EXPECT_EQ(control.DelayTime, 10);
  // The frames differ (the walk moves, the counter counts), and the last two differ too, though
  // the wave has ended and holds its last frame.
  const auto pixels = [file](int k) {
    return std::vector<GifByteType>(file->SavedImages[k].RasterBits, file->SavedImages[k].RasterBits + 80 * 48);
  };
  EXPECT_NE(pixels(0), pixels(1));
  EXPECT_NE(pixels(4), pixels(5));
  DGifCloseFile(file, &error);
  EXPECT_EQ(tstn({"render", (dir / "a.npz").string(), "--animate", gif, "--out", (dir / "x.png").string()}).code,
            kBadArguments);
  EXPECT_EQ(tstn({"render", (dir / "a.npz").string()}).code, kBadArguments);
  EXPECT_EQ(tstn({"render", (dir / "a.npz").string(), "--animate", (dir / "c.gif").string(), "--frames", "0,1"}).code,
            kBadArguments);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "c.gif"));
}

// tstn export: the named identity's rest and the named (identity, motion) sequence, as the dataset
// holds them; --list names every identity and motion with its split; a wrong name lists the names.
TEST(Cli, ExportWritesTheNamedSequenceAndRest) {
  TempDir dir;
  const std::string data = (dir / "data").string();
  ASSERT_EQ(tstn({"generate", "--body", "procedural:600", "--identities", "2+1", "--frames", "5", "--motions", "walk",
                  "wave", "--out", data, "-q"}).code,
            kSuccess);
  const geometry::DatasetReader reader(data);
  const Result list = tstn({"export", data, "--list"});
  ASSERT_EQ(list.code, kSuccess) << list.err;
  for (const auto& i : reader.spec().identities) EXPECT_TRUE(contains(list.out, "identity " + i.name + " (")) << list.out;
  for (const auto& m : reader.spec().motions) EXPECT_TRUE(contains(list.out, "motion " + m.name + " (")) << list.out;
  // The second identity and the second motion of its split, so that a first-entry default cannot pass.
  int wave = -1;
  for (int m = 0; m < reader.num_motions(); ++m) {
    if (reader.spec().motions[static_cast<std::size_t>(m)].name == "wave") wave = m;
  }
  ASSERT_GE(wave, 0);
  const Result seq = tstn({"export", data, "--identity", "train01", "--motion", "wave", "--out", (dir / "seq.npz").string()});
  ASSERT_EQ(seq.code, kSuccess) << seq.err;
  const geometry::MeshSequence got = geometry::read_sequence((dir / "seq.npz").string());
  const geometry::MeshSequence want = reader.sequence(1, wave), other = reader.sequence(0, wave);
  ASSERT_EQ(got.num_frames(), want.num_frames());
  EXPECT_EQ(got.F, want.F);
  for (int f = 0; f < got.num_frames(); ++f) {
    const auto k = static_cast<std::size_t>(f);
    EXPECT_LT((got.frames[k] - want.frames[k]).cwiseAbs().maxCoeff(), 1e-6) << f;
    EXPECT_GT((got.frames[k] - other.frames[k]).cwiseAbs().maxCoeff(), 1e-3) << f;  // train00 is another body
  }
  const Result rest = tstn({"export", data, "--identity", "train01", "--out", (dir / "rest.ply").string()});
  ASSERT_EQ(rest.code, kSuccess) << rest.err;
  const geometry::Mesh rest_mesh = geometry::read_mesh((dir / "rest.ply").string());
  EXPECT_LT((rest_mesh.V - reader.rest_mesh(1).V).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(rest_mesh.F, reader.faces());
  // A wrong name is refused with the names there are, and nothing is written.
  const Result wrong = tstn({"export", data, "--identity", "train07", "--out", (dir / "x.ply").string()});
  EXPECT_EQ(wrong.code, kFailure);
  EXPECT_TRUE(contains(wrong.err, "no identity 'train07'")) << wrong.err;
  EXPECT_TRUE(contains(wrong.err, "train00, train01, val00")) << wrong.err;
  const Result no_motion = tstn({"export", data, "--identity", "train00", "--motion", "jump", "--out", (dir / "y").string()});
  EXPECT_EQ(no_motion.code, kFailure);
  EXPECT_TRUE(contains(no_motion.err, "no motion 'jump'")) << no_motion.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.ply"));
  EXPECT_FALSE(std::filesystem::exists(dir / "y"));
  EXPECT_EQ(tstn({"export", data, "--identity", "train00"}).code, kBadArguments);  // no --out
}

// Issue 31: a split with no triple (one Val identity, as the README's --identities 2+1 dataset has)
// is named with the reason, not left as columns of n/a alone.
TEST(Cli, EvaluateSaysWhyASplitHasNoTriple) {
  TempDir dir;
  const std::string data = (dir / "data").string();
  ASSERT_EQ(tstn({"generate", "--body", "procedural:600", "--identities", "2+1", "--frames", "4", "--motions", "walk",
                  "--out", data, "-q"}).code,
            kSuccess);
  const Result r = tstn({"evaluate", "--data", data, "--pairs", "1", "dt"});
  EXPECT_EQ(r.code, kSuccess) << r.err;
  EXPECT_TRUE(contains(r.err, "split has no (source, target, motion) triple")) << r.err;
  EXPECT_TRUE(contains(r.err, "it has 1 identity;")) << r.err;
  EXPECT_EQ(r.err.find("train split has no"), std::string::npos) << r.err;  // Train has its pair
  EXPECT_TRUE(contains(r.out, "n/a")) << r.out;
  const Result train_only = tstn({"evaluate", "--data", data, "--pairs", "1", "--splits", "train", "dt"});
  EXPECT_EQ(train_only.code, kSuccess) << train_only.err;
  EXPECT_FALSE(contains(train_only.err, "has no (source, target, motion) triple")) << train_only.err;
}

TEST(Docs, EveryCommandHasAPageThatNamesEachOption) {
  const std::filesystem::path docs = std::filesystem::path(test::source_dir()) / "docs" / "cli";
  const std::string index = test::read_text(docs / "README.md");
  for (const Command& c : commands()) {
    SCOPED_TRACE(c.name);
    const std::filesystem::path page = docs / (std::string(c.name) + ".md");
    ASSERT_TRUE(std::filesystem::exists(page)) << page;
    const std::string text = test::read_text(page);
    EXPECT_TRUE(contains(index, std::string("(") + c.name + ".md)"));
    const Result help = tstn({c.name, "--help"});
    ASSERT_EQ(help.code, kSuccess);
    const std::regex option("--[a-z][a-z0-9-]*");
    for (auto it = std::sregex_iterator(help.out.begin(), help.out.end(), option); it != std::sregex_iterator(); ++it) {
      EXPECT_TRUE(contains(text, it->str())) << it->str() << " is missing from " << page << "; regenerate the page";
    }
  }
}

TEST(Progress, PlainLinesCarryAPlausibleRate) {
  std::ostringstream err;
  Progress progress(err, "work", /*terminal=*/false);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  progress.update(1, 10, "first");
  const std::string line = err.str();
  EXPECT_TRUE(contains(line, "work: 1/10")) << line;
  // One item in at least 50 ms: at most 20 a second (the first line once claimed millions).
  const auto at = line.find("/s");
  ASSERT_NE(at, std::string::npos) << line;
  const auto start = line.rfind(' ', at);
  EXPECT_LE(std::stod(line.substr(start + 1, at - start - 1)), 20.0) << line;
  EXPECT_TRUE(contains(line, "(first)")) << line;
}

// CMU's 01_01 opens with a T-pose: animate drops it and says so; --keep-reference-frame keeps it,
// and a vertex then jumps by most of a metre at frame 1 (issue 31, item 9).
TEST(Cli, AnimateDropsTheCmuTPoseFrameAndSaysSo) {
  TSTN_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::vector<std::string> base = {"animate", "--body", "procedural:600", "--frames", "2", "--motion",
                                         (data / "mocap" / "cmu" / "01_01.bvh").string()};
  auto largest_step = [](const geometry::MeshSequence& seq) {
    return (seq.frames[1] - seq.frames[0]).rowwise().norm().maxCoeff();
  };
  std::vector<std::string> dropped = base;
  dropped.insert(dropped.end(), {"--out", (dir / "a").string()});
  const Result a = tstn(dropped);
  ASSERT_EQ(a.code, kSuccess) << a.err;
  EXPECT_TRUE(contains(a.err, "dropped frame 0, a reference pose")) << a.err;
  EXPECT_LT(largest_step(geometry::read_sequence((dir / "a").string())), 0.1);
  std::vector<std::string> kept = base;
  kept.insert(kept.end(), {"--keep-reference-frame", "--out", (dir / "b").string()});
  const Result b = tstn(kept);
  ASSERT_EQ(b.code, kSuccess) << b.err;
  EXPECT_FALSE(contains(b.err, "dropped")) << b.err;
  EXPECT_GT(largest_step(geometry::read_sequence((dir / "b").string())), 0.4);
}

// Mocap whose joint names say nothing: the error shows the map format, a map file places it, and
// a bad map file is named with its line.
TEST(Cli, AnimateTakesAJointMapForWhatNamesCannotTell) {
  TempDir dir;
  const auto body = geometry::load_body_model("procedural:600");
  geometry::Motion walk = geometry::procedural_clip("walk", body->skeleton(), body->joints(Eigen::VectorXd()));
  std::string map;
  for (auto& name : walk.skeleton.names) {
    const std::string code = "j" + std::to_string(map.size());
    map += name + " " + code + "\n";
    name = code;
  }
  geometry::write_biovision(dir / "coded.bvh", walk);
  test::write_text(dir / "map.txt", map);
  test::write_text(dir / "bad.txt", "# a comment\npelvis\n");
  const std::vector<std::string> base = {"animate", "--body", "procedural:600", "--motion", (dir / "coded.bvh").string(),
                                         "--frames", "3"};
  auto with = [&base](std::vector<std::string> more) {
    std::vector<std::string> all = base;
    all.insert(all.end(), more.begin(), more.end());
    return all;
  };
  const Result guessed = tstn(with({"--out", (dir / "a").string()}));
  EXPECT_EQ(guessed.code, kFailure);
  EXPECT_TRUE(contains(guessed.err, "l_knee (left shin)")) << guessed.err;
  EXPECT_TRUE(contains(guessed.err, "--joint-map FILE")) << guessed.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "a"));
  const Result mapped = tstn(with({"--joint-map", (dir / "map.txt").string(), "--out", (dir / "b").string()}));
  ASSERT_EQ(mapped.code, kSuccess) << mapped.err;
  EXPECT_EQ(geometry::read_sequence((dir / "b").string()).num_frames(), 3);
  const Result bad = tstn(with({"--joint-map", (dir / "bad.txt").string(), "--out", (dir / "c").string()}));
  EXPECT_EQ(bad.code, kFailure);
  EXPECT_TRUE(contains(bad.err, "bad.txt:2")) << bad.err;
  const Result random = tstn({"animate", "--motion", "random:3", "--seconds", "0.5", "--out", (dir / "r").string()});
  ASSERT_EQ(random.code, kSuccess) << random.err;
  EXPECT_EQ(geometry::read_sequence((dir / "r").string()).num_frames(), 15);
}

// Issue 31: `tstn body -o id.obj`, `tstn animate -o walk/` and `tstn transfer --identity id.obj
// --motion walk/` failed with the defaults (a 1,993-vertex body, a 962-vertex model). The
// commands' default body is the default model's.
TEST(Cli, TheDefaultBodyIsTheDefaultModelsAndTheirMeshesTransfer) {
  const std::filesystem::path model = default_model_path();
  ASSERT_FALSE(model.empty());
  EXPECT_EQ(network::load_model(model).info.body, kDefaultBody);
  TempDir dir;
  ASSERT_EQ(tstn({"body", "-o", (dir / "id.obj").string()}).code, kSuccess);
  ASSERT_EQ(tstn({"animate", "--frames", "4", "-o", (dir / "walk").string() + "/"}).code, kSuccess);
  const Result r = tstn({"transfer", "--identity", (dir / "id.obj").string(), "--motion", (dir / "walk").string() + "/",
                         "--out", (dir / "out").string() + "/"});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_EQ(geometry::read_sequence((dir / "out").string()).num_frames(), 4);
}

// The shipped procedural model was trained on the source's true rest (--given-rest): it takes the
// body's rest for a clip posed on it, and fits the rest through the skinning for a mesh sequence.
// Either way its frames stand where the truth stands (a taller identity does not sink into the
// floor, as it did by 6 cm when the source's centroid was kept), nearer the truth than
// deformation transfer's, which is given the true rest.
TEST(Cli, TheProceduralModelTakesAClipsRestOrFitsItAndStandsWhereTheTruthStands) {
  ASSERT_TRUE(network::load_model(default_model_path()).info.network.given_source_rest);
  TempDir dir;
  const std::string shape = "1,0,0,0,0,1.2";
  ASSERT_EQ(tstn({"animate", "--beta", shape, "--motion", "walk", "--seconds", "0.5", "-o", (dir / "truth").string()}).code, kSuccess);
  ASSERT_EQ(tstn({"animate", "--motion", "walk", "--seconds", "0.5", "-o", (dir / "source").string()}).code, kSuccess);
  const auto error = [&](const std::vector<std::string>& transfer, const std::string& out) {
    std::vector<std::string> args = {"transfer", "--identity-beta", shape, "--out", (dir / out).string()};
    args.insert(args.end(), transfer.begin(), transfer.end());
    const Result r = tstn(args);
    EXPECT_EQ(r.code, kSuccess) << r.err;
    const Result c = tstn({"compare", (dir / out).string(), (dir / "truth").string(), "--report", "--json"});
    EXPECT_EQ(c.code, kSuccess) << c.err;
    return nlohmann::json::parse(c.out).at("rmsd_mean").get<double>();
  };
  const double dt = error({"--method", "dt", "--body", "procedural:1000", "--motion", "walk", "--seconds", "0.5"}, "dt");
  const double clip = error({"--motion", "walk", "--seconds", "0.5"}, "clip");
  const double sequence = error({"--motion", (dir / "source").string()}, "sequence");
  EXPECT_LT(dt, 0.01);
  EXPECT_LT(clip, dt);
  EXPECT_LT(sequence, dt);
  // A tall source given as meshes, without its rest: both methods place the result as if it stood
  // where the template stands (dt takes the body's rest by default; the fitted rest lies in the
  // template's frame), so their centroids agree frame by frame.
  ASSERT_EQ(tstn({"animate", "--beta", "1.5", "--motion", "walk", "--seconds", "0.5", "-o", (dir / "tall").string()}).code,
            kSuccess);
  for (const std::string& method : {"tstn", "dt"}) {
    const Result r = tstn({"transfer", "--method", method, "--body", "procedural:1000", "--identity-beta", shape,
                           "--motion", (dir / "tall").string(), "--out", (dir / ("tall-" + method)).string()});
    ASSERT_EQ(r.code, kSuccess) << r.err;
  }
  const auto net = geometry::read_sequence((dir / "tall-tstn").string()), by_dt = geometry::read_sequence((dir / "tall-dt").string());
  ASSERT_EQ(net.num_frames(), by_dt.num_frames());
  for (std::size_t t = 0; t < net.frames.size(); ++t) {
    EXPECT_LT((net.frames[t].colwise().mean() - by_dt.frames[t].colwise().mean()).norm(), 0.002) << "frame " << t;
  }
  // A --source-rest of another vertex count is refused, naming the file.
  ASSERT_EQ(tstn({"body", "--body", "procedural:600", "-o", (dir / "small.ply").string()}).code, kSuccess);
  const Result wrong = tstn({"transfer", "--identity-beta", shape, "--motion", (dir / "source").string(), "--source-rest",
                             (dir / "small.ply").string(), "--out", (dir / "wrong").string()});
  EXPECT_EQ(wrong.code, kFailure);
  EXPECT_TRUE(contains(wrong.err, "small.ply")) << wrong.err;
  EXPECT_TRUE(contains(wrong.err, "the source rest mesh has")) << wrong.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "wrong"));
}

TEST(Cli, TransferRunsEveryMethodOfTheRegistry) {
  TempDir dir;
  for (const char* method : {"dt", "cpst", "pose-copy", "identity-copy"}) {
    SCOPED_TRACE(method);
    const Result r = tstn({"transfer", "--method", method, "--body", "procedural:600", "--identity-beta", "0,0,0,0,0,1",
                           "--motion", "wave", "--seconds", "0.2", "--out", (dir / method).string()});
    ASSERT_EQ(r.code, kSuccess) << r.err;
    EXPECT_EQ(geometry::read_sequence((dir / method).string()).num_frames(), 6);
  }
  geometry::write_mesh(dir / "id.ply", geometry::read_sequence((dir / "dt").string()).frame(0));
  const Result unknown = tstn({"transfer", "--method", "nope", "--identity", (dir / "id.ply").string(), "--motion",
                               (dir / "dt").string(), "--out", (dir / "x").string()});
  EXPECT_EQ(unknown.code, kBadArguments);
  EXPECT_TRUE(contains(unknown.err, "known: tstn, npt, dt, cpst, pose-copy, identity-copy")) << unknown.err;
  const Result no_rest = tstn({"transfer", "--method", "dt", "--identity", (dir / "id.ply").string(), "--motion",
                               (dir / "dt").string(), "--out", (dir / "x").string()});
  EXPECT_EQ(no_rest.code, kBadArguments);
  EXPECT_TRUE(contains(no_rest.err, "--source-rest")) << no_rest.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x"));
}

// Issue 31, item 8: the procedural body stands on y = 0 and MakeHuman about the origin (feet near
// y = -0.85), so the two sat at different heights side by side. --floor zero stands either on y = 0;
// --floor model, the default, keeps the model's frame (docs/conventions.md, The floor).
TEST(Cli, FloorZeroStandsEveryBodyOnTheFloor) {
  TSTN_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string makehuman = "makehuman:" + (data / "makehuman").string();
  for (const std::string& spec : {std::string("procedural:600"), makehuman}) {
    SCOPED_TRACE(spec);
    const auto body = geometry::load_body_model(spec, spec == makehuman ? 2000 : 0);
    const std::vector<std::string> common = {"--body", spec, "--decimate", spec == makehuman ? "2000" : "0", "--beta", "0.3"};
    auto with = [&common](std::vector<std::string> head, std::initializer_list<std::string> tail) {
      head.insert(head.end(), common.begin(), common.end());
      head.insert(head.end(), tail);
      return head;
    };
    Eigen::VectorXd beta = Eigen::VectorXd::Zero(1);
    beta(0) = 0.3;
    const geometry::Vertices rest = body->rest_vertices(beta);
    ASSERT_EQ(tstn(with({"body"}, {"-o", (dir / "model.ply").string()})).code, kSuccess);
    ASSERT_EQ(tstn(with({"body"}, {"--floor", "zero", "-o", (dir / "zero.ply").string()})).code, kSuccess);
    const geometry::Mesh model = geometry::read_mesh(dir / "model.ply"), zero = geometry::read_mesh(dir / "zero.ply");
    EXPECT_LT((model.V - rest).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_NEAR(zero.V.col(1).minCoeff(), 0.0, 1e-6);
    const double lift = -rest.col(1).minCoeff();
    EXPECT_LT((zero.V.col(1).array() - model.V.col(1).array() - lift).abs().maxCoeff(), 1e-6);
    EXPECT_LT((zero.V.leftCols(1) - model.V.leftCols(1)).cwiseAbs().maxCoeff(), 1e-9);
    if (spec == makehuman) {
      EXPECT_LT(model.V.col(1).minCoeff(), -0.5);  // the model's frame: about the origin
    }
    // animate lifts every frame by the rest's height.
    ASSERT_EQ(tstn(with({"animate"}, {"--frames", "3", "-o", (dir / "m.npz").string()})).code, kSuccess);
    ASSERT_EQ(tstn(with({"animate"}, {"--frames", "3", "--floor", "zero", "-o", (dir / "z.npz").string()})).code, kSuccess);
    const geometry::MeshSequence m = geometry::read_sequence((dir / "m.npz").string()),
                                 z = geometry::read_sequence((dir / "z.npz").string());
    ASSERT_EQ(z.num_frames(), 3);
    for (int t = 0; t < 3; ++t) {
      EXPECT_LT((z.frames[t].col(1).array() - m.frames[t].col(1).array() - lift).abs().maxCoeff(), 1e-5) << t;
    }
  }
  const Result bad = tstn({"body", "--body", "procedural:600", "--floor", "ground", "-o", (dir / "x.ply").string()});
  EXPECT_EQ(bad.code, kBadArguments);
  EXPECT_TRUE(contains(bad.err, "takes model or zero")) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.ply"));
}

// Issue 31, item 7: transfer, animate and generate print JSON on --json, and transfer reports its
// progress (plain lines here, where stderr is no terminal), silenced by -q.
TEST(Cli, TransferAnimateAndGeneratePrintJsonAndTransferItsProgress) {
  TempDir dir;
  const std::string walk = (dir / "walk.npz").string();
  const Result a = tstn({"animate", "--body", "procedural:600", "--frames", "4", "-o", walk, "--json"});
  ASSERT_EQ(a.code, kSuccess) << a.err;
  const auto aj = nlohmann::json::parse(a.out);
  const geometry::MeshSequence seq = geometry::read_sequence(walk);
  EXPECT_EQ(aj.at("output"), walk);
  EXPECT_EQ(aj.at("frames"), 4);
  EXPECT_EQ(aj.at("vertices"), seq.num_vertices());
  EXPECT_EQ(aj.at("faces"), seq.F.rows());
  EXPECT_EQ(aj.at("motion"), "procedural:walk");
  EXPECT_EQ(aj.at("dynamics"), false);

  const std::string out = (dir / "dt.npz").string();
  const Result t = tstn({"transfer", "--method", "dt", "--body", "procedural:600", "--identity-beta", "0,0,0,0,0,1",
                         "--motion", walk, "--out", out, "--json"});
  ASSERT_EQ(t.code, kSuccess) << t.err;
  const auto tj = nlohmann::json::parse(t.out);
  EXPECT_EQ(tj.at("output"), out);
  EXPECT_EQ(tj.at("method"), "dt");
  EXPECT_TRUE(tj.at("model").is_null());
  EXPECT_EQ(tj.at("frames"), geometry::read_sequence(out).num_frames());
  EXPECT_EQ(tj.at("frames"), 4);
  EXPECT_GT(tj.at("seconds").at("total").get<double>(), 0.0);
  EXPECT_GE(tj.at("seconds").at("total").get<double>(), tj.at("seconds").at("prepare").get<double>());
  EXPECT_TRUE(contains(t.err, "transfer: 4/4 100.0%")) << t.err;
  const Result quiet = tstn({"transfer", "--method", "pose-copy", "--body", "procedural:600", "--identity-beta", "0",
                             "--motion", walk, "--out", (dir / "pc.npz").string(), "-q"});
  ASSERT_EQ(quiet.code, kSuccess) << quiet.err;
  EXPECT_FALSE(contains(quiet.err, "transfer:")) << quiet.err;

  const std::string data = (dir / "ds").string();
  const Result g = tstn({"generate", "--body", "procedural:600", "--identities", "2+1", "--frames", "4", "--motions",
                         "walk", "squat", "--out", data, "--json"});
  ASSERT_EQ(g.code, kSuccess) << g.err;
  const auto gj = nlohmann::json::parse(g.out);
  EXPECT_EQ(gj.at("output"), data);
  EXPECT_EQ(gj.at("identities").at("total"), 3);
  EXPECT_EQ(gj.at("identities").at("training"), 2);
  EXPECT_EQ(gj.at("identities").at("validation"), 1);
  const geometry::DatasetReader reader(data);
  EXPECT_EQ(gj.at("motions"), reader.num_motions());
  EXPECT_GE(reader.num_motions(), 2u);
  EXPECT_EQ(gj.at("vertices"), seq.num_vertices());
}

// A posed body at 1500 vertices, remeshed: a scan whose true template positions are known.
struct KnownScan {
  geometry::Mesh truth;
  geometry::Scan scan;
};
KnownScan known_scan(const geometry::SyntheticScanOptions& o = {}) {
  const auto body = geometry::load_body_model("procedural:1500");
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(body->num_shape_parameters());
  beta(5) = -0.6;
  const geometry::Motion walk = geometry::procedural_clip("walk", body->skeleton(), body->joints(beta));
  geometry::Pose pose = walk.frames[20];
  pose.translation.setZero();
  KnownScan k;
  k.truth = body->posed_mesh(beta, pose);
  k.scan = geometry::synthetic_scan(k.truth, o);
  return k;
}

TEST(Cli, FitWritesTheTemplateOnTheScanAndReportsIt) {
  TempDir dir;
  const KnownScan k = known_scan();
  geometry::write_mesh(dir / "scan.ply", geometry::Mesh{k.scan.points, k.scan.faces});
  const std::string fitted = (dir / "fitted.obj").string(), heat = (dir / "heat.ply").string();
  const Result r = tstn({"fit", "--body", "procedural:1500", "--scan", (dir / "scan.ply").string(), "--out", fitted, "--rest",
                         (dir / "rest.ply").string(), "--heat-map", heat, "--report", (dir / "report.json").string()});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_TRUE(contains(r.out, "scan to template: mean")) << r.out;
  EXPECT_TRUE(contains(r.out, "coverage")) << r.out;
  const geometry::Mesh mesh = geometry::read_mesh(fitted);
  ASSERT_EQ(mesh.V.rows(), k.truth.V.rows());
  EXPECT_LT(std::sqrt((mesh.V - k.truth.V).rowwise().squaredNorm().mean()), 0.003);
  EXPECT_EQ(geometry::read_mesh(dir / "rest.ply").V.rows(), k.truth.V.rows());
  EXPECT_TRUE(contains(test::read_text(heat), "property float quality"));
  const auto report = nlohmann::json::parse(test::read_text(dir / "report.json"));
  EXPECT_FALSE(report.at("poor").get<bool>());
  EXPECT_LT(report.at("scan_to_template").at("p95").get<double>(), 0.003);
  EXPECT_NEAR(report.at("beta").at("girth").get<double>(), -0.6, 0.1);
  EXPECT_EQ(report.at("outputs").size(), 3u);

  // A box: written, flagged, exit 1; --accept-poor makes it 0. --json prints the same report.
  geometry::Mesh box = geometry::make_cube(1.0);
  box.V.col(1) *= 1.7;
  geometry::SyntheticScanOptions coarse;
  coarse.edge_length = 0.05;
  const geometry::Scan box_scan = geometry::synthetic_scan(box, coarse);
  geometry::write_mesh(dir / "box.off", geometry::Mesh{box_scan.points, box_scan.faces});
  const std::vector<std::string> fit_box = {"fit", "--body", "procedural:600", "--scan", (dir / "box.off").string(), "--out",
                                            (dir / "box_fit.ply").string()};
  const Result poor = tstn(fit_box);  // a small body: a poor fit runs every step
  EXPECT_EQ(poor.code, kFailure);
  EXPECT_TRUE(contains(poor.out, "POOR FIT")) << poor.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "box_fit.ply"));
  std::vector<std::string> accepted = fit_box;
  accepted.insert(accepted.end(), {"--accept-poor", "--json"});
  const Result json = tstn(accepted);
  EXPECT_EQ(json.code, kSuccess);
  EXPECT_TRUE(nlohmann::json::parse(json.out).at("poor").get<bool>());
}

// A line is no body, whether or not the scan may be partial: the template lies off it, and the
// needle it would take has a girth no person has (issue 28).
TEST(Cli, FitFlagsALinePoorEvenAsAPartialScan) {
  TempDir dir;
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (int i = 0; i < 1000; ++i) ply << "0 " << 1.7 * i / 999.0 << " 0\n";
  test::write_text(dir / "line.ply", ply.str());
  const std::vector<std::string> fit = {"fit", "--body", "procedural:600", "--scan", (dir / "line.ply").string(),
                                        "--out", (dir / "fit.ply").string()};
  const Result whole = tstn(fit);
  EXPECT_EQ(whole.code, kFailure);
  EXPECT_TRUE(contains(whole.out, "POOR FIT: the fitted body lies")) << whole.out;
  std::vector<std::string> partial = fit;
  partial.insert(partial.end(), {"--partial-scan", "--json", "--accept-poor"});
  const Result part = tstn(partial);
  EXPECT_EQ(part.code, kSuccess);
  const auto report = nlohmann::json::parse(part.out);
  EXPECT_TRUE(report.at("poor").get<bool>());
  EXPECT_TRUE(contains(report.at("problem").get<std::string>(), "outside the procedural body's range")) << part.out;
}

TEST(Cli, FitRefusesWhatItCannotFit) {
  TempDir dir;
  KnownScan k = known_scan();
  geometry::write_mesh(dir / "mm.ply", geometry::Mesh{1000.0 * k.scan.points, k.scan.faces});
  const std::string out = (dir / "out.ply").string();
  const Result mm = tstn({"fit", "--body", "procedural:1500", "--scan", (dir / "mm.ply").string(), "--out", out});
  EXPECT_EQ(mm.code, kFailure);
  EXPECT_TRUE(contains(mm.err, "mm.ply") && contains(mm.err, "--scan-scale 0.001")) << mm.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // With the scale given, the same file fits.
  EXPECT_EQ(tstn({"fit", "--body", "procedural:1500", "--scan", (dir / "mm.ply").string(), "--scan-scale", "0.001", "--out", out}).code,
            kSuccess);
  test::write_text(dir / "empty.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 0\nDATA ascii\n");
  const Result empty = tstn({"fit", "--scan", (dir / "empty.pcd").string(), "--out", out});
  EXPECT_EQ(empty.code, kFailure);
  EXPECT_TRUE(contains(empty.err, "empty.pcd")) << empty.err;
  EXPECT_EQ(tstn({"fit", "--scan", (dir / "mm.ply").string(), "--out", out, "--up", "w"}).code, kBadArguments);
  EXPECT_EQ(tstn({"fit", "--scan", (dir / "mm.ply").string(), "--out", out, "--scan-scale", "-1"}).code, kBadArguments);
  EXPECT_EQ(tstn({"fit", "--scan", (dir / "mm.ply").string(), "--out", (dir / "out.xyz").string()}).code, kFailure);
}

// Issue 29, defect 29: --motion random:abc and random:-1 exited 1 after seconds of work.
TEST(Cli, AMalformedRandomSeedIsABadArgument) {
  TempDir dir;
  for (const char* bad : {"random:abc", "random:-1"}) {
    const Result r = tstn({"animate", "--motion", bad, "-o", (dir / "out").string()});
    EXPECT_EQ(r.code, kBadArguments) << r.err;
    EXPECT_TRUE(contains(r.err, "random:SEED")) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

// Issue 29, defect 5: fit --scan S --out S --heat-map S --report S exited 0 with the scan gone.
TEST(Cli, OutputsThatNameAnInputOrEachOtherAreRefused) {
  TempDir dir;
  KnownScan k = known_scan();
  const std::string scan = (dir / "scan.ply").string();
  geometry::write_mesh(scan, geometry::Mesh{k.scan.points, k.scan.faces});
  const std::string before = test::read_text(scan);
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--out", scan}, {"--out", (dir / "f.ply").string(), "--heat-map", scan},
        {"--out", (dir / "f.ply").string(), "--report", (dir / "." / "scan.ply").string()},
        {"--out", (dir / "f.ply").string(), "--heat-map", (dir / "f.ply").string()}}) {
    std::vector<std::string> args{"fit", "--scan", scan};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = tstn(args);
    EXPECT_EQ(r.code, kBadArguments) << r.err;
    EXPECT_TRUE(contains(r.err, "same file")) << r.err;
  }
  EXPECT_EQ(test::read_text(scan), before);
  EXPECT_FALSE(std::filesystem::exists(dir / "f.ply"));
  // transfer likewise: its output may not be the identity.
  const Result t = tstn({"transfer", "--method", "pose-copy", "--identity", scan, "--motion", "walk", "--out", scan});
  EXPECT_EQ(t.code, kBadArguments) << t.err;
  EXPECT_TRUE(contains(t.err, "same file")) << t.err;
  EXPECT_EQ(test::read_text(scan), before);
  // A motion's frames and an output pattern over the same folder.
  std::filesystem::create_directories(dir / "frames");
  geometry::write_mesh(dir / "frames" / "frame_0000.ply", geometry::Mesh{k.scan.points, k.scan.faces});
  const std::string frame0 = test::read_text(dir / "frames" / "frame_0000.ply");
  for (const std::string& motion : {(dir / "frames").string(), (dir / "frames" / "frame_%04d.ply").string()}) {
    const Result p = tstn({"transfer", "--method", "pose-copy", "--identity", scan, "--motion", motion, "--out",
                           (dir / "frames" / "frame_%04d.ply").string()});
    EXPECT_EQ(p.code, kBadArguments) << p.err;
    EXPECT_TRUE(contains(p.err, "same file")) << p.err;
  }
  EXPECT_EQ(test::read_text(dir / "frames" / "frame_0000.ply"), frame0);
}

TEST(Cli, TransferFitsACloudIdentityFirst) {
  TempDir dir;
  geometry::SyntheticScanOptions cloud;
  cloud.cloud_points = 6000;
  const KnownScan k = known_scan(cloud);
  std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(k.scan.points.rows()) +
                    "\nHEIGHT 1\nPOINTS " + std::to_string(k.scan.points.rows()) + "\nDATA ascii\n";
  for (Eigen::Index i = 0; i < k.scan.points.rows(); ++i) {
    pcd += std::to_string(k.scan.points(i, 0)) + " " + std::to_string(k.scan.points(i, 1)) + " " + std::to_string(k.scan.points(i, 2)) + "\n";
  }
  test::write_text(dir / "person.pcd", pcd);
  const std::vector<std::string> base = {"transfer", "--method", "dt", "--body", "procedural:1500", "--identity",
                                         (dir / "person.pcd").string(), "--motion", "wave", "--seconds", "0.2"};
  std::vector<std::string> without = base, with = base;
  without.insert(without.end(), {"--out", (dir / "no").string()});
  const Result refused = tstn(without);
  EXPECT_NE(refused.code, kSuccess);
  EXPECT_TRUE(contains(refused.err, "--fit")) << refused.err;
  with.insert(with.end(), {"--fit", "--out", (dir / "yes").string()});
  const Result r = tstn(with);
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_EQ(geometry::read_sequence((dir / "yes").string()).num_frames(), 6);
  // A mesh in another topology is refused by dt with the same way out.
  geometry::write_mesh(dir / "remeshed.ply", geometry::make_icosphere(2));
  without[6] = (dir / "remeshed.ply").string();
  const Result other = tstn(without);
  EXPECT_NE(other.code, kSuccess);
  EXPECT_TRUE(contains(other.err, "transfer --fit")) << other.err << other.out;
}

TEST(Cli, PlotDrawsTrainingLogsAndNamesABadLine) {
  TempDir dir;
  test::write_text(dir / "a.pt.jsonl", "{\"epoch\": 1, \"val_rmsd\": 0.2}\n{\"epoch\": 2, \"val_rmsd\": 0.1}\n");
  const Result r = tstn({"plot", "run=" + (dir / "a.pt.jsonl").string(), "--out", (dir / "c.png").string()});
  ASSERT_EQ(r.code, kSuccess) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "c.png"));
  test::write_text(dir / "b.jsonl", "{\"epoch\": 1, \"val_rmsd\": 0.2}\nnot json\n");
  const Result bad = tstn({"plot", (dir / "b.jsonl").string(), "--out", (dir / "d.png").string()});
  EXPECT_EQ(bad.code, kFailure);
  EXPECT_TRUE(contains(bad.err, "b.jsonl:2")) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "d.png"));
  const Result missing = tstn({"plot", (dir / "a.pt.jsonl").string(), "--metric", "nope", "--out", (dir / "e.png").string()});
  EXPECT_EQ(missing.code, kFailure);
  EXPECT_TRUE(contains(missing.err, "\"nope\"")) << missing.err;
}

}  // namespace
}  // namespace tstn::cli
