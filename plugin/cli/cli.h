// The `tstn` command line: parses options, builds the library's option structs, calls the library
// and maps errors to exit codes (0 success, 1 failure, 2 bad arguments). main() only forwards here,
// so tests drive the whole CLI in-process.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace tstn::cli {

enum ExitCode { kSuccess = 0, kFailure = 1, kBadArguments = 2 };

struct Command;

// args excludes the program name. Normal output goes to `out`; log messages and errors to `err`.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// One command with its own arguments (after its name): options, -h/-v/-q, errors to exit codes.
// tstn-bench's main calls it with the bench command; the light front passes `hand_off`
// (CommandContext::hand_off).
int run_command(const Command& command, const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                const std::function<int()>& hand_off = {});

// Runs `executable`, found beside the running one, with `args` and waits for it: its exit code, or
// kFailure with "WHO: error: ... is missing: REMEDY" when it is not there.
int run_beside(const std::string& executable, const std::vector<std::string>& args, std::ostream& err,
               const std::string& who, const std::string& remedy);

}  // namespace tstn::cli
