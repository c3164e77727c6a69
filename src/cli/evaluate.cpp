// auvplan evaluate ROUTE --mission MISSION: metrics and feasibility of a route file.

#include <fmt/format.h>

#include <iostream>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/eval/validator.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/load/load.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

struct EvaluateArgs {
  std::string route;
  std::string mission;
  bool json = false;
  CostParams cost;
};

int run_evaluate(const EvaluateArgs& a) {
  const Mission mission = load_problem(a.mission);
  const Route route = read_route_json(a.route, mission);
  const RouteMetrics m = evaluate(mission, route, a.cost);
  const ValidationReport report = validate(mission, route);
  if (a.json) {
    auto doc = route_to_json(mission, route, m);
    nlohmann::json violations = nlohmann::json::array();
    for (const auto& v : report.violations) {
      violations.push_back({{"criterion", to_string(v.criterion)}, {"message", v.message}});
    }
    doc["violations"] = violations;
    std::cout << doc.dump(2) << "\n";
  } else {
    std::cout << fmt::format("route {} on mission {}\n", route_ids(mission, route), mission.name());
    std::cout << metrics_table(mission, nullptr, m);
    for (const auto& v : report.violations) {
      std::cout << fmt::format("  violation        {}: {}\n", to_string(v.criterion), v.message);
    }
  }
  return report.ok() ? kOk : kNoFeasibleRoute;
}

const CommandRegistration registration{Command{
    "evaluate", "metrics (Table II) and feasibility (Fig. 4) of a route file",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<EvaluateArgs>();
      sub.add_option("route", args->route, "route file (auvplan-route/1)")->required();
      sub.add_option("--mission,-m", args->mission, "the mission it was planned for")->required();
      sub.add_flag("--json", args->json, "print the metrics as JSON");
      add_cost_flags(sub, args->cost);
      return [args] { return run_evaluate(*args); };
    }}};

}  // namespace
}  // namespace auvplan::cli
