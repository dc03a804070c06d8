// Which joint of a motion's skeleton drives which joint of a body (docs/design.md, Motion): guessed
// from the parts of the joints' names and their place in the tree, so that CMU (MotionBuilder and
// 3ds Max releases), Character Creator, SMPL, Mixamo, Unreal, Unity, Blender and 3ds Max Biped
// skeletons need no table; a joint-map file covers what the guess cannot.
//
// A name is split into parts at punctuation, case changes and digits ("CC_Base_L_Thigh" is cc, base,
// l, thigh; "LeftUpLeg" is left, up, leg). Side markers (l, left, r, right) give the side, synonyms
// the body part (thigh: Thigh, UpLeg, UpperLeg, Hip; shin: Leg, Calf, Shin, LowerLeg, Knee; ...),
// and joints whose names hold twist, share, roll, finger, toe-digit, facial, eye, jaw, breast, IK or
// end parts are left out (except the neck's own twist joints). The tree then settles what names
// leave open: a thigh's shin is below it, "Shoulder" is the clavicle when an upper arm hangs below
// it and the upper arm otherwise, SMPL's "left_foot" below "left_ankle" is the toe, and the root
// is the nearest common ancestor of both thighs and the head.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tstn/geometry/bodies/skeleton.h"
#include "tstn/geometry/core/error.h"

namespace tstn::geometry {

// body joint name -> source joint name; an empty source name leaves the body joint unmapped (it
// follows its parent).
using JointMap = std::map<std::string, std::string>;

// body joint name -> the file and line that named it, for messages.
using JointMapLines = std::map<std::string, ErrorLocation>;

// A joint map as read from a file.
struct JointMapFile {
  JointMap map;
  JointMapLines lines;
};

enum class BodyPart { kRoot, kSpine, kNeck, kHead, kClavicle, kUpperArm, kForearm, kHand, kThigh, kShin, kFoot, kToe };

// The joints of a skeleton that play each part; -1 where none does. Sides: 0 left, 1 right.
struct SkeletonAnchors {
  int root = -1;
  int head = -1;
  std::vector<int> spine;  // from the root (exclusive) up to the first neck joint
  std::vector<int> neck;   // from the first neck joint up to the head (exclusive)
  int clavicle[2] = {-1, -1}, upper_arm[2] = {-1, -1}, forearm[2] = {-1, -1}, hand[2] = {-1, -1};
  int thigh[2] = {-1, -1}, shin[2] = {-1, -1}, foot[2] = {-1, -1}, toe[2] = {-1, -1};
};

// The parts of a name, lower case: "LeftUpLeg" -> left, up, leg.
std::vector<std::string> name_parts(std::string_view name);

// The anchors of a skeleton, found as the header describes.
SkeletonAnchors find_anchors(const Skeleton& skeleton);

struct JointMapGuess {
  JointMap map;
  // "LeftUpLeg (left thigh)": body joints with a part every retargeting needs (root, thighs,
  // shins, upper arms, forearms) that no source joint was found for.
  std::vector<std::string> unplaced;
};

// Maps each anchor of `body` to the source's joint for the same part. Spine and neck chains of
// different lengths are matched end to end (the first to the first, the last to the last, those
// between proportionally); joints that are no anchor stay unmapped and follow their parents.
JointMapGuess guess_joint_map(const Skeleton& body, const Skeleton& source);

// The joint-map file format, for messages and documentation.
inline constexpr const char* kJointMapFormat =
    "one 'BODY_JOINT SOURCE_JOINT' pair a line, '-' as SOURCE_JOINT to leave a body joint unmapped, "
    "'#' starts a comment; the pairs replace the guessed ones, e.g. 'LeftUpLeg Bip01_L_Thigh'";

// Reads a joint-map file. Throws tstn::IoError for a missing file and tstn::InvalidInput naming the
// line for a line that is not a pair or a body joint given twice.
JointMapFile read_joint_map(const std::filesystem::path& path);
JointMapFile parse_joint_map(std::string_view text, const std::string& name);

}  // namespace tstn::geometry
