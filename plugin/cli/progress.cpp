#include "progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace tstn::cli {
namespace {

std::string duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  char buffer[32];
  if (s >= 3600) std::snprintf(buffer, sizeof(buffer), "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else std::snprintf(buffer, sizeof(buffer), "%02ld:%02ld", s / 60, s % 60);
  return buffer;
}

}  // namespace

Progress::Progress(std::ostream& err, std::string what, bool terminal, bool quiet)
    : err_(err), what_(std::move(what)), terminal_(terminal), quiet_(quiet),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

bool Progress::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void Progress::update(std::size_t done, std::size_t total, const std::string& note) {
  if (quiet_) return;
  if (!started_) {
    started_ = true;
    // The rate counts from the constructor, the items from just before this first one (a resumed
    // run starts at its checkpoint's count). Restarting the clock here printed an absurd first rate.
    first_done_ = done > 0 ? done - 1 : 0;
  }
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const bool last = done >= total;
  if (!terminal_ && !last && printed_ && since < 5.0) return;
  if (terminal_ && !last && since < 0.1 && printed_) return;
  last_print_ = now;
  printed_ = true;
  const double rate = elapsed > 0 ? static_cast<double>(done - first_done_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : NAN;
  const double fraction = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  char numbers[96];
  std::snprintf(numbers, sizeof(numbers), "%zu/%zu %5.1f%% %.2f/s elapsed %s eta %s", done, total,
                100.0 * fraction, rate, duration(elapsed).c_str(), duration(eta).c_str());
  if (terminal_) {
    const int width = 28;
    const int filled = static_cast<int>(std::lround(fraction * width));
    err_ << "\r" << what_ << " [" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << numbers;
    if (!note.empty()) err_ << " " << note.substr(0, 30);
    err_ << "\x1b[K" << std::flush;
  } else {
    err_ << what_ << ": " << numbers << (note.empty() ? "" : " (" + note + ")") << "\n";
  }
}

void Progress::finish() {
  if (!quiet_ && terminal_ && printed_) err_ << "\n";
  printed_ = false;
}

}  // namespace tstn::cli
