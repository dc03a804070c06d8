#include "tstn/geometry/io/sequence_io.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cctype>
#include <map>
#include <set>
#include <string>
#include <system_error>

#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "mesh_formats.h"
#include "sequence_archives.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/mesh/validate_mesh.h"

namespace fs = std::filesystem;

namespace tstn::geometry {
namespace {

struct Conversion {
  std::size_t begin = 0;  // position of '%'
  std::size_t end = 0;    // one past the 'd'
  bool zero_pad = false;
  int width = 0;
};

// Finds the single integer conversion of a frame pattern; throws for none, several or others.
Conversion find_conversion(const std::string& pattern) {
  // A frame's name goes on a line of a list file: a newline in it wrote a list that did not read
  // back (issue 29, defect 24).
  if (internal::has_control_characters(pattern)) {
    throw InvalidInput("frame pattern '" + internal::printable(pattern) + "' holds control characters", {},
                       "use a plain file name such as frame_%04d.obj");
  }
  Conversion found;
  int count = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    Conversion c;
    c.begin = i;
    std::size_t j = i + 1;
    if (j < pattern.size() && pattern[j] == '0') {
      c.zero_pad = true;
      ++j;
    }
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) {
      c.width = c.width * 10 + (pattern[j] - '0');
      ++j;
    }
    if (j >= pattern.size() || pattern[j] != 'd' || c.width > 32) {
      throw InvalidInput("frame pattern '" + internal::printable(pattern) + "' has an unsupported conversion", {},
                         "use one integer conversion such as %d or %04d");
    }
    c.end = j + 1;
    found = c;
    ++count;
    i = j;
  }
  if (count != 1) {
    throw InvalidInput("frame pattern '" + internal::printable(pattern) + "' must hold exactly one integer conversion, " +
                           "it holds " + std::to_string(count),
                       {}, "for example frame_%04d.obj");
  }
  return found;
}

std::string unescape_percent(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '%' && i + 1 < text.size() && text[i + 1] == '%') ++i;
  }
  return out;
}

// "frame_2" sorts before "frame_10": digit runs compare as numbers.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i]));
    const bool db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

bool exists_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::vector<fs::path> folder_frames(const fs::path& folder) {
  std::error_code ec;
  if (!fs::exists(folder, ec)) {
    throw IoError("no such folder", {folder.string()},
                  "a sequence is a folder of meshes, a pattern such as frame_%04d.obj, or a "
                  ".txt list");
  }
  if (!fs::is_directory(folder, ec)) {
    throw InvalidInput("is neither a folder, a frame pattern nor a list file", {folder.string()},
                       "a list file ends in .txt or .lst");
  }
  std::vector<fs::path> frames;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && is_mesh_path(entry.path()) && name.front() != '.') {
      frames.push_back(entry.path());
    }
  }
  if (frames.empty()) {
    throw InvalidInput("the folder holds no .obj, .ply, .off or .stl files", {folder.string()});
  }
  std::sort(frames.begin(), frames.end(), [](const fs::path& a, const fs::path& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  return frames;
}

std::vector<fs::path> pattern_frames(const std::string& pattern, int first_index) {
  std::vector<fs::path> frames;
  long index = first_index;
  // A pattern numbered from 1 is as common as one numbered from 0.
  if (first_index == 0 && !exists_file(format_frame_pattern(pattern, 0)) &&
      exists_file(format_frame_pattern(pattern, 1))) {
    index = 1;
  }
  for (;; ++index) {
    const fs::path p = format_frame_pattern(pattern, index);
    if (!exists_file(p)) break;
    frames.push_back(p);
  }
  if (frames.empty()) {
    throw IoError("no file matches the frame pattern (tried " +
                      format_frame_pattern(pattern, first_index) + ")",
                  {pattern}, "check the pattern and the first frame number");
  }
  return frames;
}

std::vector<fs::path> list_frames(const fs::path& list, double& fps) {
  const std::string text = internal::read_file(list);
  internal::LineReader reader(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::vector<fs::path> frames;
  std::map<std::string, long> lines;  // each frame's file, and the line that named it
  const fs::path base = list.parent_path();
  while (reader.next(line)) {
    internal::split_tokens(line, tokens);
    if (tokens.empty()) continue;
    if (tokens[0].front() == '#') {
      // "# fps 60" (or "#fps 60") sets the frame rate.
      std::size_t k = tokens[0] == "#" ? 1 : 0;
      std::string_view key = tokens.size() > k ? tokens[k] : std::string_view();
      if (key.substr(0, 1) == "#") key.remove_prefix(1);
      if (key == "fps") {
        double value = 0;
        if (tokens.size() <= k + 1 || !internal::parse_double(tokens[k + 1], value) ||
            !(value > 0) || !std::isfinite(value)) {
          throw InvalidInput("the fps line needs a positive number", {list.string(),
                             reader.line_number()});
        }
        fps = value;
      }
      continue;
    }
    // A path may contain spaces: take the line without surrounding blanks.
    std::size_t b = 0, e = line.size();
    while (b < e && internal::is_space(line[b])) ++b;
    while (e > b && internal::is_space(line[e - 1])) --e;
    fs::path p(std::string(line.substr(b, e - b)));
    if (p.is_relative()) p = base / p;
    if (!exists_file(p)) {
      ErrorLocation where{list.string(), reader.line_number(),
                          static_cast<long>(frames.size())};
      throw IoError("the listed file '" + p.string() + "' does not exist", where,
                    "paths in a list are relative to the list's folder");
    }
    // A file named twice is read twice: one 100 KB frame listed 10,000 times took 475 MB (issue 29,
    // defect 16). A sequence's frames are distinct files.
    const auto [first, fresh] = lines.emplace(fs::weakly_canonical(p).string(), reader.line_number());
    if (!fresh) {
      throw InvalidInput("the list names '" + internal::printable(p.string()) + "' again (first on line " +
                             std::to_string(first->second) + ")",
                         {list.string(), reader.line_number(), static_cast<long>(frames.size())},
                         "a sequence's frames are distinct files; copy a frame that should repeat");
    }
    frames.push_back(p);
  }
  if (frames.empty()) throw InvalidInput("the list names no frames", {list.string()});
  return frames;
}

// Rethrows a frame's error with the frame index added, keeping its type.
[[noreturn]] void rethrow_with_frame(const Error& e, long frame) {
  ErrorLocation where = e.where();
  where.frame = frame;
  if (dynamic_cast<const IoError*>(&e)) throw IoError(e.reason(), where, e.hint());
  if (dynamic_cast<const ModelError*>(&e)) throw ModelError(e.reason(), where, e.hint());
  throw InvalidInput(e.reason(), where, e.hint());
}

}  // namespace

std::string format_frame_pattern(const std::string& pattern, long index) {
  const Conversion c = find_conversion(pattern);
  std::string number = std::to_string(index);
  if (static_cast<int>(number.size()) < c.width) {
    number.insert(index < 0 && c.zero_pad ? 1 : 0, static_cast<std::size_t>(c.width) - number.size(),
                  c.zero_pad ? '0' : ' ');
  }
  return unescape_percent(pattern.substr(0, c.begin)) + number +
         unescape_percent(pattern.substr(c.end));
}

SequenceSourceKind sequence_source_kind(const std::string& source) {
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (source[i] != '%') continue;
    if (i + 1 < source.size() && source[i + 1] == '%') {
      ++i;
      continue;
    }
    return SequenceSourceKind::kPattern;
  }
  const std::string ext = internal::lower_extension(source);
  if (ext == ".txt" || ext == ".lst") return SequenceSourceKind::kList;
  if (ext == ".npz") return SequenceSourceKind::kNpz;
  if (ext == ".glb") return SequenceSourceKind::kGlb;
  return SequenceSourceKind::kFolder;
}

bool is_sequence_source(const std::string& source) {
  if (sequence_source_kind(source) != SequenceSourceKind::kFolder) return true;
  std::error_code ec;
  return fs::is_directory(source, ec) || !is_mesh_path(source);
}

SequenceFile read_sequence_file(const std::string& source, const SequenceReadOptions& options) {
  if (!(options.fps > 0) || !std::isfinite(options.fps)) {
    throw InvalidInput("the frame rate must be positive, got " + std::to_string(options.fps));
  }
  SequenceFile out;
  out.sequence.fps = options.fps;
  switch (sequence_source_kind(source)) {
    case SequenceSourceKind::kNpz:
      out.sequence = internal::read_npz_sequence(source, options.fps);
      out.frame_paths.assign(out.sequence.frames.size(), source);
      return out;
    case SequenceSourceKind::kGlb:
      throw InvalidInput("tstn writes .glb sequences but does not read them", {source},
                         "give a folder of .obj/.ply/.off/.stl frames, a frame pattern, a .txt list or an .npz");
    case SequenceSourceKind::kFolder: out.frame_paths = folder_frames(source); break;
    case SequenceSourceKind::kPattern:
      out.frame_paths = pattern_frames(source, options.first_index);
      break;
    case SequenceSourceKind::kList: out.frame_paths = list_frames(source, out.sequence.fps); break;
  }
  for (std::size_t t = 0; t < out.frame_paths.size(); ++t) {
    const long frame = static_cast<long>(t);
    const std::string file = out.frame_paths[t].string();
    Mesh mesh;
    try {
      mesh = read_mesh(out.frame_paths[t], options.mesh);
    } catch (const Error& e) {
      rethrow_with_frame(e, frame);
    }
    if (t == 0) {
      out.sequence.F = std::move(mesh.F);
    } else {
      const std::string first = out.frame_paths[0].string();
      if (mesh.V.rows() != out.sequence.num_vertices()) {
        throw InvalidInput("has " + std::to_string(mesh.V.rows()) + " vertices but frame 0 (" +
                               first + ") has " + std::to_string(out.sequence.num_vertices()),
                           {file, -1, frame},
                           "every frame of a sequence must share one connectivity");
      }
      if (mesh.F.rows() != out.sequence.F.rows() || mesh.F != out.sequence.F) {
        Eigen::Index f = 0;
        while (f < std::min(mesh.F.rows(), out.sequence.F.rows()) &&
               mesh.F.row(f) == out.sequence.F.row(f)) {
          ++f;
        }
        throw InvalidInput("its faces differ from frame 0 (" + first + "), first at face " +
                               std::to_string(f) + " (" + std::to_string(mesh.F.rows()) +
                               " faces against " + std::to_string(out.sequence.F.rows()) + ")",
                           {file, -1, frame},
                           "every frame of a sequence must share one connectivity");
      }
    }
    out.sequence.frames.push_back(std::move(mesh.V));
  }
  return out;
}

MeshSequence read_sequence(const std::string& source, const SequenceReadOptions& options) {
  return read_sequence_file(source, options).sequence;
}

namespace {

// Whether `name` is a frame of the printf `pattern` (one integer conversion such as %04d).
bool is_pattern_frame(const std::string& pattern, const std::string& name) {
  const std::size_t percent = pattern.find('%');
  if (percent == std::string::npos) return false;
  std::size_t conversion = percent + 1;
  while (conversion < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[conversion]))) ++conversion;
  if (conversion >= pattern.size()) return false;
  const std::string prefix = pattern.substr(0, percent), suffix = pattern.substr(conversion + 1);
  if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return false;
  }
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    return false;
  }
  return format_frame_pattern(pattern, std::stol(digits)) == name;
}

// The files a later read of the folder or pattern would take as frames, besides `paths`: frames of
// an earlier, longer sequence written the same way (they are removed once the new frames are in),
// and any other mesh file in a folder target (refused before anything is written, naming it).
std::vector<fs::path> stale_frames(SequenceSourceKind kind, const std::string& target, const std::vector<fs::path>& paths,
                                   const SequenceWriteOptions& options) {
  std::vector<fs::path> stale;
  std::error_code ec;
  if (kind == SequenceSourceKind::kPattern) {
    for (long n = options.first_index + static_cast<long>(paths.size());; ++n) {
      const fs::path p = format_frame_pattern(target, n);
      if (!fs::is_regular_file(p, ec)) break;
      stale.push_back(p);
    }
    return stale;
  }
  if (kind != SequenceSourceKind::kFolder || !fs::is_directory(target, ec)) return stale;
  std::set<fs::path> written(paths.begin(), paths.end());
  for (const auto& entry : fs::directory_iterator(target, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || !is_mesh_path(entry.path()) || name.front() == '.' || written.count(entry.path())) {
      continue;
    }
    if (!is_pattern_frame(options.frame_pattern, name)) {
      throw IoError("the folder holds '" + name + "', which a read of the folder would take as a frame", {target},
                    "write the sequence into an empty folder, or remove the other meshes first");
    }
    stale.push_back(entry.path());
  }
  return stale;
}

}  // namespace

namespace {

// An exclusive advisory lock (flock) on a folder, held for the object's life; it writes nothing.
class FolderLock {
 public:
  FolderLock(const fs::path& folder, const std::string& target) {
    fd_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) throw IoError("cannot open the output folder '" + folder.string() + "' to lock it", {target});
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      // NFS turns flock into a byte-range lock, which a folder opened for reading cannot take
      // (EBADF); some FUSE and CIFS mounts have no locks at all. There the writers cannot take
      // turns, and the sequence is written unlocked, as before the lock existed.
      if (errno == EBADF || errno == ENOLCK || errno == EOPNOTSUPP || errno == EINVAL) {
        log::debug("no lock on the output folder ", folder.string(), ": ", std::strerror(errno));
        break;
      }
      const std::string reason = std::strerror(errno);
      ::close(fd_);
      throw IoError("cannot lock the output folder '" + folder.string() + "': " + reason, {target});
    }
  }
  ~FolderLock() { ::close(fd_); }  // closing releases the lock
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// The folders that a write creates, deepest first; removed again, where still empty, when the
// write fails, so that a refused sequence leaves no empty output folder behind. The writer removes
// them while it holds the folder's lock; a writer that waited for the lock makes them again.
class NewFolders {
 public:
  NewFolders(const fs::path& folder, const std::string& target) : folder_(folder), target_(target) {
    std::error_code ec;
    for (fs::path p = folder; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
      made_.push_back(p);
      if (p == p.parent_path()) break;
    }
    make();
  }
  ~NewFolders() { remove(); }
  // Creates the folder (again, when a writer before this one failed and removed it).
  void make() {
    std::error_code ec;
    fs::create_directories(folder_, ec);
    if (ec) {
      remove();
      throw IoError("cannot create the folder '" + folder_.string() + "': " + ec.message(), {target_});
    }
  }
  // rmdir, not fs::remove: it takes only an empty folder, never a file or link that something else
  // put where this write made a folder.
  void remove() {
    for (const fs::path& p : made_) ::rmdir(p.c_str());
    made_.clear();
  }
  void keep() { made_.clear(); }
  NewFolders(const NewFolders&) = delete;
  NewFolders& operator=(const NewFolders&) = delete;

 private:
  fs::path folder_;
  std::string target_;
  std::vector<fs::path> made_;
};

// Formats, validates and commits the frames (and the list file) at once; returns the stale frames
// of an earlier, longer sequence, to remove after the commit.
std::vector<fs::path> commit_frames(SequenceSourceKind kind, const std::string& target, const MeshSequence& sequence,
                                    const std::vector<fs::path>& paths, const SequenceWriteOptions& options,
                                    MeshFormat format) {
  const std::vector<fs::path> stale = stale_frames(kind, target, paths, options);
  AtomicFileSet files;
  for (long t = 0; t < sequence.num_frames(); ++t) {
    const Mesh mesh{sequence.frames[static_cast<std::size_t>(t)], sequence.F};
    const fs::path& path = paths[static_cast<std::size_t>(t)];
    try {
      validate_mesh(mesh, {path.string(), -1, t}, /*warn_degenerate=*/false);
    } catch (const Error& e) {
      rethrow_with_frame(e, t);
    }
    const std::string bytes = internal::format_mesh(mesh, format, options.mesh);
    files.add(path, [&bytes](std::ostream& out) {
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    });
  }
  if (kind == SequenceSourceKind::kList) {
    std::string list = "# tstn mesh sequence\n# fps ";
    internal::append_double(list, sequence.fps);
    list += '\n';
    for (const fs::path& p : paths) list += fs::relative(p, fs::path(target).parent_path().empty()
                                                                ? fs::path(".")
                                                                : fs::path(target).parent_path())
                                                .string() + "\n";
    files.add(target, [&list](std::ostream& out) {
      out.write(list.data(), static_cast<std::streamsize>(list.size()));
    });
  }
  files.commit();
  return stale;
}

}  // namespace

std::vector<fs::path> write_sequence(const std::string& target, const MeshSequence& sequence,
                                     const SequenceWriteOptions& options) {
  if (sequence.frames.empty()) {
    throw InvalidInput("the sequence has no frames to write", {target});
  }
  const SequenceSourceKind kind = sequence_source_kind(target);
  if (kind == SequenceSourceKind::kNpz || kind == SequenceSourceKind::kGlb) {
    if (kind == SequenceSourceKind::kNpz) internal::write_npz_sequence(target, sequence);
    else internal::write_glb_sequence(target, sequence);
    return {fs::path(target)};
  }
  std::vector<fs::path> paths;
  fs::path list_folder;
  for (long t = 0; t < sequence.num_frames(); ++t) {
    const long number = options.first_index + t;
    switch (kind) {
      case SequenceSourceKind::kPattern: paths.emplace_back(format_frame_pattern(target, number)); break;
      case SequenceSourceKind::kFolder:
        paths.push_back(fs::path(target) / format_frame_pattern(options.frame_pattern, number));
        break;
      case SequenceSourceKind::kList:
        // Frames go into a folder named after the list, beside it: walk.txt and walk/frame_0000.ply.
        list_folder = fs::path(target).parent_path() / fs::path(target).stem();
        paths.push_back(list_folder / format_frame_pattern(options.frame_pattern, number));
        break;
      case SequenceSourceKind::kNpz:
      case SequenceSourceKind::kGlb: break;  // written whole above
    }
  }
  const MeshFormat format = mesh_format_from_path(paths.front());
  std::error_code ec;
  const fs::path folder = paths.front().parent_path().empty() ? fs::path(".") : paths.front().parent_path();
  NewFolders made(folder, target);
  // Two writers into one folder take turns, so that it ends with one whole sequence, never frames
  // of both: the lock spans finding the stale frames, the commit and their removal.
  const FolderLock lock(folder, target);
  std::vector<fs::path> stale;
  try {
    made.make();
    stale = commit_frames(kind, target, sequence, paths, options, format);
  } catch (...) {
    made.remove();  // under the lock, so that no other writer is between its make and its commit
    throw;
  }
  made.keep();
  // Frames of an earlier, longer sequence would be read back as this one's continuation.
  for (const fs::path& p : stale) {
    if (!fs::remove(p, ec) && ec) {
      throw IoError("the new frames are written, but an old frame beyond them could not be removed: " + ec.message(),
                    {p.string()}, "remove it, or the sequence reads back longer than written");
    }
  }
  return paths;
}

}  // namespace tstn::geometry
