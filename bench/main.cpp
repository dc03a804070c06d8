// tstn-bench: the benchmark suites as an executable of their own, so that the library and the other
// commands of tstn carry no benchmark code and do not link FLANN. `tstn bench ...` runs it.
#include <iostream>
#include <string>
#include <vector>

#include "bench_suites.h"
#include "cli.h"

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  const std::vector<std::string> args(argv + 1, argv + argc);
  return tstn::cli::run_command(tstn::cli::bench_command(), args, std::cout, std::cerr);
}
