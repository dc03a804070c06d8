#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>

#include "tstn/geometry/bodies/linear_blend_skinning.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/motion/biovision.h"
#include "tstn/geometry/motion/motion.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/geometry/motion/procedural_clips.h"
#include "tstn/geometry/motion/retarget.h"
#include "joint_tables.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::expect_error;
using test::TempDir;
using test::write_text;

const ProceduralBody& body() {
  static const ProceduralBody b(ProceduralBodyOptions{600});
  return b;
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// A small three-joint motion with arbitrary rotations, in metres.
Motion small_motion() {
  Motion m;
  m.skeleton.names = {"root", "knee", "foot"};
  m.skeleton.parents = {-1, 0, 1};
  m.offsets.resize(3, 3);
  m.offsets << 0.1, 0.9, -0.2, 0.0, -0.45, 0.02, 0.0, -0.42, 0.0;
  m.end_sites = {std::nullopt, std::nullopt, Eigen::Vector3d(0, -0.05, 0.12)};
  m.fps = 120.0;
  for (int t = 0; t < 9; ++t) {
    Pose p = Pose::identity(3);
    p.rotations[0] = Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d(0.3, 1, 0.2).normalized());
    p.rotations[1] = Eigen::AngleAxisd(-0.2 * t, Eigen::Vector3d::UnitX());
    p.rotations[2] = Eigen::AngleAxisd(0.05 * t, Eigen::Vector3d(1, 0, 1).normalized());
    p.translation = Eigen::Vector3d(0.01 * t, 0.002 * t * t, -0.03 * t);
    m.frames.push_back(p);
  }
  return m;
}

TEST(Bvh, RoundTripOfAKnownMotion) {
  TempDir dir;
  const Motion m = small_motion();
  BiovisionWriteOptions write;
  write.metres_per_unit = kCmuUnit;  // written in CMU units, read back in metres
  write_biovision(dir / "m.bvh", m, write);
  BiovisionReadOptions read;
  read.metres_per_unit = kCmuUnit;
  const Motion back = read_biovision(dir / "m.bvh", read);
  EXPECT_EQ(back.skeleton.names, m.skeleton.names);
  EXPECT_EQ(back.skeleton.parents, m.skeleton.parents);
  EXPECT_NEAR(back.fps, 120.0, 1e-9);
  ASSERT_EQ(back.num_frames(), m.num_frames());
  EXPECT_LT((back.offsets - m.offsets).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_TRUE(back.end_sites[2].has_value());
  EXPECT_LT((*back.end_sites[2] - *m.end_sites[2]).norm(), 1e-12);
  for (int t = 0; t < m.num_frames(); ++t) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_LT(angle_between(back.frames[t].rotations[j], m.frames[t].rotations[j]), 1e-9) << t << " " << j;
    }
    EXPECT_LT((back.frames[t].translation - m.frames[t].translation).norm(), 1e-12);
  }
}

TEST(Bvh, ChannelOrderIsHonoured) {
  TempDir dir;
  write_text(dir / "o.bvh",
             "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n"
             " JOINT B\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Yrotation Xrotation Zrotation\n"
             "  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n"
             "1 2 3 10 20 30 40 50 60\n");
  const Motion m = read_biovision(dir / "o.bvh");
  auto R = [](double deg, const Eigen::Vector3d& axis) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis));
  };
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  EXPECT_LT(angle_between(m.frames[0].rotations[0], R(10, X) * R(20, Y) * R(30, Z)), 1e-12);
  EXPECT_LT(angle_between(m.frames[0].rotations[1], R(40, Y) * R(50, X) * R(60, Z)), 1e-12);
  EXPECT_EQ(m.frames[0].translation, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(m.fps, 25.0, 1e-9);
}

TEST(Bvh, SyntaxErrorsNameTheLine) {
  TempDir dir;
  const std::string head = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Yrotation Xrotation\n";
  write_text(dir / "a.bvh", head + " JOINT B\n {\n  OFFSET 0 x 0\n");
  expect_error<InvalidInput>([&] { read_biovision(dir / "a.bvh"); }, {"a.bvh:8:", "'x'"});
  write_text(dir / "b.bvh", head + " Joint B\n");
  expect_error<InvalidInput>([&] { read_biovision(dir / "b.bvh"); }, {"b.bvh:6:", "Joint"});
  write_text(dir / "c.bvh", head + " CHANNELS 3 Zrotation Qrotation Xrotation\n");
  write_text(dir / "c.bvh", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Qrotation Xrotation\n}\n");
  expect_error<InvalidInput>([&] { read_biovision(dir / "c.bvh"); }, {"c.bvh:5:", "Qrotation"});
  const std::string ok = head + "}\nMOTION\nFrames: 3\nFrame Time: 0.1\n";  // MOTION on line 7
  write_text(dir / "d.bvh", ok + "1 2 3\n4 5\n7 8 9\n");
  expect_error<InvalidInput>([&] { read_biovision(dir / "d.bvh"); }, {"d.bvh:11:", "frame 1 has 2 values", "3 channels"});
  write_text(dir / "e.bvh", ok + "1 2 3\n");
  expect_error<InvalidInput>([&] { read_biovision(dir / "e.bvh"); }, {"e.bvh", "1 of 3 frames", "truncated"});
  write_text(dir / "f.bvh", ok + "1 2 3\n1 2 3\n1 2 3\n1 2 3\n");
  expect_error<InvalidInput>([&] { read_biovision(dir / "f.bvh"); }, {"f.bvh:13:", "more data"});
  write_text(dir / "g.bvh", ok + "1 nan 3\n");
  expect_error<InvalidInput>([&] { read_biovision(dir / "g.bvh"); }, {"g.bvh:10:", "NaN"});
  write_text(dir / "h.bvh", head);
  expect_error<InvalidInput>([&] { read_biovision(dir / "h.bvh"); }, {"h.bvh", "ends", "truncated"});
  expect_error<IoError>([&] { read_biovision(dir / "none.bvh"); }, {"none.bvh", "no such file"});
}

// A chain of `depth` joints below the root, each in its own braces.
std::string nested_hierarchy(int depth) {
  std::string text = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n";
  for (int d = 1; d <= depth; ++d) text += "JOINT J" + std::to_string(d) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  for (int d = 0; d <= depth; ++d) text += "}\n";
  return text + "MOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
}

TEST(Bvh, TheFrameTimeDoesNotSetTheMemory) {
  TempDir dir;
  const std::string head = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Yrotation Xrotation\n}\nMOTION\n";
  // Two frames 10^5 s apart: resampled whole at 30 fps, 3 million frames (3.25 GB once; issue 29,
  // defect 12: `animate` without --frames took over 3 GB). A frame time over a second is refused
  // when the file is read, with or without a frame limit.
  write_text(dir / "slow.bvh", head + "Frames: 2\nFrame Time: 100000\n0 0 0\n10 20 30\n");
  MotionSourceOptions o;
  for (int most : {5, 0}) {
    o.max_frames = most;
    expect_error<InvalidInput>([&] { load_motion((dir / "slow.bvh").string(), body(), o); },
                               {"slow.bvh:", "longer than a second"});
  }
  write_text(dir / "second.bvh", head + "Frames: 2\nFrame Time: 1\n0 0 0\n10 20 30\n");
  EXPECT_EQ(load_motion((dir / "second.bvh").string(), body(), o).num_frames(), 31);  // 1 s at 30 fps
  write_text(dir / "many.bvh", head + "Frames: 1e300\nFrame Time: 0.1\n0 0 0\n");
  expect_error<InvalidInput>([&] { read_biovision(dir / "many.bvh"); }, {"many.bvh:", "frames, more than any motion capture has"});
  ClipOptions clip;
  clip.seconds = 1e7;
  expect_error<InvalidInput>([&] { procedural_clip("walk", body().skeleton(), body().joints(Eigen::VectorXd()), clip); },
                             {"more than 10000000 frames"});
}

TEST(Bvh, DeepNestingIsRefusedNotAStackOverflow) {
  TempDir dir;
  write_text(dir / "deep.bvh", nested_hierarchy(100000));  // once a crash in every command that reads mocap
  expect_error<InvalidInput>([&] { read_biovision(dir / "deep.bvh"); }, {"deep.bvh:", "deeper than 256 joints"});
  write_text(dir / "ok.bvh", nested_hierarchy(200));
  EXPECT_EQ(read_biovision(dir / "ok.bvh").skeleton.size(), 201);
}

// Issue 29, defect 18: 10^5 joints under the root took 13.6 s and gave a 789 KB message.
TEST(Bvh, ASkeletonOfMoreThanAThousandJointsIsRefused) {
  TempDir dir;
  std::string wide = "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 0\n";
  for (int k = 0; k < 100000; ++k) wide += "JOINT j" + std::to_string(k) + "\n{\n OFFSET 0 1 0\n CHANNELS 0\n}\n";
  wide += "}\nMOTION\nFrames: 1\nFrame Time: 0.01\n\n";
  write_text(dir / "wide.bvh", wide);
  const std::string message = expect_error<InvalidInput>([&] { read_biovision(dir / "wide.bvh"); },
                                                         {"wide.bvh:", "more than 1000 joints"});
  EXPECT_LT(message.size(), 400u);
}

// Issue 29, defect 15: 100 one-channel joints with two-character values and 10^5 frames (21 MB)
// took 645 MB as poses. Poses beyond 4 times the file and 64 MB are refused before any is made; the
// same hierarchy at a length the bound allows still reads.
TEST(Bvh, PosesBeyondTheMemoryBoundOfTheFileAreRefused) {
  const auto file = [](int frames) {
    std::string text = "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 1 Zrotation\n";
    for (int k = 0; k < 99; ++k) text += "JOINT j" + std::to_string(k) + "\n{\n OFFSET 0 1 0\n CHANNELS 1 Xrotation\n}\n";
    text += "}\nMOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.01\n";
    std::string line;
    for (int k = 0; k < 100; ++k) line += k ? " 0" : "0";
    for (int t = 0; t < frames; ++t) text += line + "\n";
    return text;
  };
  // 30,000 frames: 6 MB of text, 93 MB of poses against a bound of 87 MB.
  expect_error<InvalidInput>([&] { parse_biovision(file(30000), "short.bvh"); },
                             {"short.bvh:", "30000 frames of 100 joints", "MB as poses", "4 times its size"});
  EXPECT_EQ(parse_biovision(file(2000), "short.bvh").num_frames(), 2000);
}

TEST(Bvh, ReadsTheCmuFilesOfBothConventions) {
  TSTN_REQUIRE_SHARED_DATA(data);
  for (const char* name : {"01_01.bvh", "131_03.bvh"}) {
    SCOPED_TRACE(name);
    BiovisionReadOptions options;
    options.metres_per_unit = kCmuUnit;
    const Motion m = read_biovision(data / "mocap" / "cmu" / name, options);
    EXPECT_EQ(m.skeleton.size(), 31);
    EXPECT_NEAR(m.fps, 120.0, 0.01);
    // A CMU thigh is about 7.2 units, 0.41 m.
    const int thigh = std::max(m.skeleton.find("LeftLeg"), m.skeleton.find("LeftKnee"));  // the knee's offset
    ASSERT_GE(thigh, 0);
    EXPECT_NEAR(m.offsets.row(thigh).norm(), 0.41, 0.05);
    // The unit is found from the legs alone.
    EXPECT_EQ(detect_metres_per_unit(read_biovision(data / "mocap" / "cmu" / name)), kCmuUnit);
  }
}

double largest_turn(const Pose& a, const Pose& b) {
  double most = 0.0;
  for (std::size_t j = 0; j < a.rotations.size(); ++j) most = std::max(most, angle_between(a.rotations[j], b.rotations[j]));
  return most * 180.0 / M_PI;
}

TEST(Motion, AReferenceFrameIsFoundOnlyWhereFrameZeroStandsApart) {
  Motion m = small_motion();  // the knee turns 11.5 degrees a frame
  EXPECT_EQ(leading_reference_frame_degrees(m), 0.0);
  Pose held = m.frames.front();
  held.rotations[1] = Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitY()) * held.rotations[1];  // 86 degrees off
  m.frames.insert(m.frames.begin(), held);
  EXPECT_NEAR(leading_reference_frame_degrees(m), 1.5 * 180.0 / M_PI, 1e-6);
  // A large first step in a motion of large steps is the motion's own.
  Motion fast = m;
  for (std::size_t t = 1; t < fast.frames.size(); ++t) {
    fast.frames[t].rotations[2] = Eigen::AngleAxisd(0.5 * static_cast<double>(t), Eigen::Vector3d::UnitZ());
  }
  EXPECT_EQ(leading_reference_frame_degrees(fast), 0.0);
  m.frames.resize(2);  // too short to tell
  EXPECT_EQ(leading_reference_frame_degrees(m), 0.0);
}

// CMU's 01_01 and 01_03 open with a T-pose, and so do the Character Creator files 007_03 to 007_12
// (a rest pose, 90 to 103 degrees from frame 1); its 131 captures and the other 51 Character Creator
// files do not. load_motion drops it unless told to keep it (issue 31, item 9: a vertex jumped 87 cm).
TEST(Bvh, TheCmuTPoseFrameIsFoundAndDropped) {
  TSTN_REQUIRE_SHARED_DATA(data);
  for (const char* name : {"01_01.bvh", "01_03.bvh"}) {
    EXPECT_GT(leading_reference_frame_degrees(read_biovision(data / "mocap" / "cmu" / name)), 20.0) << name;
  }
  for (const char* name : {"131_01.bvh", "131_02.bvh", "131_03.bvh"}) {
    EXPECT_EQ(leading_reference_frame_degrees(read_biovision(data / "mocap" / "cmu" / name)), 0.0) << name;
  }
  int files = 0, subject_7 = 0;
  for (const auto& entry : std::filesystem::directory_iterator(data / "mocap" / "cmu-cc")) {
    if (entry.path().extension() != ".bvh") continue;
    ++files;
    const double degrees = leading_reference_frame_degrees(read_biovision(entry.path()));
    const std::string file = entry.path().filename().string();
    if (file.rfind("007_", 0) == 0 && file >= "007_03") {
      ++subject_7;
      EXPECT_GT(degrees, 20.0) << entry.path();
    } else {
      EXPECT_EQ(degrees, 0.0) << entry.path();
    }
  }
  EXPECT_EQ(files, 61);
  EXPECT_EQ(subject_7, 10);
  const std::string clip = (data / "mocap" / "cmu" / "01_01.bvh").string();
  MotionSourceOptions options;
  options.max_frames = 3;
  const Motion dropped = load_motion(clip, body(), options);
  EXPECT_LT(largest_turn(dropped.frames[0], dropped.frames[1]), 20.0);
  options.keep_reference_frame = true;
  const Motion kept = load_motion(clip, body(), options);
  EXPECT_GT(largest_turn(kept.frames[0], kept.frames[1]), 20.0);
}

TEST(Motion, ResampleKeepsExactSamplesAndInterpolates) {
  const Motion m = small_motion();  // 9 frames at 120 fps
  const Motion r = resample(m, 30.0);
  ASSERT_EQ(r.num_frames(), 3);  // t = 0, 1/30, 2/30 s
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(angle_between(r.frames[k].rotations[1], m.frames[4 * k].rotations[1]), 1e-12);
    EXPECT_LT((r.frames[k].translation - m.frames[4 * k].translation).norm(), 1e-12);
  }
  const Motion up = resample(m, 240.0);
  ASSERT_EQ(up.num_frames(), 17);
  EXPECT_LT((up.frames[1].translation - 0.5 * (m.frames[0].translation + m.frames[1].translation)).norm(), 1e-12);
  EXPECT_THROW(resample(m, 0.0), InvalidInput);
}

// The procedural body's motion, renamed to CMU names: retargeting it back must give the same
// joint positions (the rest poses agree, so every correction is the identity).
TEST(Retarget, MappingASkeletonOntoItselfReproducesThePoses) {
  const Motion clip = procedural_clip("walk", body().skeleton(), body().joints(Eigen::VectorXd()));
  Motion renamed = clip;
  const JointMap& map = test::procedural_to_motionbuilder();
  for (auto& name : renamed.skeleton.names) name = map.at(name);
  EXPECT_EQ(guess_joint_map(body().skeleton(), renamed.skeleton).map, map);
  const JointPositions P = body().joints(Eigen::VectorXd());
  const std::vector<Pose> poses = retarget(renamed, body().skeleton(), P, {});
  ASSERT_EQ(poses.size(), clip.frames.size());
  // Equal up to one vertical shift for the whole clip (the floors are found differently).
  const double shift = poses[0].translation.y() - clip.frames[0].translation.y();
  EXPECT_LT(std::abs(shift), 0.05);
  for (std::size_t t = 0; t < poses.size(); ++t) {
    const JointPositions a = posed_joints(body().skeleton(), P, clip.frames[t]);
    JointPositions b = posed_joints(body().skeleton(), P, poses[t]);
    b.col(1).array() -= shift;
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9) << t;
  }
}

TEST(Retarget, UnmappableMotionNamesTheJointsItCouldNotPlaceAndTheMapFormat) {
  Motion m = small_motion();
  expect_error<InvalidInput>([&] { retarget(m, body().skeleton(), body().joints(Eigen::VectorXd()), {}); },
                             {"no joint of the motion was found for", "l_hip (left thigh)", "r_elbow (right forearm)",
                              "the motion's joints are: root, knee, foot", "--joint-map", "BODY_JOINT SOURCE_JOINT"});
  // A map naming a joint that neither skeleton has is refused with the names there are.
  RetargetOptions options;
  options.joint_map = {{"no_such_joint", "root"}};
  expect_error<InvalidInput>([&] { retarget(m, body().skeleton(), body().joints(Eigen::VectorXd()), options); },
                             {"no_such_joint", "its joints are: pelvis"});
  // Names from files are escaped and cut, and a long list is cut (issue 29, defect 27).
  options.joint_map = {{"l_hip", "\x01\xff" + std::string(200, 'x')}};
  const std::string message = expect_error<InvalidInput>(
      [&] { retarget(m, body().skeleton(), body().joints(Eigen::VectorXd()), options); }, {"\\x01\\xffxxx"});
  EXPECT_EQ(message.find(std::string(100, 'x')), std::string::npos);
  Motion many = m;
  for (int k = 0; k < 500; ++k) {
    many.skeleton.names.push_back("extra" + std::to_string(k));
    many.skeleton.parents.push_back(0);
  }
  const auto joints = static_cast<Eigen::Index>(many.skeleton.size());
  many.offsets.conservativeResize(joints, 3);
  many.offsets.bottomRows(500).setConstant(0.1);
  many.end_sites.resize(static_cast<std::size_t>(joints));
  for (auto& f : many.frames) f.rotations.resize(static_cast<std::size_t>(joints), Eigen::Quaterniond::Identity());
  options.joint_map = {{"l_hip", "missing"}};
  expect_error<InvalidInput>([&] { retarget(many, body().skeleton(), body().joints(Eigen::VectorXd()), options); },
                             {"and 463 more"});
  options.joint_map = {{"l_hip", "missing"}};
  expect_error<InvalidInput>([&] { retarget(m, body().skeleton(), body().joints(Eigen::VectorXd()), options); },
                             {"missing (for l_hip)", "joints of the motion are: root, knee, foot"});
  // Issue 29, defect 26: a map read from a file is named with the line of the bad pair, for a body
  // joint and a motion joint alike.
  const JointMapFile file = parse_joint_map("l_hip root\n\nno_such_joint root\n", "map.txt");
  options.joint_map = file.map;
  options.joint_map_lines = file.lines;
  expect_error<InvalidInput>([&] { retarget(m, body().skeleton(), body().joints(Eigen::VectorXd()), options); },
                             {"map.txt:3", "no_such_joint"});
  const JointMapFile unknown_source = parse_joint_map("l_hip root\nr_hip nowhere\n", "map.txt");
  options.joint_map = unknown_source.map;
  options.joint_map_lines = unknown_source.lines;
  expect_error<InvalidInput>([&] { retarget(m, body().skeleton(), body().joints(Eigen::VectorXd()), options); },
                             {"map.txt:2", "nowhere (for r_hip)", "root, knee, foot"});
}

TEST(Retarget, CmuMocapOnTheProceduralBodyKeepsFeetNearTheGround) {
  TSTN_REQUIRE_SHARED_DATA(data);
  for (const char* name : {"01_01.bvh", "131_02.bvh"}) {
    SCOPED_TRACE(name);
    MotionSourceOptions options;
    options.max_frames = 40;
    options.first_frame = 100;
    const Motion m = load_motion((data / "mocap" / "cmu" / name).string(), body(), options);
    const MeshSequence seq = animate(body(), Eigen::VectorXd(), body_poses(m, body(), Eigen::VectorXd()), 30.0);
    ASSERT_EQ(seq.num_frames(), 40);
    for (const auto& V : seq.frames) {
      EXPECT_GT(V.col(1).minCoeff(), -0.15);  // not sunk into the floor
      EXPECT_LT(V.col(1).minCoeff(), 0.35);   // nor floating (a hop lifts it a little)
      const double height = V.col(1).maxCoeff() - V.col(1).minCoeff();
      EXPECT_GT(height, 1.0);                 // upright
    }
  }
}

TEST(ProceduralClips, EveryClipIsSmoothAndMoves) {
  const JointPositions P = body().joints(Eigen::VectorXd());
  for (const auto& name : procedural_clip_names()) {
    SCOPED_TRACE(name);
    ClipOptions options;
    options.seconds = 3.0;
    const Motion m = procedural_clip(name, body().skeleton(), P, options);
    EXPECT_EQ(m.num_frames(), 90);
    EXPECT_NO_THROW(m.validate());
    double max_step = 0, total = 0;
    int worst = -1;
    for (int t = 1; t < m.num_frames(); ++t) {
      for (int j = 0; j < 21; ++j) {
        const double a = angle_between(m.frames[t].rotations[j], m.frames[t - 1].rotations[j]);
        if (a > max_step) {
          max_step = a;
          worst = j;
        }
        total += a;
      }
    }
    EXPECT_LT(max_step, 0.35) << "joint " << worst;  // no joint turns more than 20 degrees in 1/30 s
    EXPECT_GT(total, 1.0);      // it is not a still pose
    // Deterministic.
    const Motion again = procedural_clip(name, body().skeleton(), P, options);
    EXPECT_EQ(again.frames.back().rotations[13].coeffs(), m.frames.back().rotations[13].coeffs());
  }
  expect_error<InvalidInput>([&] { procedural_clip("moonwalk", body().skeleton(), P); }, {"moonwalk", "walk, run"});
}

TEST(ProceduralClips, WalkMovesForward) {
  const Motion m = procedural_clip("walk", body().skeleton(), body().joints(Eigen::VectorXd()));
  EXPECT_GT(m.frames.back().translation.z(), 1.5);
  Skeleton other = body().skeleton();
  other.names[3] = "neck2";
  EXPECT_THROW(procedural_clip("walk", other, body().joints(Eigen::VectorXd())), InvalidInput);
}

}  // namespace
}  // namespace tstn::geometry
