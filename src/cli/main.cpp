// auvplan: the command-line tool. Maps library exceptions to exit codes and one clear line.

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "auvplan/model/errors.hpp"
#include "cli/command.hpp"

namespace auvplan::cli {
std::vector<Command>& command_registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace auvplan::cli

int main(int argc, char** argv) {
  using namespace auvplan;
  using namespace auvplan::cli;
  CLI::App app{
      "auvplan: mission planning for autonomous underwater vehicles\n"
      "(route and task selection under a time budget; see docs/cli.md)",
      "auvplan"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "auvplan 0.1.0");
  app.failure_message(CLI::FailureMessage::simple);

  auto& commands = command_registry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  std::function<int()> action;
  for (const auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    auto run = command.setup(*sub);
    sub->callback([&action, run] { action = run; });
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::Success&) {
    return kOk;  // a listing such as --param help, printed while parsing
  } catch (const CLI::ParseError& e) {
    std::cerr << "auvplan: error: " << e.what() << " (see --help)\n";
    return kBadInput;
  } catch (const InputError& e) {  // e.g. --param help for an unknown planner
    std::cerr << "auvplan: error: " << e.what() << "\n";
    return kBadInput;
  }

  try {
    return action ? action() : kBadInput;
  } catch (const InputError& e) {
    std::cerr << "auvplan: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const IoError& e) {
    std::cerr << "auvplan: error: " << e.what() << "\n";
    return kIoFailure;
  } catch (const std::bad_alloc&) {
    std::cerr << "auvplan: error: out of memory\n";
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "auvplan: internal error: " << e.what() << "\n";
    return kInternal;
  }
}
