// The one logging facade of tstn. Library code never prints: it logs here, and the host (the CLI, a
// CGAL or PCL pipeline, a test) decides where messages go by installing a sink.
#pragma once

#include <functional>
#include <sstream>
#include <string>
#include <string_view>

namespace tstn::log {

enum class Level { kTrace = 0, kDebug, kInfo, kWarn, kError, kOff };

// Receives every message at or above the current level. Called under a lock, so it need not be
// thread-safe itself, but it must not log.
using Sink = std::function<void(Level, std::string_view message)>;

// The default sink writes "tstn: warning: ..." lines to stderr; the default level is kInfo.
void set_level(Level level);
Level level();
// Installs a sink and returns the previous one. An empty sink discards messages.
Sink set_sink(Sink sink);
bool enabled(Level level);
void write(Level level, std::string_view message);

std::string_view level_name(Level level);
// Parses "trace", "debug", "info", "warn", "error" or "off"; throws tstn::InvalidInput otherwise.
Level parse_level(std::string_view name);

// Builds the message only when the level is enabled: tstn::log::warn("read ", n, " faces").
template <typename... Args>
void message(Level lvl, const Args&... args) {
  if (!enabled(lvl)) return;
  std::ostringstream os;
  (os << ... << args);
  write(lvl, os.str());
}
template <typename... Args> void trace(const Args&... a) { message(Level::kTrace, a...); }
template <typename... Args> void debug(const Args&... a) { message(Level::kDebug, a...); }
template <typename... Args> void info(const Args&... a) { message(Level::kInfo, a...); }
template <typename... Args> void warn(const Args&... a) { message(Level::kWarn, a...); }
template <typename... Args> void error(const Args&... a) { message(Level::kError, a...); }

// Installs a sink for the lifetime of the object and restores the previous one after; for tests
// and hosts that capture messages in a scope.
class ScopedSink {
 public:
  explicit ScopedSink(Sink sink) : previous_(set_sink(std::move(sink))) {}
  ~ScopedSink() { set_sink(std::move(previous_)); }
  ScopedSink(const ScopedSink&) = delete;
  ScopedSink& operator=(const ScopedSink&) = delete;

 private:
  Sink previous_;
};

}  // namespace tstn::log
