#include "cli.h"

#include <algorithm>
#include <sstream>

#include "command.h"
#include "tstn/error.h"
#include "tstn/log.h"
#include "tstn/plugin/version.h"

namespace tstn::cli {
namespace {

void print_overview(std::ostream& out) {
  out << "tstn " << version() << ": transfer a body's shape identity onto a mesh motion sequence\n\n"
      << "usage: tstn <command> [options]\n       tstn --version\n\ncommands:\n";
  for (const Command& c : commands()) {
    out << "  " << c.name << std::string(10 - std::min<std::size_t>(9, std::string(c.name).size()), ' ')
        << c.summary << "\n";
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

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      info_command(), convert_command(), body_command(), animate_command(), generate_command(),
      export_command(), train_command(), transfer_command(), evaluate_command(), compare_command(), render_command(), plot_command(),
      bench_command(), demo_command()};
  return all;
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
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
  const auto& all = commands();
  const auto it = std::find_if(all.begin(), all.end(),
                               [&first](const Command& c) { return first == c.name; });
  if (it == all.end()) {
    err << "tstn: error: unknown command '" << first << "'\n\n";
    print_overview(err);
    return kBadArguments;
  }

  po::positional_options_description positional;
  const po::options_description description = full_description(*it, positional);
  po::variables_map vm;
  try {
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    po::store(po::command_line_parser(rest).options(description).positional(positional).run(), vm);
    if (vm.count("help")) {
      out << description << "\n";
      return kSuccess;
    }
    po::notify(vm);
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

  CommandContext context{out, err, std::vector<std::string>(args.begin() + 1, args.end())};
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
