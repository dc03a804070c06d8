// The benchmark suites without libtorch: evaluation (the metrics' and baselines' speed; the only
// translation unit that includes FLANN, which it measures against) and distributed (training
// processes it starts and times), plus the timing helpers both benchmark units share.
#pragma once

#include <chrono>
#include <string>

#include "command.h"
#include "tstn/geometry/core/median.h"
#include "tstn/geometry/core/timing.h"

namespace tstn::cli {

// What both benchmark translation units time with.
using BenchClock = std::chrono::steady_clock;
using geometry::median;
using geometry::seconds_since;

// The tstn executable beside this one (tstn-bench runs it for `generate` and `train`).
std::string tstn_executable();

// The bench command, run by tstn-bench's main.
Command bench_command();

int evaluation_suite(const po::variables_map& vm, CommandContext& context);
// tstn bench distributed: training steps per second with 1 and 2 local ranks, allreduce time.
int distributed_suite(const po::variables_map& vm, CommandContext& context);
// tstn bench transfer: wall time and peak memory of `tstn transfer` (tstn, npt, dt, cpst) and of
// one `tstn evaluate` column, each run as a child, at the cpu protocol's and the paper's sizes.
int transfer_suite(const po::variables_map& vm, CommandContext& context);
// tstn bench fitting: the template fitted to scans with a known answer (bench_fitting.cpp).
int fitting_suite(const po::variables_map& vm, CommandContext& context);
// tstn bench startup: wall time and peak memory of tstn --version, tstn info and tstn compare.
int startup_suite(const po::variables_map& vm, CommandContext& context);

}  // namespace tstn::cli
