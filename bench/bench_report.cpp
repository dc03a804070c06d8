#include "bench_report.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <thread>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/median.h"
#include "tstn/geometry/core/timing.h"
#include "tstn/geometry/core/version.h"

namespace tstn::cli {
namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

}  // namespace

Timing summarize_ms(const std::vector<double>& ms, int warmup) {
  if (ms.empty()) throw Error("no timed runs to summarise");
  Timing t;
  t.median_ms = geometry::median(ms);
  t.min_ms = *std::min_element(ms.begin(), ms.end());
  t.max_ms = *std::max_element(ms.begin(), ms.end());
  t.count = static_cast<int>(ms.size());
  t.warmup = warmup;
  return t;
}

Timing time_ms(int warmup, int repeats, const std::function<void()>& f) {
  for (int k = 0; k < warmup; ++k) f();
  std::vector<double> ms;
  for (int k = 0; k < std::max(1, repeats); ++k) {
    const auto start = std::chrono::steady_clock::now();
    f();
    ms.push_back(1e3 * geometry::seconds_since(start));
  }
  return summarize_ms(ms, warmup);
}

nlohmann::json to_json(const Timing& t) {
  return {{"median_ms", t.median_ms}, {"min_ms", t.min_ms}, {"max_ms", t.max_ms}, {"count", t.count}, {"warmup", t.warmup}};
}

std::string describe(const Timing& t, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << t.median_ms << " ms (median of " << t.count;
  if (t.count > 1) s << ", " << t.min_ms << " to " << t.max_ms;
  s << ")";
  return s.str();
}

Report::Report(std::ostream& out, std::string suite, bool json, int threads) : out_(out), json_(json) {
  root_["suite"] = std::move(suite);
  root_["version"] = std::string(version());
  root_["date"] = utc_now();
  root_["cpu"] = cpu_model();
  root_["cores"] = std::thread::hardware_concurrency();
  if (threads > 0) root_["threads"] = threads;
  root_["figures"] = nlohmann::json::object();
}

void Report::figure(const std::string& key, nlohmann::json value) {
  root_["figures"][nlohmann::json::json_pointer("/" + key)] = std::move(value);
}

void Report::finish() {
  if (json_) out_ << root_.dump(2) << "\n";
  out_.flush();
}

ChildCost run_measured(const std::vector<std::string>& argv) {
  if (argv.empty()) throw Error("nothing to run");
  // The child's own peak: GNU time, a small process, forks it and reports its ru_maxrss to a file.
  // Without GNU time, wait4's figure, which counts the pages this process's fork copied.
  const bool gnu_time = ::access("/usr/bin/time", X_OK) == 0;
  char peak_file[] = "/tmp/tstn-bench-peak-XXXXXX";
  int peak_fd = -1;
  std::vector<std::string> full;
  if (gnu_time) {
    peak_fd = ::mkstemp(peak_file);
    if (peak_fd < 0) throw Error("cannot create a temporary file in /tmp");
    ::close(peak_fd);
    full = {"/usr/bin/time", "-f", "%M", "-o", peak_file};
  }
  full.insert(full.end(), argv.begin(), argv.end());
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) throw Error("cannot open a pipe for " + argv[0]);
  std::vector<char*> args;
  for (const auto& a : full) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::fflush(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("cannot start " + argv[0]);
  if (pid == 0) {
    ::dup2(pipe_fd[1], 1);
    ::dup2(pipe_fd[1], 2);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  ChildCost cost;
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(pipe_fd[0], buffer, sizeof buffer)) > 0) cost.output.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_fd[0]);
  int status = 0;
  struct rusage usage {};
  while (::wait4(pid, &status, 0, &usage) < 0) {
    if (errno != EINTR) throw Error("lost the child " + argv[0]);
  }
  cost.seconds = geometry::seconds_since(start);
  cost.peak_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
  cost.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (gnu_time) {
    std::ifstream in(peak_file);
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty()) last = line;  // "Command exited with non-zero status N" comes first
    }
    try {
      cost.peak_rss_mib = std::stod(last) / 1024.0;
      cost.own_peak = true;
    } catch (const std::exception&) {
    }
    ::unlink(peak_file);
  }
  return cost;
}

ScratchDir::ScratchDir(const std::string& name)
    : path_(std::filesystem::temp_directory_path() / ("tstn-bench-" + name + "-" + std::to_string(::getpid()))) {
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::vector<int> int_list(const std::string& text, const char* option, int minimum) {
  const auto refuse = [&] {
    return InvalidInput(std::string("--") + option + " takes a comma-separated list of integers of " +
                        std::to_string(minimum) + " or more, got '" + text + "'");
  };
  std::vector<int> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    int v = 0;
    try {
      std::size_t used = 0;
      v = std::stoi(item, &used);
      if (used != item.size()) throw refuse();
    } catch (const std::logic_error&) {
      throw refuse();
    }
    if (v < minimum) throw refuse();
    out.push_back(v);
  }
  if (out.empty()) throw refuse();
  return out;
}

double own_memory_mib(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1)) / 1024.0;
  }
  return -1;
}

}  // namespace tstn::cli
