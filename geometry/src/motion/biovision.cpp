#include "tstn/geometry/motion/biovision.h"

#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/core/log.h"

namespace tstn::geometry {
namespace {

enum class Channel { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

struct BvhJoint {
  std::vector<Channel> channels;
};

// The file's tokens, a line at a time, with their line numbers; braces are tokens of their own.
// Only the current line's tokens are held: a list of the whole file's took 24 bytes a token, more
// than the text (issue 29, defect 15).
class Tokens {
 public:
  Tokens(std::string_view text, std::string file) : reader_(text), file_(std::move(file)) {}
  bool done() {
    fill();
    return pos_ >= parts_.size();
  }
  long line() {
    fill();
    return line_;
  }
  std::string_view peek() { return done() ? std::string_view() : parts_[pos_]; }
  std::string_view next(const char* what) {
    if (done()) fail(std::string("the file ends where ") + what + " was expected", "the file is truncated");
    return parts_[pos_++];
  }
  // Steps back over the token just read, for an error that points at it.
  void back() { --pos_; }
  void expect(std::string_view token) {
    const std::string_view got = next(std::string(token).c_str());
    if (got != token) {
      back();
      fail("expected '" + std::string(token) + "', found '" + internal::printable(got) + "'");
    }
  }
  double number(const char* what) {
    const std::string_view t = next(what);
    double v;
    if (!internal::parse_double(t, v)) {
      back();
      fail(std::string("expected ") + what + ", found '" + internal::printable(t) + "'");
    }
    if (!std::isfinite(v)) {
      back();
      fail(std::string(what) + " is NaN or infinite");
    }
    return v;
  }
  // The remaining tokens of the current token's line.
  std::size_t tokens_left_on_line() { return done() ? 0 : parts_.size() - pos_; }
  [[noreturn]] void fail(const std::string& what, const std::string& hint = "") {
    throw InvalidInput(what, {file_, line()}, hint);
  }

 private:
  // Moves to the next line that has tokens once the current one is used up.
  void fill() {
    std::string_view text;
    while (pos_ >= parts_.size() && reader_.next(text)) {
      internal::split_tokens(text, parts_);
      pos_ = 0;
      if (!parts_.empty()) line_ = reader_.line_number();
    }
  }

  internal::LineReader reader_;
  std::vector<std::string_view> parts_;
  std::size_t pos_ = 0;
  long line_ = 1;
  std::string file_;
};

Channel parse_channel(Tokens& tokens) {
  const std::string_view t = tokens.next("a channel name");
  if (t == "Xposition") return Channel::kXpos;
  if (t == "Yposition") return Channel::kYpos;
  if (t == "Zposition") return Channel::kZpos;
  if (t == "Xrotation") return Channel::kXrot;
  if (t == "Yrotation") return Channel::kYrot;
  if (t == "Zrotation") return Channel::kZrot;
  tokens.fail("unknown channel '" + internal::printable(t) + "'", "channels are [XYZ]position and [XYZ]rotation");
}

// Deeper than any skeleton (CMU's is 10 joints deep, Character Creator's about 20); the parser
// recurses once per level, so the bound keeps a hostile file from exhausting the stack.
constexpr int kMaxDepth = 256;
// More than any skeleton: CMU's has 31 joints, Character Creator's with fingers and face about 150.
constexpr int kMaxJoints = 1000;

void parse_joint(Tokens& tokens, int parent, double scale, Motion& m, std::vector<BvhJoint>& joints, int depth) {
  if (depth >= kMaxDepth) {
    tokens.fail("the hierarchy nests deeper than " + std::to_string(kMaxDepth) + " joints",
                "a body's skeleton is a few tens of joints deep; the file is damaged or not motion capture");
  }
  // Issue 29, defect 18: 10^5 joints under the root took 13.6 s (the check for a repeated name is
  // linear) and gave a 789 KB message.
  if (m.skeleton.size() >= kMaxJoints) {
    tokens.fail("the hierarchy has more than " + std::to_string(kMaxJoints) + " joints",
                "a body's skeleton has tens to a few hundred joints; the file is damaged or not motion capture");
  }
  const std::string name(tokens.next("a joint name"));
  if (m.skeleton.find(name) >= 0) tokens.fail("joint name '" + internal::printable(name) + "' repeats");
  const int id = m.skeleton.size();
  m.skeleton.names.push_back(name);
  m.skeleton.parents.push_back(parent);
  m.end_sites.emplace_back();
  joints.emplace_back();
  tokens.expect("{");
  tokens.expect("OFFSET");
  Eigen::Vector3d offset;
  for (int k = 0; k < 3; ++k) offset(k) = scale * tokens.number("an OFFSET value");
  m.offsets.conservativeResize(id + 1, 3);
  m.offsets.row(id) = offset.transpose();
  tokens.expect("CHANNELS");
  const double n = tokens.number("the channel count");
  if (n < 0 || n > 6 || n != std::floor(n)) tokens.fail("a joint has 0 to 6 channels");
  for (int k = 0; k < static_cast<int>(n); ++k) joints[static_cast<std::size_t>(id)].channels.push_back(parse_channel(tokens));
  while (true) {
    const std::string_view t = tokens.next("JOINT, End Site or '}'");
    if (t == "}") return;
    if (t == "JOINT") {
      parse_joint(tokens, id, scale, m, joints, depth + 1);
    } else if (t == "End") {
      tokens.expect("Site");
      tokens.expect("{");
      tokens.expect("OFFSET");
      Eigen::Vector3d end;
      for (int k = 0; k < 3; ++k) end(k) = scale * tokens.number("an OFFSET value");
      tokens.expect("}");
      m.end_sites[static_cast<std::size_t>(id)] = end;
    } else {
      tokens.fail("expected JOINT, End Site or '}', found '" + internal::printable(t) + "'");
    }
  }
}

Eigen::Quaterniond axis_rotation(Channel c, double degrees) {
  const double a = degrees * M_PI / 180.0;
  switch (c) {
    case Channel::kXrot: return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()));
    case Channel::kYrot: return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()));
    default: return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
  }
}

// The MOTION header: the frame count and the frame time (sets m.fps), checked against what
// motion capture writes and against the memory its poses would take. Returns the frame count.
long parse_motion_header(Tokens& tokens, std::size_t text_size, Motion& m) {
  tokens.expect("MOTION");
  tokens.expect("Frames:");
  const double frames = tokens.number("the frame count");
  if (frames < 0 || frames != std::floor(frames)) tokens.fail("the frame count must be a whole number");
  if (frames > kMaxMotionFrames) {
    tokens.fail("the file declares " + std::to_string(frames) + " frames, more than any motion capture has",
                "the file is damaged");
  }
  tokens.expect("Frame");
  tokens.expect("Time:");
  const double dt = tokens.number("the frame time");
  if (!(dt > 0)) tokens.fail("the frame time must be positive");
  // Issue 29, defect 12: 2 frames 100000 s apart resampled to 30 fps asked for over 3 GB. Motion
  // capture samples at 24 to 1000 Hz; a frame a second is already far below any of it.
  if (dt > 1.0) {
    tokens.fail("the frame time is " + std::to_string(dt) + " s, longer than a second, which no motion capture has",
                "the file is damaged, or its Frame Time is not in seconds");
  }
  m.fps = 1.0 / dt;
  // Issue 29, defect 15: a pose keeps a 32-byte quaternion for every joint of every frame, so one-
  // channel joints with two-character values took 16 times the file's size as poses (645 MB for a
  // 21 MB file). Real captures take about 1.3 times (three values of about nine characters a joint).
  // Poses beyond the readers' memory bound (docs/reliability.md: 4 times the file and 64 MB) are
  // refused before any is made.
  const double pose_bytes =
      frames * (static_cast<double>(m.skeleton.size()) * sizeof(Eigen::Quaterniond) + sizeof(Pose) + 16.0);
  const double bound = 4.0 * static_cast<double>(text_size) + 64.0 * 1024 * 1024;
  if (pose_bytes > bound) {
    const auto mb = [](double bytes) { return std::to_string(static_cast<long>(std::ceil(bytes / (1024 * 1024)))); };
    tokens.fail("the file's " + std::to_string(static_cast<long>(frames)) + " frames of " +
                    std::to_string(m.skeleton.size()) + " joints would take " + mb(pose_bytes) +
                    " MB as poses, more than the " + mb(bound) + " MB a file of its size may (4 times its size and 64 MB)",
                "its values are far shorter than motion capture writes: the file is damaged or machine-made; "
                "write it with the usual precision, or cut it into shorter clips");
  }
  return static_cast<long>(frames);
}

// One frame's values, one line of them: each joint's rotation channels composed in listed order,
// the root's position channels as the pose's translation from its rest offset.
Pose parse_frame(Tokens& tokens, const std::vector<BvhJoint>& joints, const Motion& m, double metres_per_unit,
                 bool& warned) {
  const Eigen::Vector3d root_rest = m.offsets.row(0).transpose();
  Pose pose = Pose::identity(m.skeleton.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d position = j == 0 ? root_rest : Eigen::Vector3d::Zero();
    for (Channel c : joints[j].channels) {
      const double v = tokens.number("a channel value");
      switch (c) {
        case Channel::kXpos: position.x() = metres_per_unit * v; break;
        case Channel::kYpos: position.y() = metres_per_unit * v; break;
        case Channel::kZpos: position.z() = metres_per_unit * v; break;
        default: q = q * axis_rotation(c, v); break;  // channels compose in listed order
      }
    }
    pose.rotations[j] = q;
    if (j == 0) {
      pose.translation = position - root_rest;
    } else if (!warned && position != Eigen::Vector3d::Zero()) {
      log::debug(m.source, ": position channels of non-root joints are ignored");
      warned = true;
    }
  }
  return pose;
}

}  // namespace

Motion read_biovision(const std::filesystem::path& path, const BiovisionReadOptions& options) {
  return parse_biovision(internal::read_file(path), path.string(), options);
}

Motion parse_biovision(std::string_view text, const std::string& file, const BiovisionReadOptions& options) {
  Tokens tokens(text, file);
  Motion m;
  m.source = file;
  m.offsets.resize(0, 3);
  std::vector<BvhJoint> joints;
  tokens.expect("HIERARCHY");
  tokens.expect("ROOT");
  parse_joint(tokens, -1, options.metres_per_unit, m, joints, 0);
  if (tokens.peek() == "ROOT") tokens.fail("a second ROOT is not supported");
  const long frames = parse_motion_header(tokens, text.size(), m);
  std::size_t channels = 0;
  for (const auto& j : joints) channels += j.channels.size();
  bool warned = false;
  for (long t = 0; t < frames; ++t) {
    if (tokens.done()) {
      throw InvalidInput("the file ends after " + std::to_string(t) + " of " + std::to_string(frames) + " frames",
                         {file, tokens.line()}, "the file is truncated");
    }
    const std::size_t on_line = tokens.tokens_left_on_line();
    if (on_line != channels) {
      tokens.fail("frame " + std::to_string(t) + " has " + std::to_string(on_line) +
                  " values, the hierarchy has " + std::to_string(channels) + " channels");
    }
    m.frames.push_back(parse_frame(tokens, joints, m, options.metres_per_unit, warned));
  }
  if (!tokens.done()) {
    tokens.fail("there is more data than the " + std::to_string(frames) +
                " frames the header states");
  }
  m.validate();
  return m;
}

void write_biovision(const std::filesystem::path& path, const Motion& motion, const BiovisionWriteOptions& options) {
  motion.validate();
  const double unit = 1.0 / options.metres_per_unit;
  std::string out = "HIERARCHY\n";
  auto num = [&out](double v) { internal::append_double(out, v); };
  const auto children = [&motion](int j) { return motion.skeleton.children(j); };
  std::function<void(int, int)> joint = [&](int j, int depth) {
    const std::string indent(static_cast<std::size_t>(depth), '\t');
    out += indent + (j == 0 ? "ROOT " : "JOINT ") + motion.skeleton.names[static_cast<std::size_t>(j)] + "\n";
    out += indent + "{\n" + indent + "\tOFFSET";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      num(unit * motion.offsets(j, k));
    }
    out += "\n" + indent + "\tCHANNELS ";
    out += j == 0 ? "6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                  : "3 Zrotation Yrotation Xrotation\n";
    for (int c : children(j)) joint(c, depth + 1);
    if (const auto& end = motion.end_sites[static_cast<std::size_t>(j)]) {
      out += indent + "\tEnd Site\n" + indent + "\t{\n" + indent + "\t\tOFFSET";
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        num(unit * (*end)(k));
      }
      out += "\n" + indent + "\t}\n";
    }
    out += indent + "}\n";
  };
  joint(0, 0);
  out += "MOTION\nFrames: " + std::to_string(motion.num_frames()) + "\nFrame Time: ";
  num(1.0 / motion.fps);
  out += "\n";
  // Depth-first order, as the hierarchy lists the joints.
  std::vector<int> order;
  std::function<void(int)> visit = [&](int j) {
    order.push_back(j);
    for (int c : children(j)) visit(c);
  };
  visit(0);
  for (const Pose& p : motion.frames) {
    const Eigen::Vector3d root = motion.offsets.row(0).transpose() + p.translation;
    for (int k = 0; k < 3; ++k) {
      num(unit * root(k));
      out += ' ';
    }
    for (std::size_t i = 0; i < order.size(); ++i) {
      // R = Rz(a) Ry(b) Rx(c), as the ZYX channel order composes.
      const Eigen::Vector3d zyx =
          p.rotations[static_cast<std::size_t>(order[i])].normalized().toRotationMatrix().eulerAngles(2, 1, 0);
      for (int k = 0; k < 3; ++k) {
        num(zyx(k) * 180.0 / M_PI);
        out += (i + 1 == order.size() && k == 2) ? '\n' : ' ';
      }
    }
  }
  write_file_atomically(path, [&out](std::ostream& s) { s.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

}  // namespace tstn::geometry
