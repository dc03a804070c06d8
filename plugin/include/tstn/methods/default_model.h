// Where the shipped model is found: $TSTN_MODEL, then the source tree's data/models (a build that
// has not been installed), then the installed share/tstn/models, then share/tstn/models beside the
// running executable's prefix.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace tstn {

// The default model file, or an empty path when none is found.
std::filesystem::path default_model_path();

// The folders searched, in order: the source tree's, the configured installation's, the one beside
// the running executable's prefix, then those added by add_model_folder.
std::vector<std::filesystem::path> model_folders();
// Adds a folder to search last: a host whose executable is not tstn's (the Python module, whose
// executable is python3) names the share/tstn/models of its own installation.
void add_model_folder(const std::filesystem::path& folder);

// Every shipped model file (*.pt) in the first models folder above that exists, sorted by name;
// empty when there is none. $TSTN_MODEL is not a folder and is not listed.
std::vector<std::filesystem::path> shipped_model_paths();

// The body a model was trained on, as a spec ("makehuman:FOLDER") and a decimation, compared by
// what does not depend on where the body's files lie: the kind (procedural, makehuman, smpl), the
// procedural vertex count, and the decimation.
bool same_body(const std::string& spec_a, int decimate_a, const std::string& spec_b, int decimate_b);

// The body a network checkpoint was trained on: its spec ("makehuman:FOLDER") and decimation.
// Throws what reading the checkpoint throws (tstn::IoError, tstn::ModelError).
struct ModelBody {
  std::string spec;
  int decimate = 0;
};
ModelBody model_body(const std::string& checkpoint);

// The checkpoint a network method runs: `model` when it is not empty, else $TSTN_MODEL or, with no
// `body` named, the default model; else the shipped model trained on `body` with `decimate`
// (same_body). Throws tstn::IoError when there is no default model, and tstn::InvalidInput, listing
// the shipped models and their bodies, when none was trained on `body`.
std::string resolve_model(const std::string& model, const std::string& body, int decimate);

inline constexpr const char* kDefaultModelName = "tstn-procedural.pt";

}  // namespace tstn
