// Wall time since a steady-clock instant: the one timer of per-frame timings, training sessions and
// benchmarks.
#pragma once

#include <chrono>

namespace tstn::geometry {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace tstn::geometry
