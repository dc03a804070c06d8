// tstn bench evaluation: the metrics' and baselines' speed (its own translation unit, the only one
// that includes FLANN, which it measures against).
#pragma once

#include "command.h"

namespace tstn::cli {

int evaluation_suite(const po::variables_map& vm, CommandContext& context);

}  // namespace tstn::cli
