// Progress for long commands: a bar with rate and ETA when stderr is a terminal, plain periodic
// lines (at most one every few seconds) when it is not, as in logs and CI.
#pragma once

#include <chrono>
#include <ostream>
#include <string>

namespace tstn::cli {

class Progress {
 public:
  // `terminal` picks the bar; `quiet` prints nothing.
  Progress(std::ostream& err, std::string what, bool terminal, bool quiet = false);
  // Reports `done` of `total` items, with an optional note (the current item).
  void update(std::size_t done, std::size_t total, const std::string& note = "");
  // Ends the bar's line (once; the destructor calls it, so that an error or a warning after the
  // bar starts on a line of its own).
  void finish();
  ~Progress() { finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Whether stderr is a terminal.
  static bool stderr_is_terminal();

 private:
  std::ostream& err_;
  std::string what_;
  bool terminal_;
  bool quiet_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  bool printed_ = false;
  std::size_t first_done_ = 0;  // the count at the first update: a resumed run's rate starts there
  bool started_ = false;
};

}  // namespace tstn::cli
