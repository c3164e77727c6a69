// auvplan params [PLANNER]: the declared parameters of the planners.

#include <fmt/format.h>

#include <iostream>

#include "auvplan/planners/registry.hpp"
#include "cli/command.hpp"

namespace auvplan::cli {
namespace {

struct ParamsArgs {
  std::string planner;
  bool markdown = false;
};

int run_params(const ParamsArgs& a) {
  if (!a.planner.empty()) {
    const auto specs = planner_params(a.planner);  // InputError for an unknown planner
    std::cout << (a.markdown ? param_markdown_table(specs) : param_listing(specs));
    return kOk;
  }
  for (const auto& info : planner_catalogue()) {
    const auto specs = planner_params(info.name);
    if (a.markdown) {
      std::cout << fmt::format("## `{}`: {}\n\n{}\n", info.name, info.description,
                               param_markdown_table(specs));
    } else {
      std::cout << fmt::format("{}: {}\n{}\n", info.name, info.description, param_listing(specs));
    }
  }
  return kOk;
}

const CommandRegistration registration{Command{
    "params", "list the parameters (--param key=value) of one planner or of all",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<ParamsArgs>();
      sub.add_option("planner", args->planner, "a planner's name (default: every planner)");
      sub.add_flag("--markdown", args->markdown, "Markdown tables, as in docs/parameters.md");
      return [args] { return run_params(*args); };
    }}};

}  // namespace
}  // namespace auvplan::cli
