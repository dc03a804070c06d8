// Retargeting: maps a motion on one skeleton (CMU mocap, AMASS) onto a body model's skeleton by
// joint names (docs/design.md, Motion). Each mapped body joint takes the global rotation of its source
// joint, corrected once for the difference between the two rest poses (bone directions, and a full
// frame at the root); unmapped body joints follow their parent. The root translation is scaled by
// the ratio of the two skeletons' hip heights, and heights are measured from each one's floor (the
// lowest joint the source reaches in the motion; the body's lowest rest joint), so the body stands
// on the floor whatever the origin of either.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tstn/geometry/motion/motion.h"

namespace tstn::geometry {

// body joint name -> source joint name
using JointMap = std::map<std::string, std::string>;

// Renames the joints of a CMU skeleton in the 3ds Max convention (LeftHip, Chest, LeftCollar, ...)
// to the MotionBuilder convention (LeftUpLeg, Spine, LeftShoulder, ...); a MotionBuilder skeleton
// is returned unchanged.
Skeleton canonical_cmu_skeleton(const Skeleton& skeleton);

// The built-in maps from (canonical) CMU names onto the procedural body and the MakeHuman cmu_mb
// rig. Throws tstn::InvalidInput for another body name.
JointMap cmu_joint_map(const std::string& body_name);

// The built-in maps from SMPL-family joint names (AMASS) onto the procedural and MakeHuman bodies.
JointMap smpl_joint_map(const std::string& body_name);

struct RetargetOptions {
  // Empty: smpl_joint_map for a source with SMPL names, else cmu_joint_map after
  // canonical_cmu_skeleton.
  JointMap joint_map;
  std::string body_name = "procedural";
};

// Returns one pose per motion frame for a body with skeleton `body` and rest joints `body_joints`.
// Throws tstn::InvalidInput listing every mapped name the motion lacks (and the names it has), and
// for a motion without a rest skeleton.
std::vector<Pose> retarget(const Motion& motion, const Skeleton& body,
                           const JointPositions& body_joints, const RetargetOptions& options);

}  // namespace tstn::geometry
