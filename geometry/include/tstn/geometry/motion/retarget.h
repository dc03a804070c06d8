// Retargeting: maps a motion on one skeleton (CMU mocap in any release, Character Creator, SMPL
// and AMASS, ...) onto a body model's skeleton (docs/design.md, Motion). The joint map is guessed
// from joint names (tstn/geometry/motion/joint_map.h); a given map replaces the pairs it names.
// The motion is first turned so that its up axis is +Y, and when its zero-rotation pose is no
// standing pose (Character Creator's bone frames put the legs above the hips), the most upright
// frame of the motion becomes its rest. Each mapped body joint then takes the global rotation of its
// source joint, corrected once for the difference between the two rest poses (bone directions, and
// a full frame at the root); unmapped body joints follow their parent. The root translation is
// scaled by the ratio of the two skeletons' leg lengths, and heights are measured from each one's
// floor (the lowest joint the source reaches in the motion; the body's lowest rest joint), so the
// body stands on the floor whatever the origin, unit or up axis of either.
#pragma once

#include <string>
#include <vector>

#include "tstn/geometry/motion/joint_map.h"
#include "tstn/geometry/motion/motion.h"

namespace tstn::geometry {

struct RetargetOptions {
  JointMap joint_map;               // replaces the guessed pairs it names
  JointMapLines joint_map_lines;    // where joint_map's pairs were read, for messages (may be empty)
  std::string body_name = "body";   // for messages
};

// The motion with its up axis turned to +Y: the axis (of +-X, +-Y, +-Z) nearest to the mean
// direction from the feet to the head over the frames. Offsets, rotations and translations are
// all turned, so joint positions turn rigidly. Unchanged when the skeleton has no head or feet.
Motion to_y_up(const Motion& motion);

// The same joint positions in every frame, with frame `frame`'s pose as the rest: its rotations
// become the identity and the offsets become that frame's posed offsets.
Motion rest_from_frame(const Motion& motion, int frame);

// Metres per unit of a skeleton, guessed from its leg length (hip to ankle, about 0.85 m): one of
// metres, decimetres, centimetres, millimetres, inches, feet and CMU units (kCmuUnit). 1 when the
// skeleton has no legs.
double detect_metres_per_unit(const Motion& motion);

// The motion with its offsets, end sites and translations multiplied by `factor`.
Motion scale_motion(Motion motion, double factor);

// Returns one pose per motion frame for a body with skeleton `body` and rest joints `body_joints`.
// Throws tstn::InvalidInput naming every body joint it could not place (with the motion's joint
// names and the joint-map format), for a map that names a joint either skeleton lacks, and for a
// motion without a rest skeleton.
std::vector<Pose> retarget(const Motion& motion, const Skeleton& body, const JointPositions& body_joints,
                           const RetargetOptions& options);

}  // namespace tstn::geometry
