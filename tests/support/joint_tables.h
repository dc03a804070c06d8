// The joint map tstn once shipped by hand from CMU's MotionBuilder names onto the procedural body:
// the guessed map must equal it, and renaming the body's own joints with it makes CMU-named test
// motions.
#pragma once

#include "tstn/geometry/motion/joint_map.h"

namespace tstn::test {

inline const geometry::JointMap& procedural_to_motionbuilder() {
  static const geometry::JointMap m = {
      {"pelvis", "Hips"},          {"spine", "LowerBack"},      {"chest", "Spine1"},
      {"neck", "Neck"},            {"head", "Head"},            {"l_clavicle", "LeftShoulder"},
      {"l_shoulder", "LeftArm"},   {"l_elbow", "LeftForeArm"},  {"l_wrist", "LeftHand"},
      {"r_clavicle", "RightShoulder"}, {"r_shoulder", "RightArm"},
      {"r_elbow", "RightForeArm"}, {"r_wrist", "RightHand"},    {"l_hip", "LeftUpLeg"},
      {"l_knee", "LeftLeg"},       {"l_ankle", "LeftFoot"},     {"l_toe", "LeftToeBase"},
      {"r_hip", "RightUpLeg"},     {"r_knee", "RightLeg"},      {"r_ankle", "RightFoot"},
      {"r_toe", "RightToeBase"}};
  return m;
}

}  // namespace tstn::test
