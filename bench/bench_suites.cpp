#include "bench_suites.h"

#include "bench_report.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <random>
#include <regex>
#include <sstream>

#include <unistd.h>

#include <cstdio>
#include <flann/flann.hpp>

#include "cli.h"
#include "tstn/evaluation/metrics/hausdorff.h"
#include "tstn/evaluation/metrics/surface_hausdorff.h"
#include "tstn/geometry/baselines/contact_preserving_transfer.h"
#include "tstn/geometry/baselines/deformation_transfer.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/motion/motion_source.h"

namespace tstn::cli {
namespace {

using Clock = BenchClock;
namespace fs = std::filesystem;

double ms_since(Clock::time_point t) { return 1e3 * seconds_since(t); }

// The symmetric vertex Hausdorff distance by FLANN's exact single kd-tree: both trees built, one
// nearest-neighbour query per point each way.
double flann_hausdorff(const geometry::Vertices& A, const geometry::Vertices& B) {
  auto directed = [](const geometry::Vertices& P, const geometry::Vertices& Q) {
    flann::Matrix<double> data(const_cast<double*>(Q.data()), static_cast<std::size_t>(Q.rows()), 3);
    flann::Index<flann::L2_Simple<double>> index(data, flann::KDTreeSingleIndexParams(8));
    index.buildIndex();
    flann::Matrix<double> queries(const_cast<double*>(P.data()), static_cast<std::size_t>(P.rows()), 3);
    std::vector<std::vector<std::size_t>> idx;
    std::vector<std::vector<double>> dist;
    flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED);
    index.knnSearch(queries, idx, dist, 1, params);
    double worst = 0.0;
    for (const auto& d : dist) worst = std::max(worst, d[0]);
    return std::sqrt(worst);
  };
  return std::max(directed(A, B), directed(B, A));
}

void hausdorff_figures(Report& report, const std::string& key, const std::string& what, const geometry::Vertices& A,
                       const geometry::Vertices& B, int warmup) {
  double exact = 0.0, brute = 0.0, flann = 0.0;
  const Timing t_brute = time_ms(warmup, 3, [&] { brute = eval::vertex_hausdorff_brute_force(A, B).value; });
  const Timing t_flann = time_ms(warmup, 11, [&] { flann = flann_hausdorff(A, B); });
  const Timing t_tstn = time_ms(warmup, 51, [&] { exact = eval::vertex_hausdorff(A, B).value; });
  const bool agree = exact == brute && std::abs(flann - brute) < 1e-12;
  report.text() << "vertex HDF, " << what << " (" << A.rows() << " x " << B.rows() << "): tstn " << describe(t_tstn, 2)
                << ", FLANN kd-tree " << describe(t_flann, 2) << ", brute force " << describe(t_brute, 2) << " ("
                << t_brute.median_ms / t_tstn.median_ms << "x); values " << (agree ? "agree" : "DIFFER") << " (" << exact
                << " m)\n";
  report.figure(key + "/tstn", to_json(t_tstn));
  report.figure(key + "/flann", to_json(t_flann));
  report.figure(key + "/brute_force", to_json(t_brute));
  report.figure(key + "/values_agree", agree);
  report.figure(key + "/value_m", exact);
}

// Vertex HDF on 6890-vertex sets: the evaluation's case (a prediction against its truth: two
// builds in the same pose, a few centimetres apart) and two independent random clouds.
void hausdorff_suite(Report& report, int warmup) {
  std::ostream& out = report.text();
  const auto body = geometry::load_body_model("procedural:7200", 6890);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(10), b = Eigen::VectorXd::Zero(10);
  a(5) = 0.3;
  b(0) = -0.2;
  const auto motion = geometry::load_motion("walk", *body);
  const auto poses = geometry::body_poses(motion, *body, b);
  const geometry::Vertices A = body->posed_vertices(a, poses[3]), B = body->posed_vertices(b, poses[3]);
  out << "procedural body decimated to " << body->num_vertices() << " vertices\n";
  hausdorff_figures(report, "vertex_hausdorff/two_builds", "two builds in one pose", A, B, warmup);
  std::mt19937 rng(1);
  std::normal_distribution<double> d(0.0, 0.3);
  geometry::Vertices R(A.rows(), 3), S(A.rows(), 3);
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    R.row(i) << d(rng), d(rng), d(rng);
    S.row(i) << d(rng), d(rng), d(rng);
  }
  hausdorff_figures(report, "vertex_hausdorff/random_clouds", "two random clouds", R, S, warmup);
  out << "anchors measured on another day, not in this run (docs/design.md): scipy directed_hausdorff both ways 67 ms, "
         "cKDTree 8.8 ms\n";
  for (double bound : {1e-3, 1e-4}) {
    eval::SurfaceHausdorffResult r;
    const Timing t = time_ms(warmup, 3, [&] {
      r = eval::surface_hausdorff({A, body->faces()}, {B, body->faces()}, {bound});
    });
    out << "surface HDF (CGAL bounded error " << std::setprecision(4) << bound << " m): " << std::setprecision(2)
        << describe(t, 2) << ", " << r.value << " m\n";
    const std::string key = bound < 5e-4 ? "surface_hausdorff/bound_1e-4" : "surface_hausdorff/bound_1e-3";
    report.figure(key + "/time", to_json(t));
    report.figure(key + "/value_m", r.value);
  }
}

// Deformation transfer and its contact-preserving extension on the MakeHuman body (13,380
// vertices), or the procedural body at that size without the shared data.
void transfer_baselines_suite(Report& report, const fs::path& data) {
  std::ostream& out = report.text();
  std::error_code ec;
  const bool makehuman = fs::is_directory(data / "makehuman", ec);
  const auto body = geometry::load_body_model(makehuman ? "makehuman:" + (data / "makehuman").string() : "procedural:13380");
  const std::string name = makehuman ? "MakeHuman" : "procedural (no ../shared/data)";
  Eigen::VectorXd source = Eigen::VectorXd::Zero(body->num_shape_parameters()), target = source;
  target(0) = 0.8;
  if (target.size() > 1) target(1) = -0.6;
  const geometry::Mesh rest = body->rest_mesh(source);
  const auto motion = geometry::load_motion(makehuman ? (data / "mocap" / "cmu" / "01_01.bvh").string() : "walk", *body);
  const auto poses = geometry::body_poses(motion, *body, source);
  const auto factor_start = Clock::now();
  const geometry::DeformationTransferSolver dt(rest, body->rest_vertices(target));
  const double factor_ms = ms_since(factor_start);
  const int frames = std::min<int>(20, static_cast<int>(poses.size()));
  std::vector<geometry::Vertices> posed;
  for (int k = 0; k < frames; ++k) posed.push_back(body->posed_vertices(source, poses[static_cast<std::size_t>(k)]));
  std::vector<double> per_frame;
  for (const auto& p : posed) {
    const auto s = Clock::now();
    const geometry::Vertices v = dt.transfer(p);
    per_frame.push_back(ms_since(s));
    if (v.rows() != p.rows()) throw Error("deformation transfer lost vertices");
  }
  const Timing dt_frame = summarize_ms(per_frame, 0);
  out << "deformation transfer, " << name << " body (" << body->num_vertices() << " vertices, " << dt.num_unknowns()
      << " unknowns): factorisation " << factor_ms << " ms, " << describe(dt_frame, 2) << "/frame (target <= 50)\n";
  report.figure("deformation_transfer/body", name);
  report.figure("deformation_transfer/vertices", body->num_vertices());
  report.figure("deformation_transfer/factorisation_ms", factor_ms);
  report.figure("deformation_transfer/frame", to_json(dt_frame));
  const geometry::ContactPreservingTransfer cpst(rest, body->rest_vertices(target),
                                                 geometry::BodyParts(body->part_labels(), body->skeleton().parents,
                                                                     body->faces()));
  std::vector<double> cp;
  int contacts = 0, before = 0, after = 0;
  for (const auto& p : posed) {
    const auto s = Clock::now();
    const auto r = cpst.transfer(p);
    cp.push_back(ms_since(s));
    contacts += r.contacts;
    before += r.penetrations_before;
    after += r.penetrations_after;
  }
  const Timing cp_frame = summarize_ms(cp, 0);
  report.figure("contact_preserving_transfer/frame", to_json(cp_frame));
  report.figure("contact_preserving_transfer/contacts", contacts);
  report.figure("contact_preserving_transfer/penetrating_before", before);
  report.figure("contact_preserving_transfer/penetrating_after", after);
  out << "contact-preserving transfer, same body: " << describe(cp_frame, 2) << "/frame; "
      << contacts << " source contacts imposed, penetrating vertices " << before << " -> " << after
      << " over the frames (the paper's CPST: 20 minutes a frame)\n";
}

}  // namespace

int evaluation_suite(const po::variables_map& vm, CommandContext& context) {
  Report report(context.out, "evaluation", vm["json"].as<bool>());
  report.text() << std::fixed << std::setprecision(2);
  hausdorff_suite(report, std::max(0, vm["warmup"].as<int>()));
  transfer_baselines_suite(report, vm["data"].as<std::string>());
  report.finish();
  return kSuccess;
}

}  // namespace tstn::cli

namespace tstn::cli {
namespace {

// Runs the tstn executable with `args` and returns what it printed; throws when it fails.
std::string run_self(const std::string& args) {
  const std::string command = "'" + tstn_executable() + "' " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw Error("cannot run " + command);
  std::string out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  if (pclose(pipe) != 0) throw Error("the benchmark's run failed: " + command + "\n" + out);
  return out;
}

double figure(const std::string& text, const std::string& rank, const std::string& what) {
  const std::regex pattern("rank " + rank + ": ([0-9.e+-]+) steps/s(, allreduce ([0-9.e+-]+) ms/step)?");
  std::smatch m;
  if (!std::regex_search(text, m, pattern)) throw Error("no figures in the run's output:\n" + text);
  return what == "steps" ? std::stod(m[1]) : (m[3].matched ? std::stod(m[3]) : 0.0);
}

}  // namespace

std::string tstn_executable() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find this executable (/proc/self/exe)");
  const std::filesystem::path tstn = exe.parent_path() / "tstn";
  if (!std::filesystem::exists(tstn)) throw Error("tstn-bench runs tstn, which is not beside it", {tstn.string()});
  return tstn.string();
}

int distributed_suite(const po::variables_map& vm, CommandContext& context) {
  Report report(context.out, "distributed", vm["json"].as<bool>());
  std::ostream& out = report.text();
  namespace fs = std::filesystem;
  const ScratchDir scratch("distributed");
  const fs::path& dir = scratch.path();
  const std::string data = (dir / "data").string();
  run_self("generate --body procedural:2000 --identities 4+2 --frames 20 --out '" + data + "' -q");
  // The CPU protocol's network; a global batch of 2 windows a step either way.
  const std::string common = "train --data '" + data + "' --epochs 1 --steps 20 --width 128 --global-hidden 256 "
                             "--lstm-hidden 128 --lstm-layers 2 --validation 0 ";
  const std::string one = run_self(common + "--out '" + (dir / "one.pt").string() + "' --batch 2 --threads 2");
  const std::string two = run_self(common + "--out '" + (dir / "two.pt").string() + "' --batch 1 --threads 1 --nproc 2");
  out << std::fixed << std::setprecision(2);
  out << "training, procedural body 2000 vertices, width 128, global batch 2, 20 steps:\n"
      << "  1 rank x 2 threads: " << figure(one, "0", "steps") << " steps/s\n"
      << "  2 ranks x 1 thread (Gloo on loopback): " << figure(two, "0", "steps") << " steps/s, allreduce "
      << figure(two, "0", "allreduce") << " ms/step (rank 0), " << figure(two, "1", "allreduce") << " ms/step (rank 1)\n";
  report.figure("one_rank_two_threads/steps_per_s", figure(one, "0", "steps"));
  report.figure("two_ranks_one_thread/steps_per_s", figure(two, "0", "steps"));
  report.figure("two_ranks_one_thread/allreduce_ms_rank0", figure(two, "0", "allreduce"));
  report.figure("two_ranks_one_thread/allreduce_ms_rank1", figure(two, "1", "allreduce"));
  report.finish();
  return kSuccess;
}

}  // namespace tstn::cli

namespace tstn::cli {
namespace {

// Said of a peak that is only an upper bound (no GNU time to measure the child alone).
std::string bound_note(const ChildCost& c) { return c.own_peak ? "" : " (an upper bound: apt-get install time)"; }

// One child run of tstn, measured; throws with its output when it fails.
ChildCost run_tstn(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {tstn_executable()};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildCost cost = run_measured(argv);
  if (cost.status != 0) {
    std::string line;
    for (const auto& a : argv) line += a + " ";
    throw Error("the benchmark's run failed: " + line + "\n" + cost.output);
  }
  return cost;
}

}  // namespace

int startup_suite(const po::variables_map& vm, CommandContext& context) {
  namespace fs = std::filesystem;
  Report report(context.out, "startup", vm["json"].as<bool>());
  std::ostream& out = report.text();
  out << std::fixed << std::setprecision(1);
  const int repeats = std::max(1, std::min(vm["repeats"].as<int>(), 51));
  const int warmup = std::max(0, vm["warmup"].as<int>());
  const ScratchDir scratch("startup");
  const fs::path& dir = scratch.path();
  const std::string mesh = (dir / "body.obj").string();
  run_tstn({"body", "-q", "--body", "procedural:2000", "-o", mesh});
  run_tstn({"animate", "-q", "--body", "procedural:2000", "--frames", "2", "-o", (dir / "walk").string()});
  const std::string a = (dir / "walk" / "frame_0000.ply").string(), b = (dir / "walk" / "frame_0001.ply").string();
  // A 30-frame transfer by a method without a network, from files: it runs in the front too.
  const std::string identity = (dir / "identity.obj").string(), motion = (dir / "walk30.npz").string();
  run_tstn({"body", "-q", "--body", "procedural:2000", "--beta", "1,0.5,0,0,0,1", "-o", identity});
  run_tstn({"animate", "-q", "--body", "procedural:2000", "--frames", "30", "-o", motion});
  using Runs = std::vector<std::pair<std::string, std::vector<std::string>>>;
  const Runs light = {{"version", {"--version"}}, {"info", {"info", mesh}}, {"compare", {"compare", a, b, "--report"}}};
  const Runs transfers = {
      {"transfer_pose_copy", {"transfer", "--method", "pose-copy", "--identity", identity, "--motion", motion, "--out",
                              (dir / "pose-copy.npz").string()}},
      {"transfer_dt", {"transfer", "--method", "dt", "--identity", identity, "--source-rest", mesh, "--motion", motion,
                       "--out", (dir / "dt.npz").string()}}};
  auto measure = [&](const Runs& runs, const std::string& executable, const std::string& suffix) {
    for (const auto& [name, args] : runs) {
      std::vector<double> ms;
      double peak = 0;
      bool own = true;
      for (int k = 0; k < warmup + repeats; ++k) {
        std::vector<std::string> argv = {executable};
        argv.insert(argv.end(), args.begin(), args.end());
        const ChildCost c = run_measured(argv);
        if (c.status != 0) throw Error("tstn " + name + " failed:\n" + c.output);  // compare --report exits 0
        if (k < warmup) continue;
        ms.push_back(1e3 * c.seconds);
        peak = std::max(peak, c.peak_rss_mib);
        own = own && c.own_peak;
      }
      const Timing t = summarize_ms(ms, warmup);
      std::string line = fs::path(executable).filename().string();
      for (const auto& x : args) line += " " + (x.size() > 20 ? fs::path(x).filename().string() : x);
      out << "  " << std::left << std::setw(46) << line << std::right << " " << describe(t) << ", peak RSS " << peak
          << " MiB" << (own ? "" : " (an upper bound: apt-get install time)") << "\n";
      report.figure(name + suffix + "/time", to_json(t));
      report.figure(name + suffix + "/peak_rss_mib", peak);
    }
  };
  const std::string front = tstn_executable(), full = (fs::path(front).parent_path() / "tstn-full").string();
  out << "the light front (tstn), a 2000-vertex procedural body, " << repeats << " runs each after " << warmup
      << " warm-up (target: 50 ms and 40 MB each):\n";
  measure(light, front, "");
  out << "a 30-frame transfer from files, in the front without libtorch (target: 500 ms each):\n";
  measure(transfers, front, "");
  out << "the same in tstn-full, which loads libtorch (the baseline: how every transfer ran before):\n";
  measure(transfers, full, "_full");
  report.finish();
  return kSuccess;
}

int transfer_suite(const po::variables_map& vm, CommandContext& context) {
  namespace fs = std::filesystem;
  Report report(context.out, "transfer", vm["json"].as<bool>());
  std::ostream& out = report.text();
  out << std::fixed << std::setprecision(2);
  const int frames = vm["frames"].as<int>();
  if (frames < 8) throw InvalidInput("--frames must be at least 8");
  const std::string threads = std::to_string(vm["threads"].as<int>());
  const std::vector<int> sizes = int_list(vm["sizes"].as<std::string>(), "sizes", 500);
  const ScratchDir scratch("transfer");
  const fs::path& dir = scratch.path();
  const std::string seconds = std::to_string(frames / 30.0 + 1.0);  // the procedural walk, at 30 fps
  for (const int n : sizes) {
    // The paper's network at the paper's size (N 6890 and up), the cpu protocol's below it. Their
    // weights are one training step old: the cost of inference does not depend on them.
    const bool paper = n >= 6890;
    const std::string body = "procedural:" + std::to_string(n), tag = "N" + std::to_string(n);
    const std::string data = (dir / (tag + "-data")).string();
    run_tstn({"generate", "-q", "--body", body, "--identities", "4+2", "--frames", "120", "--out", data});
    std::vector<std::string> net = {"train", "-q", "--data", data, "--epochs", "1", "--steps", "1", "--validation", "0",
                                    "--threads", threads};
    if (!paper) {
      for (const char* a : {"--width", "128", "--global-hidden", "256", "--lstm-hidden", "128", "--lstm-layers", "2"}) net.push_back(a);
    }
    const std::string tstn_model = (dir / (tag + "-tstn.pt")).string(), npt_model = (dir / (tag + "-npt.pt")).string();
    auto with = [](std::vector<std::string> v, std::initializer_list<std::string> more) {
      v.insert(v.end(), more);
      return v;
    };
    run_tstn(with(net, {"--out", tstn_model}));
    run_tstn(with(net, {"--window", "1", "--temporal", "none", "--out", npt_model}));
    out << body << " (" << (paper ? "the paper's network, width 1024" : "the cpu protocol's network, width 128") << "), "
        << frames << " frames of the procedural walk, " << (threads == "0" ? "all cores" : threads + " threads") << ":\n";
    report.figure(tag + "/network", paper ? "paper (width 1024)" : "cpu (width 128)");
    for (const std::string method : {"tstn", "npt", "dt", "cpst"}) {
      std::vector<std::string> args = {"transfer", "-q", "--method", method, "--body", body, "--identity-beta", "0.8,-0.5",
                                       "--motion", "walk", "--seconds", seconds, "--frames", std::to_string(frames),
                                       "--threads", threads, "--out", (dir / (tag + "-" + method)).string()};
      if (method == "tstn") args = with(args, {"--model", tstn_model});
      if (method == "npt") args = with(args, {"--model", npt_model});
      const ChildCost c = run_tstn(args);
      out << "  transfer --method " << std::left << std::setw(5) << method << std::right << c.seconds << " s, "
          << 1e3 * c.seconds / frames << " ms/frame, peak RSS " << c.peak_rss_mib << " MiB" << bound_note(c) << "\n";
      report.figure(tag + "/transfer_" + method + "/seconds", c.seconds);
      report.figure(tag + "/transfer_" + method + "/peak_rss_mib", c.peak_rss_mib);
      std::error_code ec;
      fs::remove_all(dir / (tag + "-" + method), ec);
    }
    // One Table 1 column: the network on the validation triples of the 120-frame set (evaluate
    // adds pose-copy and identity-copy, which cost nothing beside it).
    // At the paper's size a triple takes minutes: two of them there.
    const std::string pairs = paper ? "2" : "6";
    const ChildCost e = run_tstn({"evaluate", "--data", data, "--methods", "tstn:" + tstn_model, "--splits", "val", "--pairs",
                                  pairs, "--threads", threads});
    out << "  evaluate, one Table 1 column (tstn on " << pairs << " validation triples of 120 frames): " << e.seconds
        << " s, peak RSS "
        << e.peak_rss_mib << " MiB" << bound_note(e) << "\n";
    report.figure(tag + "/evaluate_column/triples", std::stoi(pairs));
    report.figure(tag + "/evaluate_column/seconds", e.seconds);
    report.figure(tag + "/evaluate_column/peak_rss_mib", e.peak_rss_mib);
  }
  report.finish();
  return kSuccess;
}

}  // namespace tstn::cli
