// tstn generate: a dataset of identities x motions for training and evaluation.
#include <sys/resource.h>

#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "progress.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/dataset/dataset.h"
#include "tstn/geometry/dataset/dataset_reader.h"

namespace tstn::cli {
namespace {

// This process's peak resident set, MiB.
double peak_rss_mib() {
  struct rusage usage {};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void describe(po::options_description& options, po::positional_options_description&) {
  options.add_options()
      ("out,o", po::value<std::string>()->required(), "dataset folder to create")
      ("body", po::value<std::string>()->default_value(kDefaultBody),
       "procedural[:VERTICES], makehuman:FOLDER or smpl:FILE.npz")
      ("decimate", po::value<int>()->default_value(0), "decimate the template to this many vertices (0: no)")
      ("identities", po::value<std::string>()->default_value("18+9"), "training+validation identities")
      ("motions", po::value<std::vector<std::string>>()->multitoken(),
       "procedural clip names, random:SEED, .bvh or AMASS .npz files, or folders of .bvh files "
       "(default: the seven procedural clips)")
      ("frames", po::value<int>()->default_value(60), "frames kept of each motion (0: whole mocap files)")
      ("validation-subjects", po::value<std::string>(),
       "mocap named SUBJECT_TRIAL.bvh: comma-separated subjects whose files are validation motions "
       "(default: every third file)")
      ("performers", po::value<int>()->default_value(0),
       "identities performing each motion, taken in turn (0: every identity of its split)")
      ("fps", po::value<double>()->default_value(30.0), "frame rate")
      ("skip", po::value<double>()->default_value(0.0), "mocap: seconds skipped at the start of each file")
      ("keep-reference-frame", "BVH: keep frame 0 when it is a reference pose held before the take (CMU's T-pose; "
       "dropped by default, with a note)")
      ("no-dynamics", "leave out the soft-tissue secondary motion")
      ("seed", po::value<std::uint64_t>()->default_value(1), "seed of the identities and dynamics")
      ("manifest", po::value<std::string>(), "regenerate from this manifest.json (other options are ignored)")
      ("force", "replace an existing dataset folder (once the new one is complete)")
      ("json", "print what was written as JSON instead of text");
}

int run(const po::variables_map& vm, CommandContext& context) {
  geometry::DatasetSpec spec;
  if (vm.count("manifest")) {
    spec = geometry::read_dataset_spec(vm["manifest"].as<std::string>());
  } else {
    geometry::DatasetPlanOptions plan;
    plan.body = vm["body"].as<std::string>();
    plan.decimate = vm["decimate"].as<int>();
    const std::string ids = vm["identities"].as<std::string>();
    const std::size_t plus = ids.find('+');
    try {
      plan.train_identities = std::stoi(ids.substr(0, plus));
      plan.validation_identities = plus == std::string::npos ? 0 : std::stoi(ids.substr(plus + 1));
    } catch (const std::exception&) {
      throw po::invalid_option_value("--identities " + ids + " (write TRAIN+VALIDATION, e.g. 18+9)");
    }
    if (vm.count("motions")) plan.motions = vm["motions"].as<std::vector<std::string>>();
    plan.frames_per_motion = vm["frames"].as<int>();
    plan.fps = vm["fps"].as<double>();
    plan.skip_seconds = vm["skip"].as<double>();
    plan.keep_reference_frame = vm.count("keep-reference-frame") > 0;
    plan.performers_per_motion = vm["performers"].as<int>();
    plan.validation_subjects = subjects_from(vm, "validation-subjects");
    plan.dynamics = !vm.count("no-dynamics");
    plan.seed = vm["seed"].as<std::uint64_t>();
    spec = geometry::plan_dataset(plan);
  }
  const std::string out = vm["out"].as<std::string>();
  Progress progress(context.err, "generate", Progress::stderr_is_terminal(), log::level() > log::Level::kInfo);
  geometry::generate_dataset(spec, out, [&progress](const geometry::DatasetProgress& p) {
    progress.update(p.done, p.total, p.current);
  }, vm.count("force") > 0);
  progress.finish();
  const geometry::DatasetReader reader(out);
  std::size_t train = reader.identities(geometry::Split::kTrain).size();
  std::size_t val = reader.identities(geometry::Split::kValidation).size();
  if (vm.count("json")) {
    const nlohmann::ordered_json j = {{"output", out},
                                      {"identities", {{"total", reader.num_identities()}, {"training", train}, {"validation", val}}},
                                      {"motions", reader.num_motions()},
                                      {"vertices", reader.num_vertices()},
                                      {"peak_rss_mib", peak_rss_mib()}};
    context.out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return kSuccess;
  }
  context.out << "wrote " << out << ": " << reader.num_identities() << " identities (" << train << " training, "
              << val << " validation), " << reader.num_motions() << " motions, " << reader.num_vertices()
              << " vertices, peak RSS " << peak_rss_mib() << " MiB\n";
  return kSuccess;
}

}  // namespace

Command generate_command() {
  return {"generate", "build a dataset of identities x motions", describe, run,
          "--out DIR [--body SPEC] [--identities 18+9] [--motions ...] [--frames N]"};
}

}  // namespace tstn::cli
