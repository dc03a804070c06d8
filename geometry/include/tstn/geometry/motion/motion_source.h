// Motion sources by name, as the command line and the dataset manifest give them, and posing a
// body with them:
//   walk, run, jump, squat, wave, kick, turn     procedural clips (procedural body only)
//   random, random:SEED                          a random motion (random_motion.h), any body
//   FILE.bvh                                     mocap, retargeted by joint names (any up axis and unit)
//   FILE.npz                                     AMASS, retargeted by joint names
// and what a command takes as "a motion": one of those posed on a body, or a mesh sequence.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/mesh/mesh_sequence.h"
#include "tstn/geometry/motion/joint_map.h"
#include "tstn/geometry/motion/motion.h"

namespace tstn::geometry {

struct MotionSourceOptions {
  double fps = 30.0;          // output frame rate; sources are resampled to it
  double seconds = 2.0;       // length of a procedural clip or random motion
  double speed = 1.0;         // tempo of a procedural clip
  int max_frames = 0;         // keep at most this many frames after resampling (0: all)
  int first_frame = 0;        // drop the frames before this one (after resampling)
  double bvh_unit = 0.0;      // metres per BVH unit; 0 guesses it from the leg length (retargeting
                              // itself does not depend on it)
  JointMapFile joint_map;     // replaces guessed pairs of the retargeting (joint_map.h)
  // A BVH file's frame 0 that is a reference pose held before the take (CMU's T-pose,
  // leading_reference_frame_degrees) is dropped before resampling, and a note says so, unless this
  // keeps it.
  bool keep_reference_frame = false;
};

// The motion, resampled and trimmed as the options say. A procedural clip is made on `body`'s own
// joints when it is the procedural body, and on the procedural skeleton otherwise (body_poses then
// retargets it, as it does mocap). Throws tstn::InvalidInput for an unknown source or a trim that
// leaves no frame.
Motion load_motion(const std::string& source, const BodyModel& body, const MotionSourceOptions& options = {});

// The body's poses for each frame of the motion: the motion itself when it is on the body's
// skeleton, a retargeting otherwise, with `joint_map` over the guessed joint map.
std::vector<Pose> body_poses(const Motion& motion, const BodyModel& body, const Eigen::VectorXd& beta,
                             const JointMapFile& joint_map = {});

// Poses the shaped body frame by frame.
MeshSequence animate(const BodyModel& body, const Eigen::VectorXd& beta, const std::vector<Pose>& poses,
                     double fps);

// Whether `source` is a motion to pose on a body (a clip name, a .bvh file, an AMASS .npz, or
// anything that is not an existing sequence) rather than a mesh sequence (a folder, a printf frame
// pattern, a .txt/.lst list of frames, an .npz with `vertices` and `faces`, or a .glb, which is then
// refused as written only). Patterns and lists are told apart as sequence_source_kind does.
bool is_motion_to_pose(const std::string& source);

// `source` as a mesh sequence: read as one (tstn/geometry/io/sequence_io.h), or loaded with
// load_motion and posed on `body()` with shape `beta`. `body` is called only for a motion to pose,
// so that a mesh sequence needs no body model. Throws what those throw.
MeshSequence load_motion_sequence(const std::string& source, const std::function<const BodyModel&()>& body,
                                  const Eigen::VectorXd& beta, const MotionSourceOptions& options = {});

}  // namespace tstn::geometry
