// What every subcommand shares: its options description with -h/-v/-q, parsing into a variables
// map, and the signature of its body.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

namespace tstn::cli {

namespace po = boost::program_options;

struct CommandContext {
  std::ostream& out;
  std::ostream& err;
  std::vector<std::string> args;  // the command's own arguments, after its name (a launcher re-runs them)
  // Set by the light front for a command it can run only in part (transfer: every method but the
  // networks): runs the whole command line in tstn-full instead and returns only when that fails.
  std::function<int()> hand_off;
};

struct Command {
  const char* name;
  const char* summary;
  // Adds the command's own options and positionals.
  void (*describe)(po::options_description& options, po::positional_options_description& positional);
  int (*run)(const po::variables_map& vm, CommandContext& context);
  const char* usage;  // argument synopsis after "tstn <name>"
};

// Every command, in the overview's order (cli.cpp, the full command line).
const std::vector<Command>& commands();
// Those that need neither libtorch nor the method registry: the light `tstn` front runs them itself
// (run_command.cpp).
const std::vector<Command>& light_commands();

// The individual commands (one file each).
Command info_command();
Command convert_command();
Command demo_command();
Command render_command();
Command body_command();
Command animate_command();
Command generate_command();
Command export_command();
Command fit_command();
Command train_command();
Command transfer_command();
Command evaluate_command();
Command compare_command();
Command plot_command();

}  // namespace tstn::cli
