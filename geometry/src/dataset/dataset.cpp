#include "tstn/geometry/dataset/dataset.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "dataset_format.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/soft_tissue.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/geometry/motion/procedural_clips.h"
#include "tstn/geometry/motion/random_motion.h"

namespace fs = std::filesystem;

namespace tstn::geometry {

namespace internal {

std::string fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof(out), "%016llx", static_cast<unsigned long long>(h));
  return out;
}

namespace {

// The manifest is JSON, which holds UTF-8 only: a name that is not is refused, naming it, rather
// than written altered (the manifest could not regenerate the dataset) or failing inside the writer.
void check_utf8(const std::string& text, const char* what) {
  try {
    (void)nlohmann::json(text).dump();
  } catch (const nlohmann::json::type_error&) {
    throw InvalidInput(std::string(what) + " is not valid UTF-8, which the dataset's JSON manifest needs",
                       {printable(text)}, "rename it");
  }
}

}  // namespace

namespace {

// 1 to `longest` characters of A-Z a-z 0-9 _ - ., not starting with '.'.
bool plain_name(const std::string& name, std::size_t longest) {
  return !name.empty() && name.size() <= longest && name[0] != '.' &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
                  c == '.';
         });
}

}  // namespace

void check_plain_name(const std::string& name, const char* what, const std::string& file) {
  if (!plain_name(name, 96)) {
    throw InvalidInput(std::string(what) + " \"" + printable(name.substr(0, 96)) + (name.size() > 96 ? "..." : "") +
                           "\" is not a plain name",
                       {file}, "names become file names inside the dataset folder: use 1 to 96 of A-Z a-z 0-9 _ - . "
                               "(not starting with .)");
  }
}

namespace {
[[noreturn]] void bad_number(const nlohmann::json& j, const std::string& key, const std::string& expected,
                             const std::string& file) {
  std::string shown = j.dump();
  if (shown.size() > 40) shown = shown.substr(0, 40) + "...";
  throw InvalidInput("the manifest's '" + key + "' is " + printable(shown) + ", expected " + expected, {file},
                     "the manifest is damaged or hand-edited; regenerate the dataset with tstn generate");
}
}  // namespace

std::int64_t whole_number(const nlohmann::json& j, const std::string& key, std::int64_t lo, std::int64_t hi,
                          const std::string& file) {
  const std::string expected = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(hi) || (lo > 0 && v < static_cast<std::uint64_t>(lo))) bad_number(j, key, expected, file);
    return static_cast<std::int64_t>(v);
  }
  if (!j.is_number_integer()) bad_number(j, key, expected, file);
  const auto v = j.get<std::int64_t>();
  if (v < lo || v > hi) bad_number(j, key, expected, file);
  return v;
}

std::uint64_t unsigned_number(const nlohmann::json& j, const std::string& key, const std::string& file) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer() && j.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(j.get<std::int64_t>());
  bad_number(j, key, "a whole number from 0 to 18446744073709551615", file);
}

double finite_number(const nlohmann::json& j, const std::string& key, double lo, double hi, const std::string& file) {
  if (!j.is_number()) bad_number(j, key, "a number", file);
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream range;
    range << "a finite number from " << lo << " to " << hi;
    bad_number(j, key, range.str(), file);
  }
  return v;
}

bool is_dataset_file(const std::string& relative) {
  if (relative == "faces.i32") return true;
  for (const char* folder : {"rest/", "seq/"}) {
    const std::string prefix = folder;
    if (relative.size() > prefix.size() + 4 && relative.compare(0, prefix.size(), prefix) == 0 &&
        relative.compare(relative.size() - 4, 4, ".f32") == 0) {
      // A sequence's stem is IDENTITY_MOTION, two plain names of up to 96 characters each.
      return plain_name(relative.substr(prefix.size(), relative.size() - prefix.size() - 4), 2 * 96 + 1);
    }
  }
  return false;
}

nlohmann::json spec_to_json(const DatasetSpec& spec) {
  check_utf8(spec.body, "the body description");
  for (const auto& i : spec.identities) check_plain_name(i.name, "an identity's name", "");
  for (const auto& m : spec.motions) {
    check_plain_name(m.name, "a motion's name", "");
    check_utf8(m.source, "the motion source");
  }
  // Two sequences may not share a file: identity a_b with motion c, and a with b_c, would.
  std::set<std::string> files;
  for (const auto& i : spec.identities) {
    if (!files.insert(rest_file(i)).second) {
      throw InvalidInput("two identities are named " + i.name, {}, "give every identity its own name");
    }
    for (const auto& m : spec.motions) {
      if (!files.insert(sequence_file(i, m)).second) {
        throw InvalidInput("identity " + i.name + " with motion " + m.name + " names the file " + sequence_file(i, m) +
                               " that another identity and motion name too",
                           {}, "rename one of them (a '_' in a name can do it)");
      }
    }
  }
  nlohmann::ordered_json j;
  j["body"] = spec.body;
  j["decimate"] = spec.decimate;
  j["fps"] = spec.fps;
  j["frames_per_motion"] = spec.frames_per_motion;
  j["dynamics"] = spec.dynamics;
  j["seed"] = spec.seed;
  j["identities"] = nlohmann::ordered_json::array();
  for (const auto& i : spec.identities) {
    j["identities"].push_back({{"name", i.name}, {"split", split_name(i.split)}, {"beta", i.beta}});
  }
  j["motions"] = nlohmann::ordered_json::array();
  for (const auto& m : spec.motions) {
    nlohmann::ordered_json e = {{"name", m.name}, {"split", split_name(m.split)}, {"source", m.source},
                                {"speed", m.speed}, {"first_frame", m.first_frame},
                                {"keep_reference_frame", m.keep_reference_frame}};
    if (!m.performers.empty()) e["performers"] = m.performers;
    j["motions"].push_back(e);
  }
  return nlohmann::json::parse(j.dump());
}

namespace {
Split parse_split(const nlohmann::json& j, const std::string& file, const std::string& where) {
  const std::string s = j.get<std::string>();
  if (s == "train") return Split::kTrain;
  if (s == "validation") return Split::kValidation;
  throw InvalidInput(where + ".split is '" + s + "'", {file}, "use train or validation");
}
}  // namespace

// Frame counts, offsets and decimations: what the Biovision reader allows (10^7 frames).
constexpr std::int64_t kMaxCount = 10000000;
// Shape parameters: every body's sliders and coefficients live within a few units.
constexpr double kMaxBeta = 100;

DatasetSpec spec_from_json(const nlohmann::json& j, const std::string& file) {
  DatasetSpec spec;
  std::string key;
  try {
    key = "body"; spec.body = j.at("body").get<std::string>();
    // Issue 29, defect 20: integers where integers are meant, finite numbers in range.
    key = "decimate"; spec.decimate = static_cast<int>(whole_number(j.at(key), key, 0, kMaxCount, file));
    key = "fps"; spec.fps = finite_number(j.at(key), key, 1e-3, 1e4, file);
    key = "frames_per_motion";
    spec.frames_per_motion = static_cast<int>(whole_number(j.at(key), key, 0, kMaxCount, file));
    key = "dynamics"; spec.dynamics = j.at("dynamics").get<bool>();
    key = "seed"; spec.seed = unsigned_number(j.at(key), key, file);
    key = "identities";
    for (std::size_t k = 0; k < j.at("identities").size(); ++k) {
      key = "identities[" + std::to_string(k) + "]";
      const auto& e = j.at("identities").at(k);
      IdentitySpec i;
      i.name = e.at("name").get<std::string>();
      i.split = parse_split(e.at("split"), file, key);
      const auto& beta = e.at("beta");
      if (!beta.is_array() || beta.size() > 1000) throw InvalidInput(key + ".beta is not a list of numbers", {file});
      for (std::size_t b = 0; b < beta.size(); ++b) {
        i.beta.push_back(finite_number(beta[b], key + ".beta[" + std::to_string(b) + "]", -kMaxBeta, kMaxBeta, file));
      }
      spec.identities.push_back(std::move(i));
    }
    key = "motions";
    for (std::size_t k = 0; k < j.at("motions").size(); ++k) {
      key = "motions[" + std::to_string(k) + "]";
      const auto& e = j.at("motions").at(k);
      MotionSpec m;
      m.name = e.at("name").get<std::string>();
      m.split = parse_split(e.at("split"), file, key);
      m.source = e.at("source").get<std::string>();
      m.speed = finite_number(e.at("speed"), key + ".speed", 1e-3, 1e3, file);
      m.first_frame = static_cast<int>(whole_number(e.at("first_frame"), key + ".first_frame", 0, kMaxCount, file));
      key += ".keep_reference_frame";
      m.keep_reference_frame = !e.contains("keep_reference_frame") || e.at("keep_reference_frame").get<bool>();
      key = "motions[" + std::to_string(k) + "]";
      if (e.contains("performers")) m.performers = e.at("performers").get<std::vector<std::string>>();
      spec.motions.push_back(std::move(m));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput("the manifest's '" + key + "' is missing or malformed (" + e.what() + ")", {file},
                       "regenerate the dataset with tstn generate");
  }
  if (!(spec.fps > 0) || spec.frames_per_motion < 0 || spec.identities.empty() || spec.motions.empty()) {
    throw InvalidInput("the manifest needs a positive fps, a frame count of 0 or more, identities and motions", {file});
  }
  for (const auto& i : spec.identities) check_plain_name(i.name, "an identity's name", file);
  for (const auto& m : spec.motions) check_plain_name(m.name, "a motion's name", file);
  for (const auto& m : spec.motions) {
    for (const auto& name : m.performers) {
      const bool known = std::any_of(spec.identities.begin(), spec.identities.end(),
                                     [&](const IdentitySpec& i) { return i.name == name && i.split == m.split; });
      if (!known) {
        throw InvalidInput("motion " + m.name + " names the performer " + name + ", no identity of its split", {file},
                           "regenerate the dataset with tstn generate");
      }
    }
  }
  return spec;
}

std::string rest_file(const IdentitySpec& identity) { return "rest/" + identity.name + ".f32"; }
std::string sequence_file(const IdentitySpec& identity, const MotionSpec& motion) {
  return "seq/" + identity.name + "_" + motion.name + ".f32";
}

}  // namespace internal

namespace {

// Uniform doubles from the raw engine output, the same with every standard library.
double uniform(std::mt19937_64& g, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(g() >> 11) * 0x1.0p-53;
}

std::vector<double> sample_shape(const std::string& body, std::mt19937_64& g) {
  std::vector<double> beta;
  if (body.rfind("makehuman", 0) == 0) {
    // Adults of either sex, from lean to heavy; offsets from MakeHuman's neutral sliders.
    const double ranges[9][2] = {{-0.5, 0.5}, {-0.12, 0.25}, {-0.35, 0.35}, {-0.35, 0.4}, {-0.3, 0.3},
                                 {-0.25, 0.25}, {-0.3, 0.3}, {-0.3, 0.3}, {-0.3, 0.3}};
    for (const auto& r : ranges) beta.push_back(uniform(g, r[0], r[1]));
  } else {
    for (int k = 0; k < 10; ++k) {
      const bool soft = k == 6 || k == 7;  // belly and chest grow more easily than they shrink
      beta.push_back(soft ? uniform(g, -0.8, 1.8) : uniform(g, -1.5, 1.5));
    }
  }
  return beta;
}


std::string motion_name(const std::string& source) {
  std::string n = fs::path(source).stem().string();
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '-';
  }
  return n;
}

template <typename T>
std::string bytes_of(const T* data, std::size_t count) {
  std::string out(count * sizeof(T), '\0');
  std::memcpy(out.data(), data, out.size());
  return out;
}

std::string float_bytes(const Vertices& V) {
  std::vector<float> f(static_cast<std::size_t>(V.size()));
  for (Eigen::Index i = 0; i < V.size(); ++i) f[static_cast<std::size_t>(i)] = static_cast<float>(V.data()[i]);
  return bytes_of(f.data(), f.size());
}

// SUBJECT_TRIAL from a CMU file name such as 01_01.bvh or 001_01.bvh.
std::pair<int, int> subject_and_trial(const std::string& file) {
  const std::string stem = fs::path(file).stem().string();
  const std::size_t bar = stem.find('_');
  auto number = [](const std::string& s) {
    return !s.empty() && s.size() <= 6 && s.find_first_not_of("0123456789") == std::string::npos ? std::stoi(s) : -1;
  };
  const int subject = bar == std::string::npos ? -1 : number(stem.substr(0, bar));
  const int trial = bar == std::string::npos ? -1 : number(stem.substr(bar + 1));
  if (subject < 0 || trial < 0) {
    throw InvalidInput("the file name does not read SUBJECT_TRIAL.bvh", {file},
                       "name mocap files by CMU subject and trial (01_01.bvh) to split them by subject");
  }
  return {subject, trial};
}

// Motion k of a split is performed by the split's identities k*P ... k*P+P-1, modulo their count.
void assign_performers(DatasetSpec& spec, int per_motion) {
  for (Split split : {Split::kTrain, Split::kValidation}) {
    std::vector<std::string> ids;
    for (const auto& i : spec.identities) {
      if (i.split == split) ids.push_back(i.name);
    }
    if (static_cast<int>(ids.size()) <= per_motion) continue;  // all of them: the list stays empty
    std::size_t k = 0;
    for (auto& m : spec.motions) {
      if (m.split != split) continue;
      for (int p = 0; p < per_motion; ++p) m.performers.push_back(ids[(k * static_cast<std::size_t>(per_motion) + static_cast<std::size_t>(p)) % ids.size()]);
      ++k;
    }
  }
}

// The identities, train00 ... then val00 ..., each with a shape drawn from the body's range.
void add_identities(DatasetSpec& spec, const DatasetPlanOptions& options, std::mt19937_64& g) {
  for (int k = 0; k < options.train_identities + options.validation_identities; ++k) {
    IdentitySpec i;
    const bool train = k < options.train_identities;
    char name[32];
    std::snprintf(name, sizeof(name), "%s%02d", train ? "train" : "val", train ? k : k - options.train_identities);
    i.name = name;
    i.split = train ? Split::kTrain : Split::kValidation;
    i.beta = sample_shape(options.body, g);
    spec.identities.push_back(std::move(i));
  }
}

// The motion sources sorted by kind: procedural clip names, random:SEED motions, and mocap files
// (folders expanded into their .bvh files).
struct MotionSources {
  std::vector<std::string> clips, randoms, files;
};

MotionSources sort_motion_sources(const std::vector<std::string>& given) {
  MotionSources out;
  const auto& names = procedural_clip_names();
  const std::vector<std::string>& sources = given.empty() ? names : given;
  for (const auto& s : sources) {
    if (std::find(names.begin(), names.end(), s) != names.end()) {
      out.clips.push_back(s);
      continue;
    }
    if (random_motion_seed(s)) {
      out.randoms.push_back(s);
      continue;
    }
    std::error_code ec;
    if (fs::is_directory(s, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(s)) {
        if (e.is_regular_file() && internal::lower_extension(e.path()) == ".bvh") found.push_back(e.path().string());
      }
      if (found.empty()) throw InvalidInput("the folder holds no .bvh files", {s});
      out.files.insert(out.files.end(), found.begin(), found.end());
    } else if (const std::string ext = internal::lower_extension(s); ext == ".bvh" || ext == ".npz") {
      out.files.push_back(s);
    } else {
      throw InvalidInput("unknown motion source '" + s + "'", {},
                         "give procedural clip names, random:SEED, .bvh or AMASS .npz files, or folders of .bvh files");
    }
  }
  std::sort(out.files.begin(), out.files.end());
  return out;
}

// The motions of each kind into their splits: a clip trains and its faster form validates; a random
// motion or a file validates one in three, or, with validation subjects, files of those subjects
// validate (one capture once, whatever its naming) and random motions train.
void add_motions(DatasetSpec& spec, const DatasetPlanOptions& options, const MotionSources& sources) {
  for (const auto& c : sources.clips) {
    spec.motions.push_back({c, Split::kTrain, c, 1.0, 0, {}});
    spec.motions.push_back({c + "-fast", Split::kValidation, c, 1.2, static_cast<int>(std::lround(0.5 * options.fps)), {}});
  }
  for (std::size_t k = 0; k < sources.randoms.size(); ++k) {
    std::string name = sources.randoms[k];
    std::replace(name.begin(), name.end(), ':', '-');
    const bool validation = options.validation_subjects.empty() && k % 3 == 1;
    spec.motions.push_back({name, validation ? Split::kValidation : Split::kTrain, sources.randoms[k], 1.0, 0, {}});
  }
  const int skip = static_cast<int>(std::lround(options.skip_seconds * options.fps));
  std::set<std::pair<int, int>> captures;
  for (std::size_t k = 0; k < sources.files.size(); ++k) {
    const std::string& file = sources.files[k];
    Split split = (k % 3 == 1) ? Split::kValidation : Split::kTrain;
    if (!options.validation_subjects.empty()) {
      const auto capture = subject_and_trial(file);
      if (!captures.insert(capture).second) continue;  // the same capture in another convention
      const auto& v = options.validation_subjects;
      split = std::find(v.begin(), v.end(), capture.first) != v.end() ? Split::kValidation : Split::kTrain;
    }
    spec.motions.push_back({motion_name(file), split, file, 1.0, skip, {}, options.keep_reference_frame});
  }
}

}  // namespace

bool performs(const IdentitySpec& identity, const MotionSpec& motion) {
  if (identity.split != motion.split) return false;
  return motion.performers.empty() ||
         std::find(motion.performers.begin(), motion.performers.end(), identity.name) != motion.performers.end();
}

DatasetSpec plan_dataset(const DatasetPlanOptions& options) {
  if (options.train_identities < 1 || options.validation_identities < 0) {
    throw InvalidInput("a dataset needs at least one training identity");
  }
  if (options.frames_per_motion < 0 || !(options.fps > 0)) {
    throw InvalidInput("frames per motion must be 0 (whole files) or more, and fps positive");
  }
  if (options.performers_per_motion < 0) throw InvalidInput("performers per motion must be 0 (all) or more");
  DatasetSpec spec;
  spec.body = options.body;
  spec.decimate = options.decimate;
  spec.fps = options.fps;
  spec.frames_per_motion = options.frames_per_motion;
  spec.dynamics = options.dynamics;
  spec.seed = options.seed;
  std::mt19937_64 g(options.seed);
  add_identities(spec, options, g);
  add_motions(spec, options, sort_motion_sources(options.motions));
  if (options.performers_per_motion > 0) assign_performers(spec, options.performers_per_motion);
  std::map<std::string, int> seen;
  for (auto& m : spec.motions) {
    if (seen[m.name]++) m.name += "-" + std::to_string(seen[m.name]);
  }
  return spec;
}

namespace {

// What replace may remove: only a folder that tstn generate wrote, holding nothing else. Throws
// tstn::IoError naming the first entry that tstn did not write.
void check_replaceable(const fs::path& folder) {
  std::error_code ec;
  const auto status = fs::symlink_status(folder, ec);
  const ErrorLocation where{folder.string()};
  const char* keep = "tstn replaces only a dataset it wrote; choose another --out, or move the folder away yourself";
  if (!fs::is_directory(status)) {
    throw IoError(fs::is_symlink(status) ? "is a link, which tstn does not replace" : "exists and is not a dataset folder",
                  where, keep);
  }
  if (fs::is_empty(folder, ec)) return;  // an empty folder holds nothing to lose
  auto foreign = [&](const fs::path& entry) {
    throw IoError("is not a tstn dataset: it holds '" + entry.lexically_relative(folder).string() +
                      "', which tstn did not write",
                  where, keep);
  };
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    const auto s = e.symlink_status();
    if ((name == "manifest.json" || name == "faces.i32") && fs::is_regular_file(s)) continue;
    if ((name == "rest" || name == "seq") && fs::is_directory(s)) {
      for (const auto& f : fs::directory_iterator(e.path())) {
        if (!fs::is_regular_file(f.symlink_status()) || !internal::is_dataset_file(name + "/" + f.path().filename().string())) {
          foreign(f.path());
        }
      }
      continue;
    }
    foreign(e.path());
  }
  try {
    (void)read_dataset_spec(folder);
  } catch (const Error&) {
    throw IoError("is not a tstn dataset: its manifest.json is missing or not a dataset manifest", where, keep);
  }
}


// A dataset being written into a hidden folder beside its target: files with their checksums, then
// the manifest, then one rename into place. Destroyed unfinished, it removes the partial folder.
class DatasetWriter {
 public:
  explicit DatasetWriter(const fs::path& folder) : folder_(folder) {
    std::error_code ec;
    parent_ = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
    if (!fs::is_directory(parent_, ec)) {
      throw IoError("cannot create the dataset: folder '" + parent_.string() + "' does not exist", {folder.string()});
    }
    partial_ = parent_ / ("." + folder.filename().string() + ".partial-" + std::to_string(::getpid()));
    fs::remove_all(partial_, ec);
    for (const char* sub : {"rest", "seq"}) {
      if (fs::create_directories(partial_ / sub, ec); ec) {
        throw IoError("cannot create the dataset's temporary folder: " + ec.message(), {folder.string()},
                      "check that '" + parent_.string() + "' is a writable folder");
      }
    }
  }
  ~DatasetWriter() {
    std::error_code ec;
    if (!finished_) fs::remove_all(partial_, ec);
  }
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  void put(const std::string& relative, const std::string& bytes) {
    write_file_atomically(partial_ / relative, [&bytes](std::ostream& out) {
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    });
    files_[relative] = {{"bytes", bytes.size()}, {"fnv1a64", internal::fnv1a64(bytes)}};
  }

  // Writes the manifest (with the files' checksums) and moves the folder into place, replacing an
  // existing one.
  void finish(nlohmann::ordered_json manifest) {
    manifest["files"] = files_;
    const std::string text = manifest.dump(1) + "\n";
    write_file_atomically(partial_ / "manifest.json", [&text](std::ostream& out) { out << text; });
    std::error_code ec;
    auto move = [this](const fs::path& from, const fs::path& to) {
      std::error_code error;
      fs::rename(from, to, error);
      if (error) throw IoError("cannot move the finished dataset into place: " + error.message(), {folder_.string()});
    };
    if (fs::exists(fs::symlink_status(folder_, ec))) {
      check_replaceable(folder_);  // again: minutes have passed since generation began
      const fs::path old = parent_ / ("." + folder_.filename().string() + ".old-" + std::to_string(::getpid()));
      move(folder_, old);
      move(partial_, folder_);
      fs::remove_all(old, ec);
    } else {
      move(partial_, folder_);
    }
    finished_ = true;
  }

 private:
  fs::path folder_, parent_, partial_;
  nlohmann::ordered_json files_ = nlohmann::ordered_json::object();
  bool finished_ = false;
};

// One identity performing one motion, with its soft tissue, as float32 frames. Motions are loaded
// once and kept in `motions` by name.
MeshSequence pose_sequence(const DatasetSpec& spec, const MotionSpec& m, const BodyModel& body,
                           const Eigen::VectorXd& beta, const std::optional<SoftTissueModel>& soft,
                           std::map<std::string, Motion>& motions) {
  auto it = motions.find(m.name);
  if (it == motions.end()) {
    MotionSourceOptions o;
    o.fps = spec.fps;
    o.speed = m.speed;
    o.first_frame = m.first_frame;
    o.keep_reference_frame = m.keep_reference_frame;
    o.max_frames = spec.frames_per_motion;
    if (spec.frames_per_motion > 0) o.seconds = (m.first_frame + spec.frames_per_motion) / spec.fps;
    it = motions.emplace(m.name, load_motion(m.source, body, o)).first;
  }
  MeshSequence seq = animate(body, beta, body_poses(it->second, body, beta), spec.fps);
  if (soft) seq = simulate_soft_tissue(*soft, seq);
  return seq;
}

}  // namespace


void generate_dataset(const DatasetSpec& spec, const fs::path& folder, const ProgressCallback& progress,
                      bool replace) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(folder, ec))) {
    if (!replace) throw IoError("the dataset folder exists already", {folder.string()}, "choose another --out or pass --force");
    check_replaceable(folder);
  }
  (void)internal::spec_to_json(spec);  // refuses names the manifest cannot hold, before any work
  const BodyModel::Ptr body = load_body_model(spec.body, spec.decimate);
  DatasetWriter writer(folder);
  const Faces& F = body->faces();
  writer.put("faces.i32", bytes_of(F.data(), static_cast<std::size_t>(F.size())));

  DatasetProgress state;
  for (const auto& i : spec.identities) {
    for (const auto& m : spec.motions) state.total += performs(i, m);
  }
  nlohmann::ordered_json sequences = nlohmann::ordered_json::array();
  std::map<std::string, Motion> motions;
  for (std::size_t ii = 0; ii < spec.identities.size(); ++ii) {
    const IdentitySpec& identity = spec.identities[ii];
    const Eigen::VectorXd beta = Eigen::Map<const Eigen::VectorXd>(identity.beta.data(), static_cast<Eigen::Index>(identity.beta.size()));
    writer.put(internal::rest_file(identity), float_bytes(body->rest_vertices(beta)));
    std::optional<SoftTissueModel> soft;
    if (spec.dynamics) {
      SoftTissueOptions o;
      o.seed = spec.seed + ii;
      soft = soft_tissue_model(*body, beta, o);
    }
    for (const MotionSpec& m : spec.motions) {
      if (!performs(identity, m)) continue;
      state.current = identity.name + " " + m.name;
      if (progress) progress(state);
      const MeshSequence seq = pose_sequence(spec, m, *body, beta, soft, motions);
      std::string bytes;
      bytes.reserve(static_cast<std::size_t>(seq.num_frames() * seq.num_vertices()) * 12);
      for (const auto& V : seq.frames) bytes += float_bytes(V);
      const std::string file = internal::sequence_file(identity, m);
      writer.put(file, bytes);
      sequences.push_back({{"identity", identity.name}, {"motion", m.name}, {"frames", seq.num_frames()}, {"file", file}});
      ++state.done;
      if (progress) progress(state);
    }
  }

  nlohmann::ordered_json manifest;
  manifest["schema"] = internal::kDatasetSchema;
  manifest["spec"] = internal::spec_to_json(spec);
  manifest["vertices"] = body->num_vertices();
  manifest["faces"] = F.rows();
  manifest["body_name"] = body->name();
  manifest["joint_names"] = body->skeleton().names;
  manifest["sequences"] = sequences;
  writer.finish(std::move(manifest));
}

DatasetSpec read_dataset_spec(const fs::path& folder_or_manifest) {
  std::error_code ec;
  const fs::path file = fs::is_directory(folder_or_manifest, ec) ? folder_or_manifest / "manifest.json" : folder_or_manifest;
  return parse_dataset_spec(internal::read_file(file), file.string());
}

DatasetSpec parse_dataset_spec(const std::string& text, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInput("the manifest is not valid JSON", {file, internal::line_of_offset(text, e.byte)},
                       "regenerate the dataset");
  } catch (const nlohmann::json::exception& e) {  // a number out of range, say
    throw InvalidInput(std::string("the manifest is not valid JSON: ") + e.what(), {file}, "regenerate the dataset");
  }
  if (!j.is_object()) throw InvalidInput("the manifest is not a JSON object", {file}, "regenerate the dataset");
  if (!j.contains("schema") || j["schema"] != internal::kDatasetSchema) {
    throw InvalidInput("not a tstn dataset manifest (schema " +
                           (j.contains("schema") ? j["schema"].dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) : "missing") + ")",
                       {file}, std::string("expected ") + internal::kDatasetSchema);
  }
  if (!j.contains("spec")) throw InvalidInput("the manifest has no 'spec'", {file});
  return internal::spec_from_json(j["spec"], file);
}

}  // namespace tstn::geometry
