// Atomic file output: write to a temporary file in the target's folder, then rename it over the
// target. A reader never sees a half-written file, and a failed write leaves the old file intact.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <utility>
#include <vector>

namespace tstn::geometry {

using StreamWriter = std::function<void(std::ostream&)>;

// Calls `write` with a binary stream to a temporary file beside `path`, then renames it to `path`.
// Throws tstn::IoError (naming `path`) when the folder is missing or unwritable, or the stream
// fails; rethrows what `write` throws. In every failing case the temporary file is removed.
void write_file_atomically(const std::filesystem::path& path, const StreamWriter& write);

// Creates `folder` and its parents when missing. Throws tstn::IoError naming it when they cannot be
// made (a path under /proc, a file in the way, no permission).
void create_folder(const std::filesystem::path& folder);

// All-or-nothing output of several files (the frames of a sequence): each add() writes a temporary
// file, commit() renames them all into place. Until commit() nothing is visible; if any add() throws
// or the set is destroyed uncommitted, every temporary file is removed and no target is touched.
class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  ~AtomicFileSet();
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  // Same errors as write_file_atomically.
  void add(const std::filesystem::path& path, const StreamWriter& write);
  // Throws tstn::IoError when a rename fails; files renamed before it stay in place.
  void commit();

 private:
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> pending_;  // temp, target
};

}  // namespace tstn::geometry
