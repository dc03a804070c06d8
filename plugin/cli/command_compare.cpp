// tstn compare: the geometry regression check. Exit 0 within the tolerances, 1 beyond them, 2 on
// bad arguments or input that cannot be compared.
#include <cmath>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "tstn/evaluation/metrics/compare.h"
#include "tstn/geometry/core/error.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("a", po::value<std::string>()->required(), "a mesh, or a sequence (folder, pattern or .txt list)")
      ("b", po::value<std::string>()->required(), "the same kind of input to compare with")
      ("max-hausdorff", po::value<double>(), "tolerance on the worst frame's vertex Hausdorff distance, metres")
      ("max-rmsd", po::value<double>(), "tolerance on the worst frame's RMSD, metres")
      ("max-edge-error", po::value<double>(), "tolerance on the worst frame's mean relative edge-length error")
      ("fps", po::value<double>()->default_value(30.0), "frame rate of a sequence that states none")
      ("report", "measure only: print the figures and exit 0, checking no tolerance")
      ("json", "print one JSON object instead of the summary line");
  positional.add("a", 1).add("b", 1);
}

geometry::MeshSequence as_sequence(const LoadedInput& in) {
  if (in.sequence) return in.sequence->sequence;
  geometry::MeshSequence s;
  s.F = in.mesh->mesh.F;
  s.frames = {in.mesh->mesh.V};
  return s;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

int run(const po::variables_map& vm, CommandContext& context) {
  eval::Tolerances t;
  // A tolerance is a finite number >= 0: NaN compares false with everything and once passed all.
  auto tolerance = [&vm](const char* name, double& into) {
    if (!vm.count(name)) return;
    into = vm[name].as<double>();
    if (!std::isfinite(into) || into < 0) {
      throw po::error(std::string("--") + name + " must be a finite number of 0 or more, got " + std::to_string(into));
    }
  };
  tolerance("max-hausdorff", t.max_hausdorff);
  tolerance("max-rmsd", t.max_rmsd);
  tolerance("max-edge-error", t.max_edge_error);
  // Issue 31: with no tolerance nothing was checked, and a transfer 25 cm off the truth printed
  // "within" and exited 0.
  const bool report = vm.count("report") > 0;
  const bool checked = vm.count("max-hausdorff") || vm.count("max-rmsd") || vm.count("max-edge-error");
  if (!report && !checked) {
    throw po::error("give a tolerance to check (--max-hausdorff M, --max-rmsd M or --max-edge-error E), or --report "
                    "to print the figures without a check");
  }
  if (report && checked) throw po::error("--report checks no tolerance: leave out --max-hausdorff, --max-rmsd and --max-edge-error");
  eval::Comparison c;
  std::vector<std::string> over;
  try {
    geometry::SequenceReadOptions read;
    read.fps = vm["fps"].as<double>();
    const std::string a = vm["a"].as<std::string>(), b = vm["b"].as<std::string>();
    const geometry::MeshSequence A = as_sequence(load_input(a, read)), B = as_sequence(load_input(b, read));
    if (A.num_frames() != B.num_frames()) {
      throw InvalidInput(a + " has " + std::to_string(A.num_frames()) + " frames and " + b + " has " +
                         std::to_string(B.num_frames()), {}, "compare inputs of the same length");
    }
    c = eval::compare(A, B);
    over = eval::exceeded(c, t);
  } catch (const Error& e) {
    // Input that cannot be compared is a bad argument here, not a difference.
    context.err << "tstn compare: error: " << e.what() << "\n";
    return kBadArguments;
  }
  if (vm.count("json")) {
    nlohmann::json j{{"frames", c.frames}, {"vertices_a", c.vertices_a}, {"vertices_b", c.vertices_b},
                     {"hausdorff", c.hausdorff}, {"hausdorff_frame", c.hausdorff_frame},
                     {"rmsd", number(c.rmsd)}, {"rmsd_mean", number(c.rmsd_mean)}, {"rmsd_frame", c.rmsd_frame},
                     {"edge_error", number(c.edge_error)}, {"edge_frame", c.edge_frame},
                     {"within", over.empty()}, {"exceeded", over}};
    if (report) {
      j.erase("within");
      j.erase("exceeded");
    }
    context.out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";  // file names may not be UTF-8
  } else {
    context.out << (report ? "measured: " : over.empty() ? "within: " : "BEYOND: ") << eval::summary(c);
    for (const auto& o : over) context.out << "; " << o;
    context.out << "\n";
  }
  return over.empty() ? kSuccess : kFailure;
}

}  // namespace

Command compare_command() {
  return {"compare", "compare two meshes or sequences against tolerances (exit 0 within, 1 beyond, 2 bad input)",
          describe, run, "A B --max-hausdorff M|--max-rmsd M|--max-edge-error E|--report [--json]"};
}

}  // namespace tstn::cli
