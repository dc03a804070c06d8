// The benchmark suites without libtorch: evaluation (the metrics' and baselines' speed; the only
// translation unit that includes FLANN, which it measures against) and distributed (training
// processes it starts and times), plus the timing helpers both benchmark units share.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

#include "command.h"

namespace tstn::cli {

// What both benchmark translation units time with.
using BenchClock = std::chrono::steady_clock;

inline double seconds_since(BenchClock::time_point t) {
  return std::chrono::duration<double>(BenchClock::now() - t).count();
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int evaluation_suite(const po::variables_map& vm, CommandContext& context);
// tstn bench distributed: training steps per second with 1 and 2 local ranks, allreduce time.
int distributed_suite(const po::variables_map& vm, CommandContext& context);

}  // namespace tstn::cli
