// What the light front (front.cpp) and the full command line share: running one command with its
// options and exit codes, the commands that need neither libtorch nor the method registry, and
// starting an executable that lies beside this one.
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <filesystem>
#include <iostream>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"

extern char** environ;

namespace tstn::cli {
namespace {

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

}  // namespace

const std::vector<Command>& light_commands() {
  static const std::vector<Command> light = {info_command(),   convert_command(), body_command(),
                                             animate_command(), generate_command(), export_command(), fit_command(),
                                             compare_command(), render_command(),  plot_command()};
  return light;
}

int run_beside(const std::string& executable, const std::vector<std::string>& args, std::ostream& err,
               const std::string& who, const std::string& remedy) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path other = self.parent_path() / executable;
  if (ec || !std::filesystem::exists(other)) {
    err << who << ": error: " << other.string() << " is missing: " << remedy << "\n";
    return kFailure;
  }
  std::cout.flush();
  std::vector<std::string> argv{other.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, other.c_str(), nullptr, nullptr, c.data(), environ) != 0) {
    err << who << ": error: cannot start " << other.string() << "\n";
    return kFailure;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : kFailure;
}

int run_command(const Command& command, const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                const std::function<int()>& hand_off) {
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

  CommandContext context{out, err, args, hand_off};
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
