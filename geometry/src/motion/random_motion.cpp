#include "tstn/geometry/motion/random_motion.h"

#include <charconv>
#include <limits>

#include <Eigen/Geometry>

#include <cmath>
#include <map>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/bodies/linear_blend_skinning.h"
#include "tstn/geometry/core/random.h"
#include "tstn/geometry/motion/amass.h"

namespace tstn::geometry {
namespace {

// Per-joint Euler limits about X, Y and Z in radians, SMPL's frame (Y up, facing +Z, left on +X):
// negative X flexes a hip forward, positive X bends a knee; negative Z lowers the left arm from
// the T-pose, negative Y brings it forward and bends its elbow.
struct Limits {
  double lo[3], hi[3];
};

const std::map<std::string, Limits>& limits() {
  static const std::map<std::string, Limits> m = {
      {"left_hip", {{-1.2, -0.3, -0.1}, {0.35, 0.3, 0.5}}},    {"right_hip", {{-1.2, -0.3, -0.5}, {0.35, 0.3, 0.1}}},
      {"left_knee", {{0, 0, 0}, {1.6, 0, 0}}},                  {"right_knee", {{0, 0, 0}, {1.6, 0, 0}}},
      {"left_ankle", {{-0.35, -0.15, -0.15}, {0.45, 0.15, 0.15}}}, {"right_ankle", {{-0.35, -0.15, -0.15}, {0.45, 0.15, 0.15}}},
      {"left_foot", {{-0.3, 0, 0}, {0.3, 0, 0}}},               {"right_foot", {{-0.3, 0, 0}, {0.3, 0, 0}}},
      {"spine1", {{-0.2, -0.25, -0.2}, {0.4, 0.25, 0.2}}},      {"spine2", {{-0.15, -0.2, -0.15}, {0.3, 0.2, 0.15}}},
      {"spine3", {{-0.15, -0.2, -0.15}, {0.3, 0.2, 0.15}}},     {"neck", {{-0.3, -0.4, -0.2}, {0.4, 0.4, 0.2}}},
      {"head", {{-0.2, -0.3, -0.15}, {0.3, 0.3, 0.15}}},
      {"left_collar", {{0, -0.2, -0.2}, {0, 0.2, 0.3}}},        {"right_collar", {{0, -0.2, -0.3}, {0, 0.2, 0.2}}},
      {"left_shoulder", {{-0.5, -1.2, -1.3}, {0.5, 0.5, 0.6}}}, {"right_shoulder", {{-0.5, -0.5, -0.6}, {0.5, 1.2, 1.3}}},
      {"left_elbow", {{0, -2.1, 0}, {0, 0, 0}}},                {"right_elbow", {{0, 0, 0}, {0, 2.1, 0}}},
      {"left_wrist", {{-0.5, -0.4, -0.3}, {0.5, 0.4, 0.3}}},    {"right_wrist", {{-0.5, -0.4, -0.3}, {0.5, 0.4, 0.3}}}};
  return m;
}

double uniform(std::uint64_t seed, std::uint64_t index) {
  return static_cast<double>(splitmix64(seed ^ splitmix64(index)) >> 11) * 0x1.0p-53;
}

// A smooth curve in [-1, 1]: three sinusoids whose amplitudes sum to 1.
struct Curve {
  double frequency[3], phase[3], amplitude[3];
  Curve(std::uint64_t seed, std::uint64_t index) {
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t base = index * 16 + static_cast<std::uint64_t>(k) * 3;
      frequency[k] = 0.1 + 0.6 * uniform(seed, base);
      phase[k] = 2 * M_PI * uniform(seed, base + 1);
      amplitude[k] = 0.2 + uniform(seed, base + 2);
      sum += amplitude[k];
    }
    for (double& a : amplitude) a /= sum;
  }
  double at(double t) const {
    double v = 0;
    for (int k = 0; k < 3; ++k) v += amplitude[k] * std::sin(2 * M_PI * frequency[k] * t + phase[k]);
    return v;
  }
};

}  // namespace

Motion random_motion(std::uint64_t seed, const ClipOptions& options) {
  if (!(options.fps > 0) || !(options.seconds > 0) || !(options.speed > 0)) {
    throw InvalidInput("a random motion needs a positive length, frame rate and speed");
  }
  const int frames = clip_frames(options);
  Motion m = smpl_template_motion(24);
  m.source = "random:" + std::to_string(seed);
  m.fps = options.fps;
  const int J = m.skeleton.size();
  // Three curves per limited joint, then the root's heading and its drift on the floor.
  std::vector<std::pair<int, const Limits*>> limited;
  std::vector<Curve> curves;
  for (int j = 0; j < J; ++j) {
    const auto it = limits().find(m.skeleton.names[static_cast<std::size_t>(j)]);
    if (it == limits().end()) continue;
    limited.emplace_back(j, &it->second);
    for (int a = 0; a < 3; ++a) curves.emplace_back(seed, static_cast<std::uint64_t>(3 * j + a));
  }
  const Curve heading(seed, 1000), drift_x(seed, 1001), drift_z(seed, 1002);
  const JointPositions rest = m.rest_joints();
  const double rest_floor = rest.col(1).minCoeff();
  for (int k = 0; k < frames; ++k) {
    const double t = options.speed * k / options.fps;
    Pose p = Pose::identity(J);
    for (std::size_t i = 0; i < limited.size(); ++i) {
      const Limits& l = *limited[i].second;
      double angle[3];
      for (int a = 0; a < 3; ++a) angle[a] = 0.5 * (l.lo[a] + l.hi[a]) + 0.5 * (l.hi[a] - l.lo[a]) * curves[3 * i + static_cast<std::size_t>(a)].at(t);
      p.rotations[static_cast<std::size_t>(limited[i].first)] =
          Eigen::AngleAxisd(angle[0], Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(angle[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(angle[2], Eigen::Vector3d::UnitZ());
    }
    p.rotations[0] = Eigen::AngleAxisd(M_PI * heading.at(0.3 * t), Eigen::Vector3d::UnitY());
    p.translation = Eigen::Vector3d(0.5 * drift_x.at(0.5 * t), 0, 0.5 * drift_z.at(0.5 * t));
    // Standing on the floor: the lowest joint at the rest pose's lowest height.
    p.translation.y() = rest_floor - posed_joints(m.skeleton, rest, p).col(1).minCoeff();
    m.frames.push_back(std::move(p));
  }
  return m;
}

std::optional<std::uint64_t> random_motion_seed(const std::string& source) {
  if (source == "random") return 0;
  const std::string prefix = "random:";
  if (source.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  const std::string digits = source.substr(prefix.size());
  // Every 64-bit seed, 0 to 18446744073709551615, and nothing else.
  std::uint64_t seed = 0;
  const char* end = digits.data() + digits.size();
  const auto parsed = std::from_chars(digits.data(), end, seed);
  if (digits.empty() || parsed.ec != std::errc() || parsed.ptr != end) {
    throw InvalidInput("the motion '" + internal::printable(source) + "' should read random:SEED with a decimal SEED from 0 to " +
                           std::to_string(std::numeric_limits<std::uint64_t>::max()),
                       {}, "for example random:7");
  }
  return seed;
}

}  // namespace tstn::geometry
