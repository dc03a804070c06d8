#include "tstn/geometry/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>
#include <system_error>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {
namespace {

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  // Cut, so that a long output name (255 bytes is the most a name may have) still has a temporary.
  const std::string name = "." + path.filename().string().substr(0, 200) + ".tmp-" +
                           std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return path.parent_path() / name;
}

// Flushes the file's data to disk so that the rename never exposes an empty file after a crash.
void sync_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

void remove_quietly(const std::filesystem::path& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

// Only a regular file is ever replaced: a rename over a device (/dev/null, run as root), a FIFO or
// a symbolic link would put a regular file in its place.
void require_replaceable(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(path, ec);
  if (!std::filesystem::exists(status) || std::filesystem::is_regular_file(status)) return;
  const char* what = std::filesystem::is_symlink(status)     ? "a symbolic link"
                     : std::filesystem::is_directory(status) ? "a folder"
                                                             : "a device, pipe or socket";
  throw IoError(std::string("cannot write: the output is ") + what + ", which tstn does not replace", {path.string()},
                "name a regular file (or a new name) as the output");
}

// Writes `write`'s output to a new temporary file beside `path` and returns its name.
std::filesystem::path write_temporary(const std::filesystem::path& path, const StreamWriter& write) {
  const ErrorLocation where{path.string()};
  if (path.filename().empty()) throw IoError("not a file name", where);
  const std::filesystem::path folder =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw IoError("cannot write: folder '" + folder.string() + "' does not exist", where,
                  "create the folder first");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError("cannot write: a folder of that name exists", where, "choose a file name");
  }
  require_replaceable(path);
  const std::filesystem::path temporary = temporary_path_for(path);
  try {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw IoError("cannot open a temporary file for writing in '" + folder.string() + "'",
                    where, "check that the folder is writable and the disk is not full");
    }
    write(out);
    out.flush();
    if (!out) throw IoError("writing failed", where, "check free disk space and permissions");
    out.close();
    if (out.fail()) throw IoError("closing the file failed", where, "check free disk space");
  } catch (...) {
    remove_quietly(temporary);
    throw;
  }
  sync_file(temporary);
  return temporary;
}

void rename_into_place(const std::filesystem::path& temporary, const std::filesystem::path& path) {
  std::error_code ec;
  try {
    require_replaceable(path);
  } catch (...) {
    remove_quietly(temporary);
    throw;
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    remove_quietly(temporary);
    throw IoError("cannot rename the temporary file into place: " + ec.message(),
                  {path.string()});
  }
}

}  // namespace

void create_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder, ec)) {
    throw IoError("cannot create the folder" + (ec ? ": " + ec.message() : std::string(": a file is in the way")),
                  {folder.string()}, "choose a writable place for the output");
  }
}

void write_file_atomically(const std::filesystem::path& path, const StreamWriter& write) {
  rename_into_place(write_temporary(path, write), path);
}

AtomicFileSet::~AtomicFileSet() {
  for (const auto& [temporary, target] : pending_) remove_quietly(temporary);
}

void AtomicFileSet::add(const std::filesystem::path& path, const StreamWriter& write) {
  pending_.emplace_back(write_temporary(path, write), path);
}

void AtomicFileSet::commit() {
  std::size_t done = 0;
  try {
    for (; done < pending_.size(); ++done) {
      rename_into_place(pending_[done].first, pending_[done].second);
    }
  } catch (...) {
    // rename_into_place removed the failed temporary; the rest are removed by the destructor.
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(done) + 1);
    throw;
  }
  pending_.clear();
}

}  // namespace tstn::geometry
