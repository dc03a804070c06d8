#include <gtest/gtest.h>

#include <sys/stat.h>

#include "tstn/geometry/core/atomic_file.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::read_text;
using test::TempDir;
using test::write_text;

void write_string(std::ostream& out, const std::string& s) { out << s; }

TEST(AtomicFile, WritesAndReplaces) {
  TempDir dir;
  write_file_atomically(dir / "a.txt", [](std::ostream& o) { write_string(o, "one"); });
  write_file_atomically(dir / "a.txt", [](std::ostream& o) { write_string(o, "two"); });
  EXPECT_EQ(read_text(dir / "a.txt"), "two");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, AFailingWriterLeavesTheOldFileAndNoTemporary) {
  TempDir dir;
  write_text(dir / "a.txt", "precious");
  EXPECT_THROW(write_file_atomically(dir / "a.txt",
                                     [](std::ostream& o) {
                                       write_string(o, "half of it");
                                       throw std::runtime_error("disk on fire");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_text(dir / "a.txt"), "precious");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, AFailingWriterCreatesNothing) {
  TempDir dir;
  EXPECT_THROW(write_file_atomically(dir / "new.txt",
                                     [](std::ostream& o) {
                                       o << "x";
                                       o.setstate(std::ios::badbit);  // a stream error
                                     }),
               IoError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, MissingFolderAndFolderTarget) {
  TempDir dir;
  test::expect_error<IoError>(
      [&] { write_file_atomically(dir / "no" / "a.txt", [](std::ostream&) {}); },
      {"a.txt", "does not exist"});
  std::filesystem::create_directories(dir / "d");
  test::expect_error<IoError>([&] { write_file_atomically(dir / "d", [](std::ostream&) {}); },
                              {"folder of that name"});
}

// Issue 29, defect 4: an output that was a character device or a symbolic link was replaced by a
// regular file (as root against /dev/null, a system device).
TEST(AtomicFile, RefusesToReplaceLinksPipesAndDevices) {
  TempDir dir;
  write_text(dir / "target.txt", "kept");
  std::filesystem::create_symlink(dir / "target.txt", dir / "link.txt");
  test::expect_error<IoError>([&] { write_file_atomically(dir / "link.txt", [](std::ostream& o) { o << "x"; }); },
                              {"link.txt", "symbolic link"});
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.txt"));
  EXPECT_EQ(read_text(dir / "target.txt"), "kept");
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  test::expect_error<IoError>([&] { write_file_atomically(dir / "pipe", [](std::ostream& o) { o << "x"; }); },
                              {"pipe", "device, pipe or socket"});
  EXPECT_TRUE(std::filesystem::is_fifo(dir / "pipe"));
  // No temporary is left behind by either refusal.
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"link.txt", "pipe", "target.txt"}));
}

// Issue 29, defect 28: a 250-character output name failed, since its temporary's name passed 255 bytes.
TEST(AtomicFile, ALongOutputNameStillGetsATemporary) {
  TempDir dir;
  const std::string name(250, 'n');
  write_file_atomically(dir / name, [](std::ostream& o) { o << "long"; });
  EXPECT_EQ(read_text(dir / name), "long");
}

TEST(AtomicFileSet, NothingIsVisibleBeforeCommit) {
  TempDir dir;
  write_text(dir / "b.txt", "old b");
  {
    AtomicFileSet files;
    files.add(dir / "a.txt", [](std::ostream& o) { write_string(o, "new a"); });
    files.add(dir / "b.txt", [](std::ostream& o) { write_string(o, "new b"); });
    EXPECT_FALSE(std::filesystem::exists(dir / "a.txt"));
    EXPECT_EQ(read_text(dir / "b.txt"), "old b");
    // Destroyed uncommitted: everything is rolled back.
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"b.txt"});
  EXPECT_EQ(read_text(dir / "b.txt"), "old b");

  AtomicFileSet files;
  files.add(dir / "a.txt", [](std::ostream& o) { write_string(o, "new a"); });
  files.add(dir / "b.txt", [](std::ostream& o) { write_string(o, "new b"); });
  files.commit();
  EXPECT_EQ(read_text(dir / "a.txt"), "new a");
  EXPECT_EQ(read_text(dir / "b.txt"), "new b");
  EXPECT_EQ(dir.entries().size(), 2u);
}

TEST(AtomicFileSet, AFailedAddKeepsEarlierTargetsUntouched) {
  TempDir dir;
  write_text(dir / "a.txt", "old a");
  {
    AtomicFileSet files;
    files.add(dir / "a.txt", [](std::ostream& o) { write_string(o, "new a"); });
    EXPECT_THROW(files.add(dir / "b.txt", [](std::ostream&) { throw std::runtime_error("x"); }),
                 std::runtime_error);
  }
  EXPECT_EQ(read_text(dir / "a.txt"), "old a");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"});
}

}  // namespace
}  // namespace tstn::geometry
