#include "default_model.h"

#include <cstdlib>

namespace tstn::cli {

std::filesystem::path default_model_path() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("TSTN_MODEL")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  // build/plugin/tstn -> repository/data/models; prefix/bin/tstn -> prefix/share/tstn/models.
  for (const fs::path& candidate : {exe.parent_path().parent_path().parent_path() / "data" / "models" / kDefaultModelName,
                                    exe.parent_path().parent_path() / "share" / "tstn" / "models" / kDefaultModelName}) {
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  return {};
}

}  // namespace tstn::cli
