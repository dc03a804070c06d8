#include <gtest/gtest.h>

#include <iterator>
#include <thread>

#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::expect_error;
using test::TempDir;
using test::write_text;

MeshSequence moving_cube(int frames) {
  const Mesh cube = make_cube();
  MeshSequence seq;
  seq.F = cube.F;
  seq.fps = 24.0;
  for (int t = 0; t < frames; ++t) {
    Vertices V = cube.V;
    V.col(0).array() += 0.1 * t;
    V.col(1) *= 1.0 + 0.01 * t;
    seq.push_back(V);
  }
  return seq;
}

void expect_same_frames(const MeshSequence& a, const MeshSequence& b) {
  ASSERT_EQ(a.num_frames(), b.num_frames());
  EXPECT_EQ(a.F, b.F);
  for (std::size_t t = 0; t < a.frames.size(); ++t) EXPECT_EQ(a.frames[t], b.frames[t]) << t;
}

TEST(SequenceIo, SourceKinds) {
  EXPECT_EQ(sequence_source_kind("a/frame_%04d.obj"), SequenceSourceKind::kPattern);
  EXPECT_EQ(sequence_source_kind("a/list.txt"), SequenceSourceKind::kList);
  EXPECT_EQ(sequence_source_kind("a/LIST.LST"), SequenceSourceKind::kList);
  EXPECT_EQ(sequence_source_kind("a/walk"), SequenceSourceKind::kFolder);
  EXPECT_EQ(sequence_source_kind("100%%/walk"), SequenceSourceKind::kFolder);
  EXPECT_TRUE(is_sequence_source("a/walk"));
  EXPECT_FALSE(is_sequence_source("a/walk.obj"));
}

TEST(SequenceIo, FramePatterns) {
  EXPECT_EQ(format_frame_pattern("f_%04d.obj", 7), "f_0007.obj");
  EXPECT_EQ(format_frame_pattern("f_%d.obj", 123), "f_123.obj");
  EXPECT_EQ(format_frame_pattern("f_%3d.obj", 5), "f_  5.obj");
  EXPECT_EQ(format_frame_pattern("100%%/f%02d.ply", 3), "100%/f03.ply");
  expect_error<InvalidInput>([] { format_frame_pattern("f.obj", 1); }, {"exactly one"});
  expect_error<InvalidInput>([] { format_frame_pattern("%d_%d.obj", 1); }, {"holds 2"});
  expect_error<InvalidInput>([] { format_frame_pattern("f_%s.obj", 1); }, {"unsupported"});
}

TEST(SequenceIo, FolderRoundTripInNaturalOrder) {
  TempDir dir;
  const MeshSequence seq = moving_cube(12);
  SequenceWriteOptions options;
  options.frame_pattern = "f%d.obj";  // f2 must come before f10
  const auto paths = write_sequence((dir / "walk").string(), seq, options);
  ASSERT_EQ(paths.size(), 12u);
  EXPECT_EQ(paths[10].filename(), "f10.obj");
  SequenceReadOptions read;
  read.fps = 24.0;
  const SequenceFile back = read_sequence_file((dir / "walk").string(), read);
  expect_same_frames(seq, back.sequence);
  EXPECT_EQ(back.frame_paths[2].filename(), "f2.obj");
  EXPECT_EQ(back.sequence.fps, 24.0);
}

TEST(SequenceIo, PatternRoundTripFromZeroAndFromOne) {
  TempDir dir;
  const MeshSequence seq = moving_cube(5);
  const std::string pattern = (dir / "frame_%04d.off").string();
  write_sequence(pattern, seq);
  expect_same_frames(seq, read_sequence(pattern));
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_0000.off"));

  TempDir one;
  SequenceWriteOptions options;
  options.first_index = 1;
  const std::string pattern1 = (one / "p%d.ply").string();
  write_sequence(pattern1, seq, options);
  EXPECT_FALSE(std::filesystem::exists(one / "p0.ply"));
  expect_same_frames(seq, read_sequence(pattern1));
}

TEST(SequenceIo, ListRoundTripKeepsFps) {
  TempDir dir;
  MeshSequence seq = moving_cube(4);
  seq.fps = 59.94;
  const std::string list = (dir / "walk.txt").string();
  write_sequence(list, seq);
  EXPECT_TRUE(std::filesystem::exists(dir / "walk" / "frame_0003.ply"));
  const MeshSequence back = read_sequence(list);
  expect_same_frames(seq, back);
  EXPECT_EQ(back.fps, 59.94);
}

TEST(SequenceIo, HandWrittenListWithCommentsAndBlankLines) {
  TempDir dir;
  const MeshSequence seq = moving_cube(2);
  write_sequence((dir / "frames").string(), seq);
  write_text(dir / "l.lst", "# my capture\n#fps 50\n\nframes/frame_0001.ply\n  frames/frame_0000.ply  \n");
  const MeshSequence back = read_sequence((dir / "l.lst").string());
  ASSERT_EQ(back.num_frames(), 2);
  EXPECT_EQ(back.frames[0], seq.frames[1]);  // the list's order, not the file names'
  EXPECT_EQ(back.fps, 50.0);
}

// Issue 29, defect 16: a 60 KB list naming one frame 10,000 times took 475 MB to read.
TEST(SequenceIo, AListThatNamesAFileTwiceIsRefused) {
  TempDir dir;
  write_sequence((dir / "frames").string(), moving_cube(2));
  write_text(dir / "l.lst", "frames/frame_0000.ply\nframes/frame_0001.ply\n./frames/../frames/frame_0000.ply\n");
  expect_error<InvalidInput>([&] { read_sequence((dir / "l.lst").string()); },
                             {"l.lst:3", "frame 2", "again (first on line 1)"});
}

TEST(SequenceIo, FramesWithDifferentVertexCountsNameTheFrame) {
  TempDir dir;
  write_sequence((dir / "s").string(), moving_cube(3));
  write_mesh(dir / "s" / "frame_0002.ply", make_icosphere(1));
  expect_error<InvalidInput>([&] { read_sequence((dir / "s").string()); },
                             {"frame_0002.ply", "frame 2", "42 vertices", "frame 0", "8"});
}

TEST(SequenceIo, FramesWithDifferentFacesNameTheFrame) {
  TempDir dir;
  write_sequence((dir / "s").string(), moving_cube(3));
  Mesh flipped = make_cube();
  std::swap(flipped.F(4, 0), flipped.F(4, 1));
  write_mesh(dir / "s" / "frame_0001.ply", flipped);
  expect_error<InvalidInput>([&] { read_sequence((dir / "s").string()); },
                             {"frame_0001.ply", "frame 1", "faces differ", "face 4"});
}

TEST(SequenceIo, BadFrameErrorsCarryTheFrameIndex) {
  TempDir dir;
  write_sequence((dir / "s%d.obj").string(), moving_cube(3));
  write_text(dir / "s1.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  const std::string what = expect_error<InvalidInput>(
      [&] { read_sequence((dir / "s%d.obj").string()); }, {"s1.obj:4:", "frame 1:"});
  EXPECT_FALSE(what.empty());
}

TEST(SequenceIo, MissingSources) {
  TempDir dir;
  expect_error<IoError>([&] { read_sequence((dir / "nope").string()); }, {"nope", "no such folder"});
  expect_error<IoError>([&] { read_sequence((dir / "f%03d.obj").string()); },
                        {"f%03d.obj", "f000.obj"});
  std::filesystem::create_directories(dir / "empty");
  expect_error<InvalidInput>([&] { read_sequence((dir / "empty").string()); }, {"empty", "no .obj"});
  write_text(dir / "l.txt", "# header\nmissing.obj\n");
  expect_error<IoError>([&] { read_sequence((dir / "l.txt").string()); },
                        {"l.txt:2:", "frame 0", "missing.obj", "does not exist"});
  write_text(dir / "fps.txt", "# fps -3\n");
  expect_error<InvalidInput>([&] { read_sequence((dir / "fps.txt").string()); }, {"fps.txt:1:"});
}

TEST(SequenceIo, FailedWriteLeavesNoPartialSequence) {
  TempDir dir;
  MeshSequence seq = moving_cube(6);
  seq.frames[4](3, 0) = std::nan("");  // frame 4 cannot be written
  expect_error<InvalidInput>([&] { write_sequence((dir / "out").string(), seq); },
                             {"frame 4", "NaN"});
  // The folders it made are gone again (they were left empty before); one the user had stays.
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_THROW(write_sequence((dir / "deep" / "er" / "out").string(), seq), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(dir / "deep"));
  std::filesystem::create_directory(dir / "mine");
  EXPECT_THROW(write_sequence((dir / "mine").string(), seq), InvalidInput);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "mine"));
  expect_error<InvalidInput>([&] { write_sequence((dir / "l.txt").string(), seq); }, {"frame 4"});
  EXPECT_FALSE(std::filesystem::exists(dir / "l.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir / "l"));
}

TEST(SequenceIo, FailedRewriteKeepsTheOldFrames) {
  TempDir dir;
  const std::string pattern = (dir / "f%d.obj").string();
  const MeshSequence old = moving_cube(3);
  write_sequence(pattern, old);
  MeshSequence bad = moving_cube(3);
  bad.frames[2].row(0).setConstant(std::numeric_limits<double>::infinity());
  EXPECT_THROW(write_sequence(pattern, bad), InvalidInput);
  expect_same_frames(old, read_sequence(pattern));
  EXPECT_EQ(dir.entries().size(), 3u);  // no temporary files either
}

TEST(SequenceIo, AShorterRewriteLeavesNoStaleFrames) {
  TempDir dir;
  const MeshSequence longer = moving_cube(6), shorter = moving_cube(4);
  // Into a folder: frames 4 and 5 of the old sequence once stayed and read back as frames of the new.
  write_sequence((dir / "out").string(), longer);
  write_sequence((dir / "out").string(), shorter);
  expect_same_frames(shorter, read_sequence((dir / "out").string()));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir / "out"), std::filesystem::directory_iterator()), 4);
  // Through a pattern, likewise.
  const std::string pattern = (dir / "p" / "f_%03d.ply").string();
  std::filesystem::create_directories(dir / "p");
  write_sequence(pattern, longer);
  write_sequence(pattern, shorter);
  expect_same_frames(shorter, read_sequence(pattern));
}

// Issue 29, defect 3: two transfers into one folder at once left frames 0-199 of one and 200-299
// of the other. Writers now take turns, and the folder holds one whole sequence.
TEST(SequenceIo, ConcurrentWritersIntoOneFolderLeaveOneWholeSequence) {
  TempDir dir;
  const MeshSequence a = moving_cube(120), b = moving_cube(80);
  MeshSequence b_shifted = b;
  for (auto& V : b_shifted.frames) V.col(2).array() += 5.0;  // tell b's frames from a's
  for (int round = 0; round < 3; ++round) {
    std::thread first([&] { write_sequence((dir / "out").string(), a); });
    std::thread second([&] { write_sequence((dir / "out").string(), b_shifted); });
    first.join();
    second.join();
    const MeshSequence back = read_sequence((dir / "out").string());
    ASSERT_TRUE(back.num_frames() == 120 || back.num_frames() == 80) << back.num_frames();
    expect_same_frames(back.num_frames() == 120 ? a : b_shifted, back);
  }
}

TEST(SequenceIo, AFolderWithOtherMeshesIsRefusedBeforeWriting) {
  TempDir dir;
  const MeshSequence old = moving_cube(3);
  write_sequence((dir / "out").string(), old);
  write_mesh(dir / "out" / "notes.obj", make_cube());
  expect_error<IoError>([&] { write_sequence((dir / "out").string(), moving_cube(2)); },
                        {"notes.obj", "would take as a frame", "empty folder"});
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "frame_0002.ply"));  // nothing was touched
  EXPECT_EQ(read_mesh(dir / "out" / "frame_0001.ply").V, old.frames[1]);
}

TEST(SequenceIo, PushBackRefusesAMismatchedFrame) {
  MeshSequence seq = moving_cube(2);
  expect_error<InvalidInput>([&] { seq.push_back(Vertices::Zero(5, 3)); },
                             {"frame 2", "5 vertices"});
  EXPECT_EQ(seq.num_frames(), 2);
  EXPECT_THROW(seq.frame(2), InvalidInput);
  EXPECT_EQ(seq.frame(1).V, seq.frames[1]);
}

}  // namespace
}  // namespace tstn::geometry
