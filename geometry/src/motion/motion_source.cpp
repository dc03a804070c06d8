#include "tstn/geometry/motion/motion_source.h"

#include <algorithm>
#include <filesystem>

#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/motion/amass.h"
#include "tstn/geometry/motion/biovision.h"
#include "tstn/geometry/motion/procedural_clips.h"
#include "tstn/geometry/motion/random_motion.h"
#include "tstn/geometry/motion/retarget.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::geometry {

namespace {

// The samples a trim keeps at most: the first frame plus the frames after it (0: all).
long sample_limit(const MotionSourceOptions& options) {
  return options.max_frames > 0 ? static_cast<long>(options.first_frame) + options.max_frames : 0;
}

// A generated motion's frame k depends on k / fps alone: make no more of it than the trim keeps.
ClipOptions clip_options(const MotionSourceOptions& options) {
  ClipOptions clip;
  clip.seconds = options.seconds;
  if (options.max_frames > 0) {
    clip.seconds = std::min(clip.seconds, (options.first_frame + options.max_frames + 1) / options.fps);
  }
  clip.fps = options.fps;
  clip.speed = options.speed;
  return clip;
}

}  // namespace

Motion load_motion(const std::string& source, const BodyModel& body, const MotionSourceOptions& options) {
  Motion m;
  const auto& clips = procedural_clip_names();
  if (std::find(clips.begin(), clips.end(), source) != clips.end()) {
    // On the procedural skeleton as authored (the procedural body's joints at beta = 0): body_poses
    // passes it to the procedural body unchanged and retargets it onto any other, as it does mocap.
    m = procedural_clip(source, procedural_skeleton(), procedural_rest_joints(), clip_options(options));
  } else if (const auto seed = random_motion_seed(source)) {
    m = random_motion(*seed, clip_options(options));
  } else {
    const std::string ext = internal::lower_extension(source);
    if (ext == ".npz") {
      AmassReadOptions amass;
      // A SMPL-family body is the skeleton the motion was captured on.
      if (body.name() == "smpl") amass.body = &body;
      // The samples the trim keeps span (limit - 1) / fps seconds: read one frame interval more.
      if (const long limit = sample_limit(options); limit > 0) amass.max_seconds = static_cast<double>(limit + 1) / options.fps;
      m = resample(read_amass(source, amass), options.fps, sample_limit(options));
    } else if (ext != ".bvh") {
      std::string known;
      for (const auto& c : clips) known += c + ", ";
      throw InvalidInput("unknown motion source '" + source + "'", {},
                         "use a procedural clip (" + known + "random:SEED), a .bvh file or an AMASS .npz");
    } else {
      Motion raw = read_biovision(source);
      if (const double degrees = leading_reference_frame_degrees(raw); degrees > 0 && !options.keep_reference_frame) {
        raw.frames.erase(raw.frames.begin());
        log::info(source, ": dropped frame 0, a reference pose held before the take (a joint turns ",
                  static_cast<int>(std::lround(degrees)), " degrees from it to frame 1); --keep-reference-frame keeps it");
      }
      const double unit = options.bvh_unit > 0 ? options.bvh_unit : detect_metres_per_unit(raw);
      m = resample(scale_motion(std::move(raw), unit), options.fps, sample_limit(options));
    }
  }
  if (options.first_frame < 0 || options.first_frame >= m.num_frames()) {
    throw InvalidInput("the motion has " + std::to_string(m.num_frames()) + " frames at " +
                       std::to_string(options.fps) + " fps; the first frame " +
                       std::to_string(options.first_frame) + " leaves none", {source});
  }
  m.frames.erase(m.frames.begin(), m.frames.begin() + options.first_frame);
  if (options.max_frames > 0 && m.num_frames() > options.max_frames) m.frames.resize(static_cast<std::size_t>(options.max_frames));
  return m;
}

std::vector<Pose> body_poses(const Motion& motion, const BodyModel& body, const Eigen::VectorXd& beta,
                             const JointMapFile& joint_map) {
  if (motion.skeleton.names == body.skeleton().names && motion.skeleton.parents == body.skeleton().parents) {
    return motion.frames;
  }
  RetargetOptions options;
  options.body_name = body.name();
  options.joint_map = joint_map.map;
  options.joint_map_lines = joint_map.lines;
  return retarget(motion, body.skeleton(), body.joints(beta), options);
}

MeshSequence animate(const BodyModel& body, const Eigen::VectorXd& beta, const std::vector<Pose>& poses,
                     double fps) {
  MeshSequence seq;
  seq.F = body.faces();
  seq.fps = fps;
  seq.frames.reserve(poses.size());
  // Through the model's own posing, so that pose blend shapes and decimation maps apply.
  for (const Pose& pose : poses) seq.frames.push_back(body.posed_vertices(beta, pose));
  return seq;
}

bool is_motion_to_pose(const std::string& source) {
  switch (sequence_source_kind(source)) {
    case SequenceSourceKind::kPattern:
    case SequenceSourceKind::kList:
    case SequenceSourceKind::kGlb: return false;
    // An .npz is an AMASS motion, unless it holds a mesh sequence's `vertices` and `faces`.
    case SequenceSourceKind::kNpz: return !is_npz_mesh_sequence(source);
    case SequenceSourceKind::kFolder: break;
  }
  return internal::lower_extension(source) == ".bvh" || !is_sequence_source(source) || !std::filesystem::exists(source);
}

MeshSequence load_motion_sequence(const std::string& source, const std::function<const BodyModel&()>& body,
                                  const Eigen::VectorXd& beta, const MotionSourceOptions& options) {
  if (!is_motion_to_pose(source)) return read_sequence(source);
  const BodyModel& b = body();
  const Motion motion = load_motion(source, b, options);
  return animate(b, beta, body_poses(motion, b, beta, options.joint_map), options.fps);
}

}  // namespace tstn::geometry
