#include "launcher.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <random>

#include "cli.h"
#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"

extern char** environ;

namespace tstn::cli {

int launch_local_workers(int nproc, const std::vector<std::string>& args, std::ostream& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw IoError("cannot find this executable to start the workers (/proc/self/exe)");
  // A fresh rendezvous file: c10d's FileStore must not find an earlier run's.
  std::random_device random;
  const fs::path folder = fs::temp_directory_path() / ("tstn-rendezvous-" + std::to_string(getpid()) + "-" +
                                                       std::to_string(random()));
  geometry::create_folder(folder);
  const std::string store = "file:" + (folder / "store").string();
  std::vector<pid_t> pids;
  for (int rank = 0; rank < nproc; ++rank) {
    std::vector<std::string> argv{exe.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    for (const std::string& extra : {std::string("--world-size"), std::to_string(nproc), std::string("--rank"),
                                     std::to_string(rank), std::string("--rendezvous"), store}) {
      argv.push_back(extra);
    }
    if (rank > 0) argv.push_back("-q");  // one progress bar and log: rank 0's
    std::vector<char*> c;
    for (auto& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, c.data(), environ) != 0) {
      for (pid_t p : pids) kill(p, SIGTERM);
      throw IoError(std::string("cannot start worker ") + std::to_string(rank) + ": " + std::strerror(errno));
    }
    pids.push_back(pid);
  }
  int result = kSuccess;
  std::size_t running = pids.size();
  while (running > 0) {
    int status = 0;
    const pid_t done = waitpid(-1, &status, 0);
    if (done < 0) break;
    --running;
    int rank = 0;
    for (std::size_t i = 0; i < pids.size(); ++i) {
      if (pids[i] == done) rank = static_cast<int>(i);
    }
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok && result == kSuccess) {
      result = WIFEXITED(status) ? WEXITSTATUS(status) : kFailure;
      err << "tstn train: worker " << rank << " "
          << (WIFEXITED(status) ? "exited with code " + std::to_string(WEXITSTATUS(status))
                                : "was killed by signal " + std::to_string(WTERMSIG(status)))
          << "; stopping the others\n";
      for (std::size_t i = 0; i < pids.size(); ++i) {
        if (pids[i] != done) kill(pids[i], SIGTERM);
      }
    }
  }
  fs::remove_all(folder, ec);
  return result;
}

}  // namespace tstn::cli
