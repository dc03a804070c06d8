// Where the shipped model is found: $TSTN_MODEL, then data/models beside the build tree (the
// repository's), then the installed share/tstn/models.
#pragma once

#include <filesystem>

namespace tstn::cli {

// The default model file, or an empty path when none is found.
std::filesystem::path default_model_path();

inline constexpr const char* kDefaultModelName = "tstn-procedural.pt";

}  // namespace tstn::cli
