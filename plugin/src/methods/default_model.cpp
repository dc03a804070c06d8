#include "tstn/methods/default_model.h"

#include <cstdlib>
#include <vector>

namespace tstn {

std::filesystem::path default_model_path() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("TSTN_MODEL")) return env;
  std::error_code ec;
  std::vector<fs::path> candidates = {fs::path(TSTN_SOURCE_MODELS_DIR) / kDefaultModelName,
                                      fs::path(TSTN_INSTALL_MODELS_DIR) / kDefaultModelName};
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "tstn" / "models" / kDefaultModelName);
  for (const fs::path& candidate : candidates) {
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  return {};
}

}  // namespace tstn
