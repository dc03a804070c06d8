// The tstn executable: a light front. The commands that need no libtorch (info, convert, compare,
// ...) run here, in a process that loads only the geometry and evaluation libraries, and so does a
// transfer by any method but the networks, with a registry whose network methods are left out
// (network_unavailable.cpp): a transfer that names a network is handed on once its options are read.
// Every other command, the overview and unknown names are handed to tstn-full, the whole command
// line beside it, by exec (the same process id, so that signals and exit codes are the full command
// line's own).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "command.h"
#include "tstn/geometry/core/version.h"

namespace {

// Replaces this process with tstn-full, beside it, on the same arguments; returns only when that fails.
int exec_full(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path full = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path() / "tstn-full";
  std::vector<char*> full_argv{const_cast<char*>(full.c_str())};
  for (int i = 1; i < argc; ++i) full_argv.push_back(argv[i]);
  full_argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  if (!ec) execv(full.c_str(), full_argv.data());
  std::cerr << "tstn: error: cannot run " << full.string() << " (" << std::strerror(errno)
            << "), which runs this command: build or install the tstn-full target beside tstn\n";
  return tstn::cli::kFailure;
}

}  // namespace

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
    if (first == "transfer") {
      return tstn::cli::run_command(tstn::cli::transfer_command(), {args.begin() + 1, args.end()}, std::cout, std::cerr,
                                    [argc, argv] { return exec_full(argc, argv); });
    }
  }
  return exec_full(argc, argv);
}
