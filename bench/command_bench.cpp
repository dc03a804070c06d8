// tstn bench: speed and memory figures, printed (never pass/fail). Medians of repeated runs.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <sstream>

#include <sys/resource.h>

#include "bench_report.h"
#include "bench_suites.h"
#include "cli.h"
#include "command.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/soft_tissue.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/dataset/dataset.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/network/model/flops.h"
#include "tstn/geometry/mesh/edges.h"
#include "tstn/network/model/losses.h"
#include "tstn/network/model/modules.h"
#include "tstn/network/model/runtime.h"
#include "tstn/network/model/tensor_convert.h"
#include "tstn/network/training/trainer.h"

#include <torch/torch.h>

#include <fstream>
#include <functional>

namespace tstn::cli {
namespace {

namespace fs = std::filesystem;
using Clock = BenchClock;



void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("suite", po::value<std::string>()->default_value("bodies"),
       "what to measure: bodies, network, evaluation, distributed, transfer, startup, fitting or python")
      ("data", po::value<std::string>()->default_value("../shared/data"),
       "the shared data folder (MakeHuman and CMU mocap); figures that need it are skipped without it")
      ("repeats", po::value<int>()->default_value(200), "timed runs for the medians (network: at most 10, 3 at width 1024)")
      ("warmup", po::value<int>()->default_value(1), "untimed runs before each configuration's timed ones")
      ("json", po::bool_switch(), "print the figures as one JSON object instead of text")
      ("threads", po::value<int>()->default_value(0), "network, transfer: intra-op threads (0: all cores)")
      ("vertices", po::value<std::string>()->default_value("2000,6890"), "network: template sizes N, comma-separated")
      ("widths", po::value<std::string>()->default_value("128,1024"), "network: decoder widths, comma-separated")
      ("twin", po::bool_switch(), "network: run the PyTorch twin (bench/pytorch_twin.py) beside each configuration")
      ("python", po::value<std::string>(), "network --twin: the Python with torch (default: python3, else /usr/bin/python3); python: the interpreter of the module (default: the one it was built for)")
      ("micro", po::bool_switch(), "network: also time Conv1d against channels-last Linear, and AdaIN's fused form")
      ("breakdown", po::bool_switch(), "network: time a training step's phases at the last size and width")
      ("frames", po::value<int>()->default_value(1000), "transfer, python: frames of the transferred sequence")
      ("sizes", po::value<std::string>()->default_value("2000,6890"), "transfer: template sizes (cpu, paper); fitting: the procedural body's sizes without the shared data");
  positional.add("suite", 1);
}

// Posing: body.posed_vertices over `repeats` frames of a motion.
Timing posing(const geometry::BodyModel& body, const std::vector<geometry::Pose>& poses, int warmup, int repeats) {
  const Eigen::VectorXd beta;
  std::size_t k = 0;
  return time_ms(warmup, repeats, [&] {
    if (body.posed_vertices(beta, poses[k++ % poses.size()]).rows() == 0) throw Error("posing returned no vertices");
  });
}

int bodies(const po::variables_map& vm, CommandContext& context) {
  Report report(context.out, "bodies", vm["json"].as<bool>());
  std::ostream& out = report.text();
  const int repeats = std::max(1, vm["repeats"].as<int>());
  const int warmup = std::max(0, vm["warmup"].as<int>());
  out << std::fixed << std::setprecision(3);
  {
    const auto body = geometry::load_body_model("procedural");
    const auto motion = geometry::load_motion("walk", *body);
    const auto poses = geometry::body_poses(motion, *body, Eigen::VectorXd());
    const Timing t = posing(*body, poses, warmup, repeats);
    out << "procedural body (" << body->num_vertices() << " vertices): posing " << describe(t, 3) << "/frame\n";
    report.figure("procedural/vertices", body->num_vertices());
    report.figure("procedural/posing", to_json(t));
  }
  const fs::path data = vm["data"].as<std::string>();
  std::error_code ec;
  if (!fs::is_directory(data / "makehuman", ec)) {
    out << "makehuman: skipped, no " << (data / "makehuman").string() << " (pass --data)\n";
    report.figure("makehuman_skipped", "no " + (data / "makehuman").string());
    report.finish();
    return kSuccess;
  }
  const std::string mh = "makehuman:" + (data / "makehuman").string();
  const fs::path bvh = data / "mocap" / "cmu" / "01_03.bvh";  // 4511 frames at 120 Hz
  const auto body = geometry::load_body_model(mh);
  geometry::MotionSourceOptions options;
  options.max_frames = 1000;
  const auto motion = geometry::load_motion(bvh.string(), *body, options);
  const auto poses = geometry::body_poses(motion, *body, Eigen::VectorXd());
  const Timing t = posing(*body, poses, warmup, repeats);
  out << "makehuman body (" << body->num_vertices() << " vertices): posing " << describe(t, 3) << "/frame (target <= 2 ms)\n";
  report.figure("makehuman/vertices", body->num_vertices());
  report.figure("makehuman/posing", to_json(t));

  // A 1000-frame sequence with dynamics, end to end: retargeting, posing, soft tissue.
  const Timing sequence = time_ms(0, 3, [&] {
    const auto p = geometry::body_poses(motion, *body, Eigen::VectorXd());
    geometry::MeshSequence seq = geometry::animate(*body, Eigen::VectorXd(), p, 30.0);
    seq = geometry::simulate_soft_tissue(geometry::soft_tissue_model(*body, Eigen::VectorXd()), seq);
    if (seq.num_frames() != static_cast<Eigen::Index>(poses.size())) throw Error("frame count changed");
  });
  out << "makehuman " << poses.size() << "-frame sequence with dynamics: " << describe(sequence) << " (target <= 10 s)\n";
  report.figure("makehuman/sequence_frames", poses.size());
  report.figure("makehuman/sequence_with_dynamics", to_json(sequence));

  // The cpu protocol's dataset, generated by `tstn generate` as a user runs it, as a child whose
  // peak memory is its own.
  const ScratchDir scratch("generate");
  const ChildCost run = run_measured({tstn_executable(), "generate", "-q", "--body", mh, "--decimate", "2000", "--motions",
                                      (data / "mocap" / "cmu").string(), "--frames", "120", "--skip", "1", "--out",
                                      (scratch / "cpu").string()});
  std::uintmax_t bytes = 0;
  if (fs::exists(scratch / "cpu", ec)) {
    for (const auto& e : fs::recursive_directory_iterator(scratch / "cpu")) {
      if (e.is_regular_file()) bytes += e.file_size();
    }
  }
  if (run.status != 0) throw Error("generating the benchmark dataset failed: " + run.output);
  const double mib = static_cast<double>(bytes) / (1024.0 * 1024.0);
  out << "generate, cpu protocol set: " << run.seconds << " s, peak RSS " << run.peak_rss_mib << " MiB"
      << (run.own_peak ? "" : " (an upper bound: apt-get install time)") << ", " << mib << " MiB on disk\n";
  report.figure("generate_cpu/seconds", run.seconds);
  report.figure("generate_cpu/peak_rss_mib", run.peak_rss_mib);
  report.figure("generate_cpu/disk_mib", mib);
  report.finish();
  return kSuccess;
}

// Random frames of N vertices with a strip of triangles as connectivity: timing needs the shapes,
// not a body. The PyTorch twin builds the same strip's edges.
geometry::Faces strip_faces(int N) {
  geometry::Faces F(N - 2, 3);
  for (int f = 0; f < N - 2; ++f) F.row(f) << f, f + 1, f + 2;
  return F;
}

std::shared_ptr<network::MemoryExamples> random_examples(int N, int T) {
  std::vector<torch::Tensor> seqs = {torch::randn({T, N, 3}) * 0.3, torch::randn({T, N, 3}) * 0.3};
  std::vector<network::MemoryExamples::Item> items = {{0, 1, 0}, {1, 0, 0}};
  return std::make_shared<network::MemoryExamples>(strip_faces(N), seqs, T, items, items);
}

// The machine's sgemm rate, measured here as the reference for the achieved rate.
double sgemm_figure(Report& report, int warmup, int threads) {
  const auto a = torch::randn({2048, 2048}), b = torch::randn({2048, 2048});
  const Timing t = time_ms(warmup, 5, [&] {
    if (torch::mm(a, b).numel() == 0) throw Error("empty product");
  });
  const double gflops = 2.0 * 2048 * 2048 * 2048 / (t.median_ms * 1e-3) / 1e9;
  report.text() << "sgemm 2048^3: " << gflops << " GFLOP/s, " << describe(t) << ", " << threads << " threads\n";
  report.figure("sgemm/gflops", gflops);
  report.figure("sgemm/time", to_json(t));
  return gflops;
}

// Pointwise layers: a 1x1 Conv1d on [B, C, N] (what tstn uses) against a Linear on [B N, C] (the
// channels-last layout), forward and backward, at the decoder's widest layer.
void pointwise_figure(Report& report, int warmup) {
  const int64_t C = 1030, N = 6890, B = 4;
  torch::nn::Conv1d conv(torch::nn::Conv1dOptions(C, C, 1));
  torch::nn::Linear linear(C, C);
  const auto xc = torch::randn({B, C, N}, torch::requires_grad());
  const auto xl = torch::randn({B * N, C}, torch::requires_grad());
  const Timing tc = time_ms(warmup, 3, [&] { conv->forward(xc).sum().backward(); });
  const Timing tl = time_ms(warmup, 3, [&] { linear->forward(xl).sum().backward(); });
  report.text() << "pointwise " << C << "x" << C << " over " << B << " x " << N << " vertices, forward+backward: Conv1d [B, C, N] "
                << describe(tc) << ", Linear on channels-last [B N, C] " << describe(tl) << " (tstn uses Conv1d)\n";
  report.figure("pointwise/conv1d", to_json(tc));
  report.figure("pointwise/linear_channels_last", to_json(tl));
}

// The SPAdaIN blocks' AdaIN + ReLU, forward and backward at the widest block ([4, 1030, 6890]):
// as tstn writes it (instance norm, multiply, add, ReLU: four full-size tensors) against a fused
// form (addcmul, then an in-place ReLU: two).
void adain_figure(Report& report, int warmup) {
  const int64_t C = 1030, N = 6890, B = 4;
  const auto x = torch::randn({B, C, N}, torch::requires_grad());
  const auto scale = torch::randn({B, C, N}, torch::requires_grad()), bias = torch::randn({B, C, N}, torch::requires_grad());
  const Timing plain = time_ms(warmup, 3, [&] {
    torch::relu(network::instance_norm(x) * scale + bias).sum().backward();
  });
  const Timing fused = time_ms(warmup, 3, [&] {
    torch::addcmul(bias, network::instance_norm(x), scale).relu_().sum().backward();
  });
  report.text() << "AdaIN + ReLU over " << B << " x " << C << " x " << N << ", forward+backward: norm * scale + bias, relu "
                << describe(plain) << "; addcmul, in-place relu " << describe(fused) << "\n";
  report.figure("adain_relu/plain", to_json(plain));
  report.figure("adain_relu/addcmul_inplace", to_json(fused));
}

network::NetworkOptions bench_options(int N, int width) {
  network::NetworkOptions o;
  o.num_vertices = N;
  o.window = 4;
  o.width = width;
  if (width < 1024) {  // the CPU protocol's smaller temporal encoder
    o.global_hidden = 256;
    o.lstm_hidden = 128;
    o.lstm_layers = 2;
  }
  return o;
}

// The Python interpreter with Debian's python3-torch: --python, else python3 on the PATH, else
// /usr/bin/python3 (a pyenv or venv python3 on the PATH may lack it). Empty when none has torch.
std::string twin_python(const po::variables_map& vm) {
  std::vector<std::string> candidates;
  if (vm.count("python")) {
    candidates.push_back(vm["python"].as<std::string>());
  } else {
    candidates = {"python3", "/usr/bin/python3"};
  }
  for (const auto& python : candidates) {
    const std::string probe = "'" + python + "' -c 'import torch' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return python;
  }
  return {};
}

// bench/pytorch_twin.py, copied beside tstn-bench by the build and installed in share/tstn.
std::string twin_script() {
  const fs::path exe = fs::path(tstn_executable()).parent_path();
  for (const fs::path& p : {exe / "pytorch_twin.py", exe.parent_path() / "share" / "tstn" / "pytorch_twin.py"}) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  throw Error("the PyTorch twin's script is not installed", {(exe / "pytorch_twin.py").string()},
              "rebuild or reinstall tstn (the build copies bench/pytorch_twin.py beside tstn-bench)");
}

struct Twin {
  std::string python, script;
};

nlohmann::json run_twin(const Twin& twin, const network::NetworkOptions& o, int threads, int warmup, int repeats) {
  const std::vector<std::string> argv = {
      "/usr/bin/env", twin.python, twin.script, "--vertices", std::to_string(o.num_vertices), "--width",
      std::to_string(o.width), "--window", std::to_string(o.window), "--global-hidden", std::to_string(o.global_hidden),
      "--lstm-hidden", std::to_string(o.lstm_hidden), "--lstm-layers", std::to_string(o.lstm_layers), "--threads",
      std::to_string(threads), "--warmup", std::to_string(warmup), "--repeats", std::to_string(repeats)};
  const ChildCost run = run_measured(argv);
  if (run.status != 0) throw Error("the PyTorch twin failed:\n" + run.output, {twin.script});
  // Its figures are the last line it printed.
  std::string last = run.output;
  while (!last.empty() && last.back() == '\n') last.pop_back();
  last = last.substr(last.rfind('\n') == std::string::npos ? 0 : last.rfind('\n') + 1);
  nlohmann::json j = nlohmann::json::parse(last, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.contains("inference") || !j.contains("step")) {
    throw Error("the PyTorch twin's output is not its JSON figures:\n" + run.output, {twin.script});
  }
  return j;  // its peak_rss_mib is its own VmHWM (wait4's figure counts the pages a fork copied from this bench)
}

Timing twin_timing(const nlohmann::json& j) {
  Timing t;
  t.median_ms = j.at("median_ms").get<double>();
  t.min_ms = j.at("min_ms").get<double>();
  t.max_ms = j.at("max_ms").get<double>();
  t.count = j.at("count").get<int>();
  return t;
}

// Inference and training of the network at N vertices and a decoder width, and the twin beside.
void network_figure(Report& report, int N, int width, int warmup, int repeats, int threads, const Twin* twin) {
  const network::NetworkOptions o = bench_options(N, width);
  const auto data = random_examples(N, o.window);
  network::TrainOptions train;
  train.validation_examples = 0;
  network::Trainer trainer(o, train, data);
  const double flops = network::generator_forward_flops(o);
  const int reps = width >= 1024 ? std::min(repeats, 3) : std::min(repeats, 10);
  const auto pose = torch::randn({1, o.window, N, 3}) * 0.3, identity = torch::randn({1, N, 3}) * 0.3;
  trainer.generator()->eval();
  const Timing infer = time_ms(warmup, reps, [&] {
    torch::NoGradGuard no_grad;
    if (trainer.generator()->forward(pose, identity).numel() == 0) throw Error("empty output");
  });
  // Long sequences are inferred several windows a batch (network::InferenceOptions).
  const int64_t batched = 8;
  const auto poses = pose.expand({batched, o.window, N, 3}).contiguous(), identities = identity.expand({batched, N, 3}).contiguous();
  const Timing infer_batched = time_ms(warmup, std::max(1, reps / 2), [&] {
    torch::NoGradGuard no_grad;
    if (trainer.generator()->forward(poses, identities).numel() == 0) throw Error("empty output");
  });
  const double batched_ms = infer_batched.median_ms / batched;
  const Timing step = time_ms(warmup, reps, [&] { trainer.step(); });
  // A step is one G forward (which D's update reuses), G's backward (about 2 forwards), and D's
  // forwards and backward, plus the losses.
  const double step_flops = 3.0 * flops + 3.0 * network::discriminator_forward_flops(o, 2 * o.window);
  const double infer_rate = flops / (infer.median_ms * 1e-3) / 1e9, step_rate = step_flops / (step.median_ms * 1e-3) / 1e9;
  const std::int64_t parameters = network::count_parameters(*trainer.generator());
  const std::string key = "network/N" + std::to_string(N) + "_width" + std::to_string(width);
  std::ostream& out = report.text();
  out << "N " << N << ", T 4, width " << width << " (" << parameters << " generator parameters, " << flops / 1e9
      << " GFLOP a window):\n"
      << "  inference, a window: " << describe(infer) << ", " << infer_rate << " GFLOP/s\n"
      << "  inference, " << batched << " windows a batch: " << batched_ms << " ms a window (" << describe(infer_batched)
      << " a batch)\n"
      << "  training, a step:    " << describe(step) << ", " << step_rate << " GFLOP/s\n"
      << "  peak RSS so far " << own_memory_mib("VmHWM") << " MiB\n";
  report.figure(key + "/generator_parameters", parameters);
  report.figure(key + "/forward_gflop", flops / 1e9);
  report.figure(key + "/inference", to_json(infer));
  report.figure(key + "/inference_gflops", infer_rate);
  report.figure(key + "/inference_batch8", to_json(infer_batched));
  report.figure(key + "/inference_batch8_ms_per_window", batched_ms);
  report.figure(key + "/step", to_json(step));
  report.figure(key + "/step_gflops", step_rate);
  report.figure(key + "/peak_rss_mib_so_far", own_memory_mib("VmHWM"));
  if (!twin) return;
  const nlohmann::json j = run_twin(*twin, o, threads, warmup, reps);
  const Timing ti = twin_timing(j.at("inference")), ts = twin_timing(j.at("step"));
  const auto twin_parameters = j.value("generator_parameters", std::int64_t{-1});
  out << "  PyTorch twin (torch " << j.value("torch", "?") << ", " << j.value("threads", 0) << " threads, peak RSS "
      << j.value("peak_rss_mib", 0.0) << " MiB):\n"
      << "  inference, a window: " << describe(ti) << "\n"
      << "  training, a step:    " << describe(ts) << "\n"
      << "  tstn against the twin, this run: inference " << std::setprecision(2) << ti.median_ms / infer.median_ms
      << "x, training " << ts.median_ms / step.median_ms << "x faster" << std::setprecision(1)
      << (twin_parameters == parameters ? "" : "; PARAMETER COUNTS DIFFER (" + std::to_string(twin_parameters) + "): not the same architecture")
      << "\n";
  report.figure(key + "/twin", j);
  report.figure(key + "/twin_inference_ratio", ti.median_ms / infer.median_ms);
  report.figure(key + "/twin_step_ratio", ts.median_ms / step.median_ms);
  report.figure(key + "/twin_same_parameters", twin_parameters == parameters);
}

// Where a training step spends its time, by phase, at one configuration: the trainer's step taken
// apart (G's forward, which D's update reuses; D's step; G's losses; G's backward; G's Adam), with
// the kernel time (page faults of fresh allocations, mostly) and the minor page faults of each.
void step_breakdown(Report& report, int N, int width, int warmup, int repeats) {
  const network::NetworkOptions o = bench_options(N, width);
  torch::manual_seed(1);
  network::Generator g(o);
  network::Discriminator d(o);
  torch::optim::Adam g_opt(g->parameters(), torch::optim::AdamOptions(1e-3));
  torch::optim::Adam d_opt(d->parameters(), torch::optim::AdamOptions(1e-3));
  const auto edges = network::to_tensor(geometry::edges(strip_faces(N)), torch::Device(torch::kCPU));
  const int64_t T = o.window;
  const auto pose = torch::randn({1, T, N, 3}) * 0.3, identity = torch::randn({1, N, 3}) * 0.3;
  const auto target = torch::randn({1, T, N, 3}) * 0.3;
  const char* names[] = {"g_forward", "d_step", "g_losses", "g_backward", "g_adam"};
  constexpr int kPhases = 5;
  std::vector<std::vector<double>> ms(kPhases), sys_ms(kPhases), faults(kPhases);
  auto usage = [] {
    struct rusage u {};
    getrusage(RUSAGE_SELF, &u);
    return u;
  };
  for (int k = 0; k < warmup + std::max(1, std::min(repeats, 3)); ++k) {
    torch::Tensor pred, total;
    const std::function<void()> phases[kPhases] = {
        [&] {
          g_opt.zero_grad();
          pred = g->forward(pose, identity);
        },
        [&] {
          d_opt.zero_grad();
          network::discriminator_loss(d->forward(target.reshape({T, N, 3})), d->forward(pred.detach().reshape({T, N, 3})))
              .backward();
          d_opt.step();
        },
        [&] {
          total = network::reconstruction_loss(pred, target) + network::intrinsic_loss(pred, identity, edges) +
                  network::extrinsic_loss(pred, target, 2048, nullptr) +
                  network::generator_adversarial_loss(d->forward(pred.reshape({T, N, 3})));
        },
        [&] { total.backward(); },
        [&] { g_opt.step(); }};
    for (int p = 0; p < kPhases; ++p) {
      const auto u0 = usage();
      const auto s = Clock::now();
      phases[p]();
      const double t = 1e3 * seconds_since(s);
      const auto u1 = usage();
      if (k < warmup) continue;
      ms[p].push_back(t);
      sys_ms[p].push_back(1e3 * (static_cast<double>(u1.ru_stime.tv_sec - u0.ru_stime.tv_sec) +
                                 1e-6 * static_cast<double>(u1.ru_stime.tv_usec - u0.ru_stime.tv_usec)));
      faults[p].push_back(static_cast<double>(u1.ru_minflt - u0.ru_minflt));
    }
  }
  std::ostream& out = report.text();
  out << "step breakdown, N " << N << ", width " << width << ":\n";
  double whole = 0;
  for (int p = 0; p < kPhases; ++p) whole += median(ms[p]);
  for (int p = 0; p < kPhases; ++p) {
    const Timing t = summarize_ms(ms[p], warmup);
    out << "  " << std::left << std::setw(11) << names[p] << std::right << describe(t) << ", " << 100.0 * t.median_ms / whole
        << "% of the step; kernel time " << median(sys_ms[p]) << " ms, " << median(faults[p]) << " minor page faults\n";
    const std::string key = std::string("breakdown/") + names[p];
    report.figure(key + "/time", to_json(t));
    report.figure(key + "/kernel_ms", median(sys_ms[p]));
    report.figure(key + "/minor_faults", median(faults[p]));
  }
}

int network_suite(const po::variables_map& vm, CommandContext& context) {
  const int threads = network::configure_cpu_runtime(vm["threads"].as<int>());
  const int repeats = std::max(1, std::min(vm["repeats"].as<int>(), 50));
  const int warmup = std::max(0, vm["warmup"].as<int>());
  const std::vector<int> sizes = int_list(vm["vertices"].as<std::string>(), "vertices", 4);
  const std::vector<int> widths = int_list(vm["widths"].as<std::string>(), "widths", 4);
  Report report(context.out, "network", vm["json"].as<bool>(), threads);
  std::ostream& out = report.text();
  out << std::fixed << std::setprecision(1);
  std::optional<Twin> twin;
  if (vm["twin"].as<bool>()) {
    const std::string python = twin_python(vm);
    if (python.empty()) {
      out << "PyTorch twin: skipped, no python3 with torch (install Debian's: apt-get install python3-torch)\n";
      report.figure("twin_skipped", "no python3 with torch; apt-get install python3-torch");
    } else {
      twin = Twin{python, twin_script()};
    }
  }
  sgemm_figure(report, warmup, threads);
  if (vm["micro"].as<bool>()) {
    pointwise_figure(report, warmup);
    adain_figure(report, warmup);
  }
  for (int N : sizes) {
    for (int width : widths) network_figure(report, N, width, warmup, repeats, threads, twin ? &*twin : nullptr);
  }
  if (vm["breakdown"].as<bool>()) step_breakdown(report, sizes.back(), widths.back(), warmup, repeats);
  report.finish();
  return kSuccess;
}

// The Python module's figures: bench/bench_python.py, found beside tstn-bench as the twin is, with
// the module of this build (build/python) or of this installation on its path.
int python_suite(const po::variables_map& vm, CommandContext& context) {
  const fs::path exe = fs::path(tstn_executable()).parent_path();
  fs::path script;
  for (const fs::path& p : {exe / "bench_python.py", exe.parent_path() / "share" / "tstn" / "bench_python.py"}) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) script = p;
  }
  if (script.empty()) {
    throw Error("the Python benchmark's script is not installed", {(exe / "bench_python.py").string()},
                "rebuild or reinstall tstn (the build copies bench/bench_python.py beside tstn-bench)");
  }
  const fs::path module_path = exe.parent_path() / "python";
  const fs::path installed = exe.parent_path() / TSTN_PYTHON_INSTALL_DIR;
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = module_path.string() + ":" + installed.string() + (old ? std::string(":") + old : "");
  const std::string python = vm.count("python") ? vm["python"].as<std::string>() : TSTN_PYTHON_EXECUTABLE;
  const std::vector<std::string> argv = {"/usr/bin/env", "PYTHONPATH=" + path, python, script.string(), "--tstn",
                                         (exe / "tstn").string(), "--frames", std::to_string(vm["frames"].as<int>()),
                                         "--repeats", std::to_string(std::min(vm["repeats"].as<int>(), 21)),
                                         "--threads", std::to_string(vm["threads"].as<int>()), "--data",
                                         vm["data"].as<std::string>()};
  const ChildCost run = run_measured(argv);
  if (run.status != 0) throw Error("the Python benchmark failed:\n" + run.output, {script.string()});
  std::string text = run.output;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  // Its figures are the last line it printed, the report for people the lines before.
  const std::size_t last = text.rfind('\n');
  const nlohmann::json figures = nlohmann::json::parse(text.substr(last == std::string::npos ? 0 : last + 1), nullptr, false);
  if (figures.is_discarded() || !figures.is_object()) {
    throw Error("the Python benchmark's output is not its JSON figures:\n" + run.output, {script.string()});
  }
  Report report(context.out, "python", vm["json"].as<bool>(), vm["threads"].as<int>());
  report.text() << text.substr(0, last == std::string::npos ? 0 : last) << "\n";
  for (const auto& [key, value] : figures.items()) report.figure(key, value);
  report.finish();
  return kSuccess;
}

int run(const po::variables_map& vm, CommandContext& context) {
  const std::string suite = vm["suite"].as<std::string>();
  if (suite == "bodies") return bodies(vm, context);
  if (suite == "network") return network_suite(vm, context);
  if (suite == "evaluation") return evaluation_suite(vm, context);
  if (suite == "distributed") return distributed_suite(vm, context);
  if (suite == "transfer") return transfer_suite(vm, context);
  if (suite == "startup") return startup_suite(vm, context);
  if (suite == "fitting") return fitting_suite(vm, context);
  if (suite == "python") return python_suite(vm, context);
  throw po::invalid_option_value("suite " + suite + " (known: bodies, network, evaluation, distributed, transfer, startup, fitting, python)");
}

}  // namespace

Command bench_command() {
  return {"bench", "print speed and memory figures (medians)", describe, run, "[bodies|network|evaluation|distributed|transfer|startup|fitting|python] [--data DIR] [--json]"};
}

}  // namespace tstn::cli
