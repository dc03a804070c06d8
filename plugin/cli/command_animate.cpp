// tstn animate: a body performing a motion (a procedural clip, a BVH or AMASS file), as a mesh sequence.
#include <nlohmann/json.hpp>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/soft_tissue.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/motion/motion_source.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description&) {
  add_body_options(options);
  add_floor_option(options);
  options.add_options()
      ("motion", po::value<std::string>()->default_value("walk"),
       "walk, run, jump, squat, wave, kick, turn (on any body), random:SEED, or a .bvh or AMASS .npz file")
      ("joint-map", po::value<std::string>(),
       "mocap: a file of 'BODY_JOINT SOURCE_JOINT' lines over the joint map guessed from names")
      ("fps", po::value<double>()->default_value(30.0), "output frame rate")
      ("seconds", po::value<double>()->default_value(2.0), "length of a procedural clip")
      ("frames", po::value<int>()->default_value(0), "keep at most this many frames (0: all)")
      ("first-frame", po::value<int>()->default_value(0), "skip the frames before this one")
      ("keep-reference-frame", "BVH: keep frame 0 when it is a reference pose held before the take (CMU's T-pose; "
       "dropped by default, with a note)")
      ("dynamics", "add soft-tissue secondary motion")
      ("dynamics-seed", po::value<std::uint64_t>()->default_value(1), "seed of the soft-tissue variation")
      ("out,o", po::value<std::string>()->required(), "output folder, frame pattern, .txt list, .npz (numpy) or .glb (glTF, animated)")
      ("json", "print what was written as JSON instead of text")
      ("frame-pattern", po::value<std::string>()->default_value("frame_%04d.ply"),
       "frame file names inside a folder or beside a list");
}

int run(const po::variables_map& vm, CommandContext& context) {
  const auto body = body_from(vm);
  const Eigen::VectorXd beta = beta_from(vm["beta"].as<std::string>());
  const double shift = floor_shift(vm, body->rest_vertices(beta));
  geometry::MotionSourceOptions options;
  options.fps = vm["fps"].as<double>();
  options.seconds = vm["seconds"].as<double>();
  options.max_frames = vm["frames"].as<int>();
  options.first_frame = vm["first-frame"].as<int>();
  options.keep_reference_frame = vm.count("keep-reference-frame") > 0;
  if (vm.count("joint-map")) options.joint_map = geometry::read_joint_map(vm["joint-map"].as<std::string>());
  const geometry::Motion motion = geometry::load_motion(vm["motion"].as<std::string>(), *body, options);
  geometry::MeshSequence seq =
      geometry::animate(*body, beta, geometry::body_poses(motion, *body, beta, options.joint_map), options.fps);
  if (vm.count("dynamics")) {
    geometry::SoftTissueOptions soft;
    soft.seed = vm["dynamics-seed"].as<std::uint64_t>();
    seq = geometry::simulate_soft_tissue(geometry::soft_tissue_model(*body, beta, soft), seq);
  }
  for (auto& frame : seq.frames) frame.col(1).array() += shift;
  geometry::SequenceWriteOptions write;
  write.frame_pattern = vm["frame-pattern"].as<std::string>();
  const std::string out = vm["out"].as<std::string>();
  geometry::write_sequence(out, seq, write);
  if (vm.count("json")) {
    const nlohmann::ordered_json j = {{"output", out},
                                      {"frames", seq.num_frames()},
                                      {"vertices", seq.num_vertices()},
                                      {"faces", seq.F.rows()},
                                      {"fps", seq.fps},
                                      {"body", vm["body"].as<std::string>()},
                                      {"decimate", vm["decimate"].as<int>()},
                                      {"motion", motion.source},
                                      {"dynamics", vm.count("dynamics") > 0}};
    context.out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return kSuccess;
  }
  context.out << "wrote " << seq.num_frames() << " frames of " << motion.source << " on the "
              << body->name() << " body to " << out << "\n";
  return kSuccess;
}

}  // namespace

Command animate_command() {
  return {"animate", "pose a body with a procedural clip or a BVH file, as a mesh sequence", describe, run,
          "[--body SPEC] [--beta ...] [--motion walk|FILE.bvh|FILE.npz] [--joint-map FILE] --out DIR"};
}

}  // namespace tstn::cli
