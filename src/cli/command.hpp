#pragma once
// How a subcommand plugs into the CLI: each src/cli/<name>.cpp defines one Command and
// registers it with a static CommandRegistration; main() builds CLI11 from the registry.
// Subcommands stay thin: parse flags, call the library, print.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace auvplan::cli {

/// Process exit codes (docs/cli.md).
enum ExitCode : int {
  kOk = 0,
  kNoFeasibleRoute = 1,  ///< the command ran, but no feasible route was found / proven
  kBadInput = 2,         ///< InputError, bad flags
  kIoFailure = 3,        ///< IoError
  kInternal = 4,         ///< InternalError or anything unexpected
};

struct Command {
  std::string name;
  std::string description;
  /// Adds the subcommand's options to `sub` and returns the action to run after parsing.
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

std::vector<Command>& command_registry();

struct CommandRegistration {
  explicit CommandRegistration(Command c) { command_registry().push_back(std::move(c)); }
};

}  // namespace auvplan::cli
