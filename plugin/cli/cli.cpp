#include "cli.h"

#include <algorithm>
#include <sstream>

#include "command.h"
#include "input.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/core/version.h"

namespace tstn::cli {
namespace {

constexpr const char* kBenchCommand = "bench";

void print_overview(std::ostream& out) {
  out << "tstn " << version() << ": transfer a body's shape identity onto a mesh motion sequence\n\n"
      << "usage: tstn <command> [options]\n       tstn --version\n\ncommands:\n";
  auto line = [&out](const std::string& name, const std::string& summary) {
    out << "  " << name << std::string(10 - std::min<std::size_t>(9, name.size()), ' ') << summary << "\n";
  };
  for (const Command& c : commands()) {
    // `bench` is tstn-bench's; it is listed where it always was, before demo.
    if (std::string(c.name) == "demo") line(kBenchCommand, "print speed and memory figures (medians)");
    line(c.name, c.summary);
  }
  out << "\n'tstn <command> --help' describes a command's options.\n";
}

// `tstn bench` runs tstn-bench, the executable beside this one (bench/), so that no other command
// carries benchmark code or links FLANN.
int run_bench_executable(const std::vector<std::string>& args, std::ostream& err) {
  return run_beside("tstn-bench", args, err, "tstn bench", "build the tstn-bench target (cmake --build build)");
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      info_command(), convert_command(), body_command(), animate_command(), generate_command(),
      export_command(), fit_command(), train_command(), transfer_command(), evaluate_command(), compare_command(), render_command(), plot_command(),
      demo_command()};
  return all;
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty()) {
    print_overview(err);
    return kBadArguments;
  }
  const std::string& first = args.front();
  if (first == "--help" || first == "-h" || first == "help") {
    print_overview(out);
    return kSuccess;
  }
  if (first == "--version" || first == "-V") {
    out << "tstn " << version() << "\n";
    return kSuccess;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (first == kBenchCommand) return run_bench_executable(rest, err);
  const auto& all = commands();
  const auto it = std::find_if(all.begin(), all.end(),
                               [&first](const Command& c) { return first == c.name; });
  if (it == all.end()) {
    err << "tstn: error: unknown command '" << first << "'\n\n";
    print_overview(err);
    return kBadArguments;
  }
  return run_command(*it, rest, out, err);
}

}  // namespace tstn::cli
