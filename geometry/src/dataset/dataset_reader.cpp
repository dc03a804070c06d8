#include "tstn/geometry/dataset/dataset_reader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <string_view>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "tstn/geometry/core/error.h"
#include "dataset_format.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/core/random.h"

namespace fs = std::filesystem;

namespace tstn::geometry {
namespace {

// A read-only memory mapping of a whole file.
class Mapping {
 public:
  explicit Mapping(const fs::path& path) : path_(path) {
    // Not through a link (a dataset's files stay inside its folder), and without blocking on a
    // FIFO, which the regular-file check then refuses.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      throw IoError(errno == ELOOP ? "the dataset file is a symbolic link" : "cannot open the dataset file",
                    {path.string()}, "a dataset's files are regular files inside its folder; regenerate it");
    }
    struct stat st;
    if (::fstat(fd, &st) != 0) {
      ::close(fd);
      throw IoError("cannot stat the dataset file", {path.string()});
    }
    if (!S_ISREG(st.st_mode)) {
      ::close(fd);
      throw IoError("the dataset file is not a regular file (a pipe, device or folder)", {path.string()},
                    "a dataset's files are regular files; regenerate it");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (p == MAP_FAILED) {
        ::close(fd);
        throw IoError("cannot map the dataset file", {path.string()});
      }
      data_ = p;
    }
    ::close(fd);
  }
  ~Mapping() {
    if (data_) ::munmap(data_, size_);
  }
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  const char* bytes() const { return static_cast<const char*>(data_); }
  std::size_t size() const { return size_; }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

std::uint64_t mix(std::uint64_t x) { return splitmix64(x); }

// Issue 29, defect 26: a NaN or infinity in a dataset's vertex file is named with the file and the
// frame, not found later as a mesh or metric error with no file.
void check_finite(const Mapping& file, Eigen::Index vertices, bool sequence) {
  const std::size_t count = file.size() / sizeof(float);
  const std::size_t per_frame = static_cast<std::size_t>(vertices) * 3;
  for (std::size_t k = 0; k < count; ++k) {
    float v;
    std::memcpy(&v, file.bytes() + k * sizeof(float), sizeof v);
    if (!std::isfinite(v)) {
      throw ModelError("vertex " + std::to_string((k % per_frame) / 3) + " has a NaN or infinite coordinate",
                       {file.path().string(), -1, sequence ? static_cast<long>(k / per_frame) : -1},
                       "the dataset is damaged; regenerate it with tstn generate");
    }
  }
}

// What the manifest says of the files: the template's vertex count, and each file's size and
// checksum by its path relative to the folder. Throws tstn::ModelError for a damaged manifest.
struct ManifestFiles {
  Eigen::Index vertices = 0;
  std::map<std::string, std::size_t> sizes;
  std::map<std::string, std::string> checksums;  // relative path -> fnv1a64
};

ManifestFiles read_manifest_files(const fs::path& manifest_path) {
  const std::string mfile = manifest_path.string();
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(internal::read_file(manifest_path));  // read_dataset_spec parsed it once
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(std::string("the manifest is not valid JSON: ") + e.what(), {mfile}, "regenerate the dataset");
  }
  ManifestFiles out;
  try {
    out.vertices = static_cast<Eigen::Index>(
        internal::whole_number(manifest.at("vertices"), "vertices", 3, std::numeric_limits<int32_t>::max(), mfile));
    for (auto it = manifest.at("files").begin(); it != manifest.at("files").end(); ++it) {
      if (!internal::is_dataset_file(it.key())) {
        throw ModelError("the manifest lists the file \"" + internal::printable(it.key().substr(0, 120)) +
                             "\", which is not a dataset file name (faces.i32, rest/NAME.f32, seq/NAME.f32)",
                         {mfile}, "the manifest is damaged or hostile; regenerate the dataset with tstn generate");
      }
      out.sizes[it.key()] = static_cast<std::size_t>(internal::whole_number(
          it.value().at("bytes"), "files." + it.key() + ".bytes", 0, std::numeric_limits<std::int64_t>::max(), mfile));
      out.checksums[it.key()] = it.value().at("fnv1a64").get<std::string>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(std::string("the manifest's vertices or files entry is malformed: ") + e.what(), {mfile});
  } catch (const InvalidInput& e) {  // a number out of range: the dataset is damaged
    throw ModelError(e.reason(), e.where(), e.hint());
  }
  // Every size below divides by a frame's bytes: a template of no vertices is refused here.
  if (out.vertices < 3 || out.vertices > std::numeric_limits<int32_t>::max()) {
    throw ModelError("the manifest says the template has " + std::to_string(out.vertices) + " vertices", {mfile},
                     "the dataset is damaged; regenerate it with tstn generate");
  }
  return out;
}

// The sub-folders themselves must not lead elsewhere.
void check_subfolders(const fs::path& folder) {
  for (const char* sub : {"rest", "seq"}) {
    std::error_code ec;
    const auto status = fs::symlink_status(folder / sub, ec);
    if (fs::exists(status) && !fs::is_directory(status)) {
      throw IoError("is not a folder (a link or a file)", {(folder / sub).string()},
                    "a dataset's rest/ and seq/ are folders inside it; regenerate the dataset");
    }
  }
}

// A file the manifest lists, mapped, of the size it gives.
std::unique_ptr<Mapping> open_checked(const fs::path& folder, const ManifestFiles& files, const std::string& relative) {
  const auto it = files.sizes.find(relative);
  if (it == files.sizes.end()) throw ModelError("the manifest lists no file " + relative, {(folder / "manifest.json").string()});
  auto m = std::make_unique<Mapping>(folder / relative);
  if (m->size() != it->second) {
    throw ModelError("the file has " + std::to_string(m->size()) + " bytes, the manifest says " +
                         std::to_string(it->second), {(folder / relative).string()},
                     "the dataset is damaged or incomplete; regenerate it with tstn generate");
  }
  return m;
}

// faces.i32: #F x 3 int32, every index within the template's vertices.
Faces read_faces(const Mapping& faces, Eigen::Index vertices) {
  if (faces.size() % (3 * sizeof(int32_t)) != 0) throw ModelError("faces.i32 is not #F x 3 int32", {faces.path().string()});
  Faces F(static_cast<Eigen::Index>(faces.size() / (3 * sizeof(int32_t))), 3);
  std::memcpy(F.data(), faces.bytes(), faces.size());
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= vertices)) {
    throw ModelError("a face index is outside the " + std::to_string(vertices) + " vertices", {faces.path().string()});
  }
  return F;
}

}  // namespace

struct DatasetReader::Data {
  fs::path folder;
  DatasetSpec spec;
  Eigen::Index vertices = 0;
  Faces faces;
  std::vector<std::unique_ptr<Mapping>> rests;                  // per identity
  std::map<std::pair<int, int>, std::unique_ptr<Mapping>> seqs;  // (identity, motion)
  std::vector<int> frames;                                      // per motion
  std::vector<std::vector<int>> performers;                      // per motion: identities
  std::vector<std::vector<int>> performed;                       // per identity: motions
  std::map<std::string, std::string> checksums;                  // relative path -> fnv1a64
};

DatasetReader::DatasetReader(const fs::path& folder) : data_(std::make_unique<Data>()) {
  Data& d = *data_;
  d.folder = folder;
  const fs::path manifest_path = folder / "manifest.json";
  if (std::error_code ec; fs::is_symlink(fs::symlink_status(manifest_path, ec))) {
    throw IoError("the dataset's manifest is a symbolic link", {manifest_path.string()},
                  "a dataset's files are regular files inside its folder; regenerate it");
  }
  d.spec = read_dataset_spec(manifest_path);
  ManifestFiles files = read_manifest_files(manifest_path);
  d.vertices = files.vertices;
  check_subfolders(folder);
  d.faces = read_faces(*open_checked(folder, files, "faces.i32"), d.vertices);
  const std::size_t frame_bytes = static_cast<std::size_t>(d.vertices) * 3 * sizeof(float);
  for (const auto& identity : d.spec.identities) {
    d.rests.push_back(open_checked(folder, files, internal::rest_file(identity)));
    if (d.rests.back()->size() != frame_bytes) {
      throw ModelError("the rest mesh is not " + std::to_string(d.vertices) + " x 3 floats", {d.rests.back()->path().string()});
    }
  }
  d.frames.assign(d.spec.motions.size(), -1);
  d.performers.assign(d.spec.motions.size(), {});
  d.performed.assign(d.spec.identities.size(), {});
  for (std::size_t i = 0; i < d.spec.identities.size(); ++i) {
    for (std::size_t m = 0; m < d.spec.motions.size(); ++m) {
      if (!performs(d.spec.identities[i], d.spec.motions[m])) continue;
      auto map = open_checked(folder, files, internal::sequence_file(d.spec.identities[i], d.spec.motions[m]));
      if (map->size() % frame_bytes != 0 || map->size() == 0) {
        throw ModelError("the sequence is not a whole number of frames", {map->path().string()});
      }
      const int count = static_cast<int>(map->size() / frame_bytes);
      if (d.frames[m] >= 0 && d.frames[m] != count) {
        throw ModelError("the sequence has " + std::to_string(count) + " frames, others of this motion " +
                         std::to_string(d.frames[m]), {map->path().string()});
      }
      d.frames[m] = count;
      d.performers[m].push_back(static_cast<int>(i));
      d.performed[i].push_back(static_cast<int>(m));
      d.seqs.emplace(std::make_pair(static_cast<int>(i), static_cast<int>(m)), std::move(map));
    }
  }
  d.checksums = std::move(files.checksums);
}

DatasetReader::~DatasetReader() = default;

const DatasetSpec& DatasetReader::spec() const { return data_->spec; }
Eigen::Index DatasetReader::num_vertices() const { return data_->vertices; }
const Faces& DatasetReader::faces() const { return data_->faces; }
int DatasetReader::num_identities() const { return static_cast<int>(data_->spec.identities.size()); }
int DatasetReader::num_motions() const { return static_cast<int>(data_->spec.motions.size()); }

int DatasetReader::num_frames(int motion) const {
  if (motion < 0 || motion >= num_motions()) throw InvalidInput("motion index " + std::to_string(motion) + " is out of range");
  return data_->frames[static_cast<std::size_t>(motion)];
}

std::vector<int> DatasetReader::identities(Split split) const {
  std::vector<int> out;
  for (int i = 0; i < num_identities(); ++i) {
    if (data_->spec.identities[static_cast<std::size_t>(i)].split == split) out.push_back(i);
  }
  return out;
}

std::vector<int> DatasetReader::motions(Split split) const {
  std::vector<int> out;
  for (int m = 0; m < num_motions(); ++m) {
    if (data_->spec.motions[static_cast<std::size_t>(m)].split == split && data_->frames[static_cast<std::size_t>(m)] > 0) {
      out.push_back(m);
    }
  }
  return out;
}

const std::vector<int>& DatasetReader::performers(int motion) const {
  num_frames(motion);  // the range check
  return data_->performers[static_cast<std::size_t>(motion)];
}

const float* DatasetReader::frames(int identity, int motion, int first_frame, int count) const {
  const auto it = data_->seqs.find({identity, motion});
  if (it == data_->seqs.end()) {
    throw InvalidInput("identity " + std::to_string(identity) + " has no sequence of motion " + std::to_string(motion),
                       {data_->folder.string()}, "identities only perform the motions of their own split (and of those, the ones that list them)");
  }
  const int total = data_->frames[static_cast<std::size_t>(motion)];
  if (first_frame < 0 || count < 1 || first_frame + count > total) {
    throw InvalidInput("frames [" + std::to_string(first_frame) + ", " + std::to_string(first_frame + count) +
                       ") are outside the " + std::to_string(total) + "-frame sequence", {it->second->path().string()});
  }
  return reinterpret_cast<const float*>(it->second->bytes()) +
         static_cast<std::size_t>(first_frame) * static_cast<std::size_t>(data_->vertices) * 3;
}

const float* DatasetReader::rest(int identity) const {
  if (identity < 0 || identity >= num_identities()) throw InvalidInput("identity index " + std::to_string(identity) + " is out of range");
  return reinterpret_cast<const float*>(data_->rests[static_cast<std::size_t>(identity)]->bytes());
}

MeshSequence DatasetReader::sequence(int identity, int motion) const {
  MeshSequence seq;
  seq.F = data_->faces;
  seq.fps = data_->spec.fps;
  const int T = num_frames(motion);
  const float* p = frames(identity, motion, 0, T);
  check_finite(*data_->seqs.at({identity, motion}), data_->vertices, /*sequence=*/true);
  for (int t = 0; t < T; ++t) {
    Vertices V(data_->vertices, 3);
    for (Eigen::Index k = 0; k < V.size(); ++k) V.data()[k] = p[static_cast<std::size_t>(t) * static_cast<std::size_t>(V.size()) + static_cast<std::size_t>(k)];
    seq.frames.push_back(std::move(V));
  }
  return seq;
}

Mesh DatasetReader::rest_mesh(int identity) const {
  const float* p = rest(identity);
  check_finite(*data_->rests[static_cast<std::size_t>(identity)], data_->vertices, /*sequence=*/false);
  Mesh m;
  m.F = data_->faces;
  m.V.resize(data_->vertices, 3);
  for (Eigen::Index k = 0; k < m.V.size(); ++k) m.V.data()[k] = p[k];
  return m;
}

std::vector<WindowIndex> DatasetReader::windows(Split split, const WindowOptions& options) const {
  if (options.length < 1 || options.stride < 1) throw InvalidInput("window length and stride must be positive");
  const std::vector<int> ms = motions(split);
  std::vector<WindowIndex> out;
  for (int s : identities(split)) {
    for (int t : identities(split)) {
      if (s == t && !options.include_same) continue;
      const std::vector<int>& poses = data_->performed[static_cast<std::size_t>(t)];
      for (int m : ms) {
        const auto& who = data_->performers[static_cast<std::size_t>(m)];
        if (std::find(who.begin(), who.end(), s) == who.end() || std::find(who.begin(), who.end(), t) == who.end()) continue;
        const int T = data_->frames[static_cast<std::size_t>(m)];
        for (int f = 0; f + options.length <= T; f += options.stride) {
          WindowIndex w{s, t, m, f, -1, 0};
          if (!options.rest_identity) {
            // The identity's pose: a frame of one of the motions it performs, from a hash of the
            // window and the seed, so that any subset of windows is reproducible on its own.
            std::uint64_t h = mix(options.seed);
            for (int key : {s, t, m, f}) h = mix(h ^ static_cast<std::uint64_t>(key));
            w.identity_motion = poses[static_cast<std::size_t>(h % poses.size())];
            h = mix(h);
            w.identity_frame = static_cast<int>(h % static_cast<std::uint64_t>(data_->frames[static_cast<std::size_t>(w.identity_motion)]));
          }
          out.push_back(w);
        }
      }
    }
  }
  return out;
}

void DatasetReader::verify() const {
  for (const auto& [relative, expected] : data_->checksums) {
    const Mapping file(data_->folder / relative);  // the same checks as every other read
    const std::string_view bytes(file.bytes() ? file.bytes() : "", file.size());
    if (internal::fnv1a64(bytes) != expected) {
      throw ModelError("the file's checksum differs from the manifest's", {(data_->folder / relative).string()},
                       "the dataset is damaged; regenerate it with tstn generate");
    }
    if (relative != "faces.i32") check_finite(file, data_->vertices, relative.rfind("seq/", 0) == 0);
  }
}

}  // namespace tstn::geometry
