// tstn train --nproc W: starts W local workers of this executable, one per rank, with a fresh
// FileStore rendezvous, and waits for them. If one fails, the others are stopped and the launcher
// exits non-zero naming it.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace tstn::cli {

// args  the worker's arguments after the program name ("train", ...), without --nproc.
// Returns the exit code: 0 when every worker succeeded, else the first failure's code (or 1).
int launch_local_workers(int nproc, const std::vector<std::string>& args, std::ostream& err);

}  // namespace tstn::cli
