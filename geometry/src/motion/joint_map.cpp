#include "tstn/geometry/motion/joint_map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/core/internal/read_file.h"

namespace tstn::geometry {
namespace {

bool lower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }
bool upper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool alnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

// What one joint's name says: its side (0 left, 1 right, -1 none) and its parts.
struct NameInfo {
  int side = -1;
  std::set<std::string> parts;
  bool left_out = false;  // a twist, share, finger, facial or end joint
  bool has(const char* p) const { return parts.count(p) > 0; }
  template <typename... P>
  bool any(P... p) const { return (has(p) || ...); }
};

NameInfo describe(const std::string& name) {
  NameInfo info;
  for (const auto& p : name_parts(name)) {
    if (p == "l" || p == "left") info.side = 0;
    else if (p == "r" || p == "right") info.side = 1;
    else info.parts.insert(p);
  }
  static const std::set<std::string> left_out = {
      "twist", "share", "sharebone", "roll", "finger", "fingers", "fingerbase", "thumb", "index", "middle", "mid",
      "ring", "pinky", "little", "big", "eye", "eyes", "jaw", "tongue", "teeth", "breast", "ribs", "facial",
      "end", "nub", "site", "ik", "ctrl", "pole", "target", "helper", "corrective", "upperjaw"};
  for (const auto& p : info.parts) {
    if (left_out.count(p) && !(p == "twist" && info.has("neck"))) info.left_out = true;
  }
  return info;
}

// How well a name says a part: 2 (a name for that part alone), 1 (a name that may mean it), 0.
int strength(const NameInfo& n, BodyPart part) {
  if (n.left_out) return 0;
  const bool upward = n.any("up", "upper");
  const bool lower_part = n.any("fore", "lower", "low");
  switch (part) {
    case BodyPart::kThigh:
      if (n.any("thigh", "upleg", "upperleg", "femur") || (upward && n.has("leg"))) return 2;
      return n.has("hip") && n.side >= 0 ? 1 : 0;
    case BodyPart::kShin:
      if (n.any("calf", "shin", "tibia", "lowerleg") || (n.has("leg") && !upward)) return 2;
      return n.has("knee") ? 1 : 0;
    case BodyPart::kFoot: return n.any("ankle", "foot") ? 2 : 0;
    case BodyPart::kToe:
      if (n.any("toe", "toes", "toebase", "ball")) return 2;
      return n.has("foot") ? 1 : 0;  // SMPL's left_foot, below its left_ankle
    case BodyPart::kClavicle:
      if (n.any("clavicle", "collar", "collarbone")) return 2;
      return n.has("shoulder") ? 1 : 0;
    case BodyPart::kUpperArm:
      if (n.any("upperarm", "humerus") || (n.has("arm") && !lower_part)) return 2;
      return n.has("shoulder") ? 1 : 0;
    case BodyPart::kForearm:
      if (n.any("forearm", "lowerarm") || (n.has("arm") && lower_part)) return 2;
      return n.has("elbow") ? 1 : 0;
    case BodyPart::kHand: return n.any("hand", "wrist") ? 2 : 0;
    case BodyPart::kHead: return n.has("head") && n.side < 0 ? 2 : 0;
    case BodyPart::kNeck: return n.has("neck") && n.side < 0 ? 2 : 0;
    default: return 0;
  }
}

const char* part_name(BodyPart part) {
  switch (part) {
    case BodyPart::kRoot: return "root";
    case BodyPart::kSpine: return "spine";
    case BodyPart::kNeck: return "neck";
    case BodyPart::kHead: return "head";
    case BodyPart::kClavicle: return "clavicle";
    case BodyPart::kUpperArm: return "upper arm";
    case BodyPart::kForearm: return "forearm";
    case BodyPart::kHand: return "hand";
    case BodyPart::kThigh: return "thigh";
    case BodyPart::kShin: return "shin";
    case BodyPart::kFoot: return "foot";
    case BodyPart::kToe: return "toe";
  }
  return "joint";
}

class Tree {
 public:
  explicit Tree(const Skeleton& s) : s_(s), depth_(static_cast<std::size_t>(s.size()), 0) {
    for (int j = 0; j < s.size(); ++j) {
      info_.push_back(describe(s.names[static_cast<std::size_t>(j)]));
      const int p = parent(j);
      if (p >= 0) depth_[static_cast<std::size_t>(j)] = depth_[static_cast<std::size_t>(p)] + 1;
    }
  }
  int parent(int j) const { return s_.parents[static_cast<std::size_t>(j)]; }
  int size() const { return s_.size(); }
  const NameInfo& info(int j) const { return info_[static_cast<std::size_t>(j)]; }
  // Whether a is a proper ancestor of b.
  bool above(int a, int b) const {
    for (int j = parent(b); j >= 0; j = parent(j)) {
      if (j == a) return true;
    }
    return false;
  }
  int lca(int a, int b) const {
    while (a != b) {
      if (depth_[static_cast<std::size_t>(a)] >= depth_[static_cast<std::size_t>(b)]) a = parent(a);
      else b = parent(b);
      if (a < 0 || b < 0) return -1;
    }
    return a;
  }
  // The best joint for a part on a side (-1: centre) among those `ok` accepts: the strongest name,
  // then the one nearest the root (the deepest with `deepest`), then the first.
  template <typename Ok>
  int best(BodyPart part, int side, Ok ok, bool deepest = false) const {
    int found = -1, found_strength = 0;
    for (int j = 0; j < size(); ++j) {
      const int st = strength(info(j), part);
      if (st == 0 || info(j).side != side || !ok(j)) continue;
      const int d = depth_[static_cast<std::size_t>(j)];
      const bool better = st > found_strength ||
                          (st == found_strength && (deepest ? d > depth_[static_cast<std::size_t>(found)]
                                                            : d < depth_[static_cast<std::size_t>(found)]));
      if (better) {
        found = j;
        found_strength = st;
      }
    }
    return found;
  }

 private:
  const Skeleton& s_;
  std::vector<int> depth_;
  std::vector<NameInfo> info_;
};

// Below `a` when a is set; anywhere when it is not.
auto below(const Tree& t, int a) {
  return [&t, a](int j) { return a < 0 || t.above(a, j); };
}

// Limbs are found from their middle joint out: the knee and the elbow have the least ambiguous
// names, the thigh is then the nearest thigh-named joint above the shin (3ds Max's LeftHip below
// LHipJoint), the upper arm the nearest above the forearm, and so on outwards.
void find_leg_and_arm(const Tree& t, int side, SkeletonAnchors& a) {
  auto anywhere = [](int) { return true; };
  auto above = [&t](int b) { return [&t, b](int j) { return b >= 0 && t.above(j, b); }; };
  a.shin[side] = t.best(BodyPart::kShin, side, anywhere);
  a.thigh[side] = t.best(BodyPart::kThigh, side, above(a.shin[side]), true);
  a.foot[side] = a.shin[side] < 0 ? -1 : t.best(BodyPart::kFoot, side, below(t, a.shin[side]));
  a.toe[side] = a.foot[side] < 0 ? -1 : t.best(BodyPart::kToe, side, below(t, a.foot[side]));
  a.forearm[side] = t.best(BodyPart::kForearm, side, anywhere);
  a.upper_arm[side] = t.best(BodyPart::kUpperArm, side, above(a.forearm[side]), true);
  a.clavicle[side] = t.best(BodyPart::kClavicle, side, above(a.upper_arm[side]), true);
  a.hand[side] = a.forearm[side] < 0 ? -1 : t.best(BodyPart::kHand, side, below(t, a.forearm[side]));
}

// Matches two chains end to end: element k of `to` for each of `from`, or -1 where a shorter
// `to` would repeat a joint.
std::vector<int> match_chain(const std::vector<int>& from, const std::vector<int>& to) {
  std::vector<int> out(from.size(), -1);
  if (to.empty()) return out;
  const std::size_t n = from.size(), m = to.size();
  int last = -1;
  for (std::size_t k = 0; k < n; ++k) {
    const int i = n == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(k) * static_cast<double>(m - 1) / static_cast<double>(n - 1)));
    if (i != last) out[k] = to[static_cast<std::size_t>(i)];
    last = i;
  }
  return out;
}

}  // namespace

std::vector<std::string> name_parts(std::string_view name) {
  std::vector<std::string> parts;
  std::string cur;
  auto flush = [&] {
    if (cur.empty()) return;
    cur = internal::ascii_lower(std::move(cur));
    // Lower-case compounds: 3ds Max's "lowerneck", "lowerback".
    for (const char* prefix : {"lower", "upper", "left", "right"}) {
      const std::size_t n = std::char_traits<char>::length(prefix);
      if (cur.size() >= n + 3 && cur.compare(0, n, prefix) == 0 && !digit(cur[n])) {
        parts.push_back(prefix);
        cur.erase(0, n);
        break;
      }
    }
    parts.push_back(cur);
    cur.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (!alnum(c)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const char p = cur.back();
      const bool case_change = lower(p) && upper(c);
      // "LHip": a capital that starts a capitalised word after another capital.
      const bool acronym_end = upper(p) && upper(c) && i + 1 < name.size() && lower(name[i + 1]);
      const bool digits = digit(p) != digit(c);
      if (case_change || acronym_end || digits) flush();
    }
    cur += c;
  }
  flush();
  return parts;
}

SkeletonAnchors find_anchors(const Skeleton& skeleton) {
  const Tree t(skeleton);
  SkeletonAnchors a;
  for (int side = 0; side < 2; ++side) find_leg_and_arm(t, side, a);
  auto not_a_leg = [&](int j) {
    for (int side = 0; side < 2; ++side) {
      if (a.thigh[side] >= 0 && t.above(j, a.thigh[side])) return false;
    }
    return true;
  };
  a.head = t.best(BodyPart::kHead, -1, not_a_leg);
  // The root: the nearest common ancestor of the thighs and the head.
  int root = -1;
  for (int j : {a.thigh[0], a.thigh[1], a.head}) {
    if (j < 0) continue;
    root = root < 0 ? j : t.lca(root, j);
  }
  if (root >= 0 && (root == a.head || root == a.thigh[0] || root == a.thigh[1])) root = t.parent(root);
  a.root = root;
  if (root >= 0 && a.head >= 0) {
    std::vector<int> path;
    for (int j = t.parent(a.head); j >= 0 && j != root; j = t.parent(j)) path.push_back(j);
    std::reverse(path.begin(), path.end());
    for (int j : path) {
      if (a.neck.empty() && strength(t.info(j), BodyPart::kNeck) == 0) a.spine.push_back(j);
      else a.neck.push_back(j);
    }
  }
  return a;
}

JointMapGuess guess_joint_map(const Skeleton& body, const Skeleton& source) {
  const SkeletonAnchors b = find_anchors(body), s = find_anchors(source);
  JointMapGuess guess;
  auto place = [&](int bj, int sj, BodyPart part, int side, bool required) {
    if (bj < 0) return;
    const std::string& name = body.names[static_cast<std::size_t>(bj)];
    if (sj >= 0) {
      guess.map[name] = source.names[static_cast<std::size_t>(sj)];
    } else if (required) {
      guess.unplaced.push_back(name + " (" + (side == 0 ? "left " : side == 1 ? "right " : "") + part_name(part) + ")");
    }
  };
  place(b.root < 0 ? 0 : b.root, s.root, BodyPart::kRoot, -1, true);
  for (int side = 0; side < 2; ++side) {
    place(b.thigh[side], s.thigh[side], BodyPart::kThigh, side, true);
    place(b.shin[side], s.shin[side], BodyPart::kShin, side, true);
    place(b.foot[side], s.foot[side], BodyPart::kFoot, side, false);
    place(b.toe[side], s.toe[side], BodyPart::kToe, side, false);
    place(b.clavicle[side], s.clavicle[side], BodyPart::kClavicle, side, false);
    place(b.upper_arm[side], s.upper_arm[side], BodyPart::kUpperArm, side, true);
    place(b.forearm[side], s.forearm[side], BodyPart::kForearm, side, true);
    place(b.hand[side], s.hand[side], BodyPart::kHand, side, false);
  }
  place(b.head, s.head, BodyPart::kHead, -1, false);
  for (const auto& [from, to, part] : {std::tuple{&b.spine, &s.spine, BodyPart::kSpine}, {&b.neck, &s.neck, BodyPart::kNeck}}) {
    const std::vector<int> matched = match_chain(*from, *to);
    for (std::size_t k = 0; k < from->size(); ++k) place((*from)[k], matched[k], part, -1, false);
  }
  return guess;
}

JointMapFile parse_joint_map(std::string_view text, const std::string& name) {
  JointMapFile file;
  JointMap& map = file.map;
  std::istringstream in{std::string(text)};
  std::string line;
  for (long number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (w.empty()) continue;
    const ErrorLocation where{name, number};
    if (w.size() != 2) {
      throw InvalidInput("expected a body joint and a source joint, found " + std::to_string(w.size()) + " words", where,
                         kJointMapFormat);
    }
    for (const auto& word : w) {
      if (internal::has_control_characters(word)) {
        throw InvalidInput("the joint name '" + internal::printable(word) + "' holds control characters", where,
                           "joint names are the hierarchy's, as text");
      }
    }
    if (map.count(w[0])) {
      throw InvalidInput("the body joint " + internal::printable(w[0]) + " is mapped twice", where, kJointMapFormat);
    }
    map[w[0]] = w[1] == "-" ? std::string() : w[1];
    file.lines[w[0]] = where;
  }
  return file;
}

JointMapFile read_joint_map(const std::filesystem::path& path) {
  return parse_joint_map(internal::read_file(path), path.string());
}

}  // namespace tstn::geometry
