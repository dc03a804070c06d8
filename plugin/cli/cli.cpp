#include "cli.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "command.h"
#include "input.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/core/version.h"

extern char** environ;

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

po::options_description full_description(const Command& command,
                                         po::positional_options_description& positional) {
  po::options_description own(std::string("tstn ") + command.name + " " + command.usage +
                              "\n\n" + command.summary + "\n\noptions");
  command.describe(own, positional);
  own.add_options()
      ("help,h", "show this help")
      ("verbose,v", "log debug messages")
      ("quiet,q", "log errors only");
  return own;
}

// `tstn bench` runs tstn-bench, the executable beside this one (bench/), so that no other command
// carries benchmark code or links FLANN.
int run_bench_executable(const std::vector<std::string>& args, std::ostream& err) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path bench = self.parent_path() / "tstn-bench";
  if (ec || !std::filesystem::exists(bench)) {
    err << "tstn bench: error: " << bench.string() << " is missing: build the tstn-bench target (cmake --build build)\n";
    return kFailure;
  }
  std::cout.flush();
  std::vector<std::string> argv{bench.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, bench.c_str(), nullptr, nullptr, c.data(), environ) != 0) {
    err << "tstn bench: error: cannot start " << bench.string() << "\n";
    return kFailure;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : kFailure;
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      info_command(), convert_command(), body_command(), animate_command(), generate_command(),
      export_command(), train_command(), transfer_command(), evaluate_command(), compare_command(), render_command(), plot_command(),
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

int run_command(const Command& command, const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  // Log messages of the library go to this run's error stream.
  log::ScopedSink sink([&err](log::Level lvl, std::string_view message) {
    err << "tstn: ";
    if (lvl >= log::Level::kWarn) err << log::level_name(lvl) << ": ";
    err << message << "\n";
  });
  const log::Level previous_level = log::level();
  struct RestoreLevel {
    log::Level level;
    ~RestoreLevel() { log::set_level(level); }
  } restore{previous_level};
  const Command* it = &command;

  po::positional_options_description positional;
  const po::options_description description = full_description(*it, positional);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(description).positional(positional).run(), vm);
    if (vm.count("help")) {
      out << description << "\n";
      return kSuccess;
    }
    po::notify(vm);
    validate_options(vm);
  } catch (const po::error& e) {
    err << "tstn " << it->name << ": error: " << e.what() << "\n"
        << "usage: tstn " << it->name << " " << it->usage << "\n"
        << "'tstn " << it->name << " --help' lists the options.\n";
    return kBadArguments;
  }
  if (vm.count("verbose") && vm.count("quiet")) {
    err << "tstn " << it->name << ": error: --verbose and --quiet exclude each other\n";
    return kBadArguments;
  }
  if (vm.count("verbose")) log::set_level(log::Level::kDebug);
  if (vm.count("quiet")) log::set_level(log::Level::kError);

  CommandContext context{out, err, args};
  try {
    return it->run(vm, context);
  } catch (const po::error& e) {
    err << "tstn " << it->name << ": error: " << e.what() << "\n";
    return kBadArguments;
  } catch (const Error& e) {
    err << "tstn " << it->name << ": error: " << e.what() << "\n";
    return kFailure;
  } catch (const std::exception& e) {
    err << "tstn " << it->name << ": internal error: " << e.what() << "\n";
    return kFailure;
  }
}

}  // namespace tstn::cli
