// The tstn executable: a light front. The commands that need neither libtorch nor the method
// registry (info, convert, compare, ...) run here, in a process that loads only the geometry and
// evaluation libraries; every other command, the overview and unknown names are handed to
// tstn-full, the whole command line beside it, by exec (the same process id, so that signals and
// exit codes are the full command line's own).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "command.h"
#include "tstn/geometry/core/version.h"

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty()) {
    const std::string& first = args.front();
    if (first == "--version" || first == "-V") {
      std::cout << "tstn " << tstn::version() << "\n";
      return tstn::cli::kSuccess;
    }
    const auto& light = tstn::cli::light_commands();
    const auto it = std::find_if(light.begin(), light.end(), [&first](const auto& c) { return first == c.name; });
    if (it != light.end()) return tstn::cli::run_command(*it, {args.begin() + 1, args.end()}, std::cout, std::cerr);
  }
  std::error_code ec;
  const std::filesystem::path full = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path() / "tstn-full";
  std::vector<char*> full_argv{const_cast<char*>(full.c_str())};
  for (int i = 1; i < argc; ++i) full_argv.push_back(argv[i]);
  full_argv.push_back(nullptr);
  std::cout.flush();
  if (!ec) execv(full.c_str(), full_argv.data());
  std::cerr << "tstn: error: cannot run " << full.string() << " (" << std::strerror(errno)
            << "), which runs this command: build or install the tstn-full target beside tstn\n";
  return tstn::cli::kFailure;
}
