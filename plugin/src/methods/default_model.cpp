#include "tstn/methods/default_model.h"

#include <algorithm>
#include <cstdlib>
#include <utility>

#include <vector>

#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/core/error.h"

namespace tstn {

namespace fs = std::filesystem;

namespace {

std::vector<fs::path>& added_folders() {
  static std::vector<fs::path> folders;
  return folders;
}

}  // namespace

std::vector<fs::path> model_folders() {
  std::vector<fs::path> folders = {fs::path(TSTN_SOURCE_MODELS_DIR), fs::path(TSTN_INSTALL_MODELS_DIR)};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) folders.push_back(exe.parent_path().parent_path() / "share" / "tstn" / "models");
  folders.insert(folders.end(), added_folders().begin(), added_folders().end());
  return folders;
}

void add_model_folder(const fs::path& folder) { added_folders().push_back(folder); }

namespace {

// "procedural" -> ("procedural", "2000") (its default resolution), "procedural:3000" -> ("procedural",
// "3000"); "makehuman:/a/b" -> ("makehuman", "").
std::pair<std::string, std::string> body_key(const std::string& spec) {
  const std::size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (kind != "procedural") return {kind, ""};
  return {kind, colon == std::string::npos ? std::to_string(geometry::ProceduralBodyOptions{}.target_vertices)
                                           : spec.substr(colon + 1)};
}

}  // namespace

fs::path default_model_path() {
  if (const char* env = std::getenv("TSTN_MODEL")) return env;
  std::error_code ec;
  for (const fs::path& folder : model_folders()) {
    if (fs::is_regular_file(folder / kDefaultModelName, ec)) return folder / kDefaultModelName;
  }
  return {};
}

std::vector<fs::path> shipped_model_paths() {
  std::error_code ec;
  for (const fs::path& folder : model_folders()) {
    if (!fs::is_directory(folder, ec)) continue;
    std::vector<fs::path> models;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      if (entry.path().extension() == ".pt" && entry.is_regular_file(ec)) models.push_back(entry.path());
    }
    std::sort(models.begin(), models.end());
    if (!models.empty()) return models;
  }
  return {};
}

bool same_body(const std::string& spec_a, int decimate_a, const std::string& spec_b, int decimate_b) {
  return body_key(spec_a) == body_key(spec_b) && decimate_a == decimate_b;
}

std::string resolve_model(const std::string& model, const std::string& body, int decimate) {
  if (!model.empty()) return model;
  if (std::getenv("TSTN_MODEL") || body.empty()) {
    const std::string path = default_model_path().string();
    if (path.empty()) {
      throw IoError("no model was given and the shipped one was not found",
                    {std::string("data/models/") + kDefaultModelName}, "pass --model, set TSTN_MODEL, or train one (see the README)");
    }
    return path;
  }
  std::string shipped;
  for (const auto& path : shipped_model_paths()) {
    const ModelBody trained = model_body(path.string());
    if (same_body(trained.spec, trained.decimate, body, decimate)) return path.string();
    shipped += "\n  " + path.filename().string() + ": --body " + trained.spec +
               (trained.decimate > 0 ? " --decimate " + std::to_string(trained.decimate) : "");
  }
  const std::string named = body + (decimate > 0 ? ", decimated to " + std::to_string(decimate) + " vertices" : "");
  throw InvalidInput("no shipped model was trained on the body " + named +
                         (shipped.empty() ? "; no shipped model was found" : "; the shipped models are:" + shipped),
                     {}, "pass that body and --decimate, --model FILE, or train one for this body (see the README)");
}

}  // namespace tstn
