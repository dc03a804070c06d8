// The tstn executable: everything happens in tstn::cli::run.
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  const std::vector<std::string> args(argv + 1, argv + argc);
  return tstn::cli::run(args, std::cout, std::cerr);
}
