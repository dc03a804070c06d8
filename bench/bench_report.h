// What every benchmark suite reports through: timings summarised as median, min and max of the
// timed runs (after untimed warm-up runs), printed as text for people or, with --json, as one JSON
// object of the same figures, so that runs can be compared from day to day.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tstn::cli {

struct Timing {
  double median_ms = 0, min_ms = 0, max_ms = 0;
  int count = 0;   // timed runs
  int warmup = 0;  // untimed runs before them
};

// Summarises milliseconds; throws when there are none.
Timing summarize_ms(const std::vector<double>& ms, int warmup);
// Runs `f` `warmup` times untimed, then `repeats` times timed.
Timing time_ms(int warmup, int repeats, const std::function<void()>& f);
nlohmann::json to_json(const Timing& t);
// "12.3 ms (median of 5, 11.0 to 14.2)"
std::string describe(const Timing& t, int precision = 1);

// A suite's output. text() is the human report (discarded under --json); figure() records a value
// under a '/'-separated key; finish() prints the JSON object under --json.
class Report {
 public:
  Report(std::ostream& out, std::string suite, bool json, int threads = 0);
  std::ostream& text() { return json_ ? null_ : out_; }
  void figure(const std::string& key, nlohmann::json value);
  bool json() const { return json_; }
  void finish();

 private:
  std::ostream& out_;
  std::ostream null_{nullptr};
  bool json_;
  nlohmann::json root_;
};

// What a child process cost: wall time and its peak resident memory. With GNU time (/usr/bin/time)
// the peak is the child's own; without it, wait4's ru_maxrss, into which the kernel also counts the
// pages the fork copied from this process before the exec: max(the child's peak, this process's
// anonymous resident size at the fork).
struct ChildCost {
  double seconds = 0;
  double peak_rss_mib = 0;
  bool own_peak = false;  // measured by GNU time
  int status = 0;       // the exit status (-1: killed by a signal)
  std::string output;   // stdout and stderr together
};
// Runs `argv` (argv[0] a path) as a child, waits for it, and measures it.
ChildCost run_measured(const std::vector<std::string>& argv);
// A fresh folder under the system's temporary directory, tstn-bench-NAME-PID, removed with
// everything in it when this goes out of scope.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A comma-separated option value of integers, each at least `minimum`; throws tstn::InvalidInput
// naming --option otherwise.
std::vector<int> int_list(const std::string& text, const char* option, int minimum);

// This process's memory from /proc/self/status, in MiB: "VmRSS" (now), "RssAnon" (its anonymous
// part, what a fork copies) or "VmHWM" (its peak).
double own_memory_mib(const std::string& field);

}  // namespace tstn::cli
