#include "tstn/geometry/core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

#include "tstn/geometry/core/error.h"

namespace tstn::log {
namespace {

void stderr_sink(Level lvl, std::string_view message) {
  if (lvl >= Level::kWarn) {
    std::fprintf(stderr, "tstn: %s: %.*s\n", std::string(level_name(lvl)).c_str(),
                 static_cast<int>(message.size()), message.data());
  } else {
    std::fprintf(stderr, "tstn: %.*s\n", static_cast<int>(message.size()), message.data());
  }
}

struct State {
  std::mutex mutex;
  Sink sink = stderr_sink;
  std::atomic<Level> level{Level::kInfo};
};

State& state() {
  static State s;
  return s;
}

}  // namespace

void set_level(Level lvl) { state().level = lvl; }
Level level() { return state().level; }

Sink set_sink(Sink sink) {
  std::lock_guard<std::mutex> lock(state().mutex);
  Sink previous = std::move(state().sink);
  state().sink = std::move(sink);
  return previous;
}

bool enabled(Level lvl) { return lvl != Level::kOff && lvl >= state().level.load(); }

void write(Level lvl, std::string_view message) {
  if (!enabled(lvl)) return;
  std::lock_guard<std::mutex> lock(state().mutex);
  if (state().sink) state().sink(lvl, message);
}

std::string_view level_name(Level lvl) {
  switch (lvl) {
    case Level::kTrace: return "trace";
    case Level::kDebug: return "debug";
    case Level::kInfo: return "info";
    case Level::kWarn: return "warning";
    case Level::kError: return "error";
    case Level::kOff: return "off";
  }
  return "?";
}

Level parse_level(std::string_view name) {
  if (name == "trace") return Level::kTrace;
  if (name == "debug") return Level::kDebug;
  if (name == "info") return Level::kInfo;
  if (name == "warn" || name == "warning") return Level::kWarn;
  if (name == "error") return Level::kError;
  if (name == "off") return Level::kOff;
  throw InvalidInput("unknown log level '" + std::string(name) + "'",
                     {}, "use one of trace, debug, info, warn, error, off");
}

}  // namespace tstn::log
