// Where the shipped model is found: $TSTN_MODEL, then the source tree's data/models (a build that
// has not been installed), then the installed share/tstn/models, then share/tstn/models beside the
// running executable's prefix.
#pragma once

#include <filesystem>

namespace tstn {

// The default model file, or an empty path when none is found.
std::filesystem::path default_model_path();

inline constexpr const char* kDefaultModelName = "tstn-procedural.pt";

}  // namespace tstn
