// The `trocar` command table. A subcommand is a function of its arguments (after the subcommand
// name) returning the process exit code; it registers itself from its own file:
//
//   static trocar::app::CommandRegistration reg{"validate", "run the dissertation's validation cases",
//                                              "trocar validate [--case NAME] [--json]", &run_validate};
//
// Exit codes: 0 success, 1 the job ran and found a failure, 2 usage error (unknown flag, bad value).
#pragma once

#include <string>
#include <vector>

namespace trocar::app {

using CommandFn = int (*)(const std::vector<std::string>& args);

struct Command {
  const char* name;
  const char* summary;  // one line for `trocar --help`
  const char* usage;    // full usage text for `trocar NAME --help`
  CommandFn run;
};

/// Adds a command to the table; used through CommandRegistration at static-initialisation time.
void register_command(const Command& command);
const std::vector<Command>& commands();

struct CommandRegistration {
  CommandRegistration(const char* name, const char* summary, const char* usage, CommandFn run) {
    register_command(Command{name, summary, usage, run});
  }
};

/// `trocar report --validity` (cmd_report_validity.cpp, builds with the session layer).
using ReportValidityFn = int (*)(const std::vector<std::string>& args);
ReportValidityFn& report_validity();

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

}  // namespace trocar::app
