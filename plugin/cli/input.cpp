#include "input.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <regex>
#include <sstream>

#include "tstn/geometry/bodies/load_body_model.h"
#include "progress.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/motion/random_motion.h"

namespace tstn::cli {

LoadedInput load_input(const std::string& source, const geometry::SequenceReadOptions& options) {
  LoadedInput in;
  in.source = source;
  if (geometry::is_sequence_source(source)) {
    in.sequence = geometry::read_sequence_file(source, options);
  } else {
    in.mesh = geometry::read_mesh_file(source, options.mesh);
  }
  return in;
}

void add_body_options(boost::program_options::options_description& options) {
  namespace po = boost::program_options;
  options.add_options()
      ("body", po::value<std::string>()->default_value(kDefaultBody),
       "procedural[:VERTICES], makehuman:FOLDER or smpl:FILE.npz")
      ("decimate", po::value<int>()->default_value(0),
       "decimate the body's template to this many vertices, with exact correspondence (0: no)")
      ("beta", po::value<std::string>()->default_value(""),
       "comma-separated shape parameters (missing ones are 0, the mean shape)");
}

geometry::BodyModel::Ptr body_from(const boost::program_options::variables_map& vm) {
  return geometry::load_body_model(vm["body"].as<std::string>(), vm["decimate"].as<int>());
}

void add_floor_option(boost::program_options::options_description& options) {
  namespace po = boost::program_options;
  options.add_options()
      ("floor", po::value<std::string>()->default_value("model"),
       "model: the body model's own frame (procedural: on y = 0; MakeHuman, SMPL: about the origin); zero: the "
       "shaped rest's lowest point on y = 0");
}

double floor_shift(const boost::program_options::variables_map& vm, const geometry::Vertices& rest) {
  if (vm["floor"].as<std::string>() == "model") return 0.0;  // validate_options allows model and zero
  return rest.rows() > 0 ? -rest.col(1).minCoeff() : 0.0;
}

void add_fit_options(boost::program_options::options_description& options) {
  namespace po = boost::program_options;
  options.add_options()
      ("scan-scale", po::value<double>()->default_value(1.0), "multiplies the scan's coordinates (0.001: a scan in millimetres)")
      ("up", po::value<std::string>()->default_value("auto"), "the scan's up direction: auto, x, y, z, -x, -y, -z or X,Y,Z")
      ("no-refine", "stop after the body-model fit (no non-rigid ICP)")
      ("partial-scan", "the scan shows part of the body (one side, a torso): the body off the scan does not make "
       "the fit poor");
}

Eigen::Vector3d up_from(const std::string& text) {
  if (text == "auto") return Eigen::Vector3d::Zero();
  static const std::regex axis("(-?)([xyz])");
  std::smatch m;
  if (std::regex_match(text, m, axis)) {
    Eigen::Vector3d up = Eigen::Vector3d::Unit(m[2].str()[0] - 'x');
    return m[1].length() ? Eigen::Vector3d(-up) : up;
  }
  Eigen::Vector3d up;
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  std::string rest;
  if (in >> up.x() >> c1 >> up.y() >> c2 >> up.z() && c1 == ',' && c2 == ',' && !(in >> rest) && up.allFinite() && up.norm() > 0) {
    return up.normalized();
  }
  throw boost::program_options::error("--up " + text + ": takes auto, x, y, z, -x, -y, -z or three numbers X,Y,Z not all 0");
}

geometry::ScanReadOptions scan_read_options_from(const boost::program_options::variables_map& vm) {
  geometry::ScanReadOptions o;
  o.scale = vm["scan-scale"].as<double>();
  return o;
}

geometry::FitTemplateOptions fit_options_from(const boost::program_options::variables_map& vm) {
  geometry::FitTemplateOptions o;
  o.alignment.up = up_from(vm["up"].as<std::string>());
  o.refine = !vm.count("no-refine");
  if (vm.count("partial-scan")) o.report.poor_template_mean = std::numeric_limits<double>::infinity();
  return o;
}

geometry::FitTemplateResult fit_with_progress(const geometry::BodyModel& body, const geometry::Scan& scan,
                                              const boost::program_options::variables_map& vm, std::ostream& err) {
  geometry::FitTemplateOptions options = fit_options_from(vm);
  Progress progress(err, "fit", Progress::stderr_is_terminal(), log::level() > log::Level::kInfo);
  options.progress = [&progress](int done, int total, const std::string& stage) {
    progress.update(static_cast<std::size_t>(done), static_cast<std::size_t>(total), stage);
  };
  return geometry::fit_template(body, scan, options);  // the bar's line ends as `progress` goes
}

Eigen::VectorXd beta_from(const std::string& text) {
  return text.empty() ? Eigen::VectorXd() : geometry::parse_beta(text);
}

namespace {

namespace po = boost::program_options;

template <typename T>
const T* value_of(const po::variables_map& vm, const char* name) {
  const auto it = vm.find(name);
  if (it == vm.end() || it->second.empty()) return nullptr;
  return boost::any_cast<T>(&it->second.value());
}

[[noreturn]] void refuse(const char* name, const std::string& value, const std::string& takes) {
  throw po::error("--" + std::string(name) + " " + value + ": " + takes);
}

}  // namespace

std::vector<int> subjects_from(const po::variables_map& vm, const char* name) {
  std::vector<int> subjects;
  if (!vm.count(name)) return subjects;
  std::istringstream list(vm[name].as<std::string>());
  for (std::string s; std::getline(list, s, ',');) {
    try {
      std::size_t used = 0;
      subjects.push_back(std::stoi(s, &used));
      if (used != s.size() || subjects.back() < 0) throw std::invalid_argument(s);
    } catch (const std::exception&) {
      throw po::invalid_option_value("--" + std::string(name) + " " + s + " (write subject numbers, e.g. 6,131)");
    }
  }
  return subjects;
}

void require_distinct_files(const po::variables_map& vm, const std::vector<const char*>& inputs,
                            const std::vector<const char*>& outputs) {
  namespace fs = std::filesystem;
  // A frame pattern (frames/%04d.ply) stands for its folder, so that it meets the folder, or
  // another pattern, of the same frames.
  auto place = [](const std::string& path) {
    return path.find('%') != std::string::npos ? fs::path(path).parent_path().string() : path;
  };
  auto same = [&place](const std::string& a_in, const std::string& b_in) {
    const std::string a = place(a_in), b = place(b_in);
    std::error_code ec1, ec2;
    if (fs::exists(a, ec1) && fs::exists(b, ec2)) return fs::equivalent(a, b, ec1);
    return fs::weakly_canonical(a.empty() ? "." : a, ec1) == fs::weakly_canonical(b.empty() ? "." : b, ec2);
  };
  std::vector<std::pair<const char*, std::string>> seen;
  // Only inputs on disk can be overwritten (a clip name such as "walk" is not a file).
  for (const char* name : inputs) {
    std::error_code ec;
    if (vm.count(name) && !vm[name].defaulted() && fs::exists(place(vm[name].as<std::string>()), ec)) {
      seen.emplace_back(name, vm[name].as<std::string>());
    }
  }
  for (const char* name : outputs) {
    if (!vm.count(name)) continue;
    const std::string path = vm[name].as<std::string>();
    for (const auto& [other, other_path] : seen) {
      if (same(path, other_path)) {
        throw po::error("--" + std::string(name) + " and --" + other + " name the same file (" + path +
                        "); give every output its own file, apart from the inputs");
      }
    }
    seen.emplace_back(name, path);
  }
}

void validate_options(const po::variables_map& vm) {
  constexpr int kMaxThreads = 1024;
  if (const std::string* up = value_of<std::string>(vm, "up")) up_from(*up);
  // Finite numbers, above 0 or (allow_zero) at least 0.
  struct Bound {
    const char* name;
    bool allow_zero;
  };
  for (const Bound& b : {Bound{"fps", false}, Bound{"seconds", false}, Bound{"speed", false},
                         Bound{"scan-scale", false}, Bound{"smooth", true}, Bound{"max-value", false},
                         Bound{"heat-max", true}}) {
    const double* v = value_of<double>(vm, b.name);
    if (v && !(std::isfinite(*v) && (*v > 0 || (b.allow_zero && *v == 0)))) {
      std::ostringstream text;
      text << *v;
      refuse(b.name, text.str(), b.allow_zero ? "takes 0 or more" : "takes a positive number");
    }
  }
  // Issue 29, defect 21: --yaw nan drew a blank image, and exited 0.
  for (const char* name : {"yaw", "pitch"}) {
    if (const double* v = value_of<double>(vm, name); v && !std::isfinite(*v)) {
      std::ostringstream text;
      text << *v;
      refuse(name, text.str(), "takes a finite number of degrees");
    }
  }
  for (const char* name : {"threads", "decimate", "frames", "first-frame", "stride", "performers"}) {
    if (const int* v = value_of<int>(vm, name); v && *v < 0) refuse(name, std::to_string(*v), "takes 0 or more");
  }
  // Issue 29, defect 11: --threads 100000 hung at 468 MB, and 2147483647 ran libgomp out of memory.
  if (const int* v = value_of<int>(vm, "threads"); v && *v > kMaxThreads) {
    refuse("threads", std::to_string(*v), "takes at most " + std::to_string(kMaxThreads) + " (0: all cores)");
  }
  for (const char* name : {"width", "height"}) {
    if (const int* v = value_of<int>(vm, name); v && *v < 1) refuse(name, std::to_string(*v), "takes 1 or more");
  }
  if (const std::string* floor = value_of<std::string>(vm, "floor"); floor && *floor != "model" && *floor != "zero") {
    refuse("floor", *floor, "takes model or zero");
  }
  if (const std::string* device = value_of<std::string>(vm, "device")) {
    static const std::regex form("cpu|auto|cuda(:[0-9]{1,3})?");
    if (!std::regex_match(*device, form)) refuse("device", *device, "takes cpu, cuda, cuda:N or auto");
  }
  if (const std::string* body = value_of<std::string>(vm, "body")) {
    try {
      geometry::check_body_spec(*body);
    } catch (const Error& e) {
      refuse("body", *body, e.reason() + "; " + e.hint());
    }
  }
  // Issue 29, defect 29: random:abc and random:-1 failed (exit 1) after seconds of work.
  if (const std::string* motion = value_of<std::string>(vm, "motion")) {
    try {
      geometry::random_motion_seed(*motion);
    } catch (const Error& e) {
      refuse("motion", *motion, e.reason());
    }
  }
  for (const char* name : {"beta", "source-beta", "identity-beta"}) {
    if (const std::string* beta = value_of<std::string>(vm, name)) {
      try {
        beta_from(*beta);
      } catch (const Error& e) {
        refuse(name, *beta, e.reason());
      }
    }
  }
}

}  // namespace tstn::cli
