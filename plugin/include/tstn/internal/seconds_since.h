// Wall time since a steady-clock instant, for the per-frame timings of TransferTimings.
#pragma once

#include <chrono>

namespace tstn::internal {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace tstn::internal
