// auvplan plot ROUTE --mission MISSION --out FILE.svg: top view, depth profile, timeline
// and convergence curve of a route as one SVG page.

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "auvplan/env/prepare.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/load/load.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/plot/route_plot.hpp"
#include "cli/command.hpp"

namespace auvplan::cli {
namespace {

struct PlotArgs {
  std::string route;
  std::string mission;
  std::string out;
  bool quiet = false;
  std::string title;
};

int run_plot(const PlotArgs& a) {
  EnvironmentReport report;
  const Mission mission = load_problem(a.mission, report);
  if (!a.quiet) {
    for (const auto& note : report.notes) std::cerr << "environment: " << note << "\n";
  }
  const nlohmann::json doc = parse_json_text(read_text_file(a.route), a.route);
  const Route route = route_from_json(doc, mission, a.route);
  check_route_legs(route, mission, a.route);
  PlotOptions options;
  options.title = a.title;
  if (doc.contains("convergence")) {
    const auto& c = doc["convergence"];
    if (!c.is_array()) throw InputError(a.route, "$.convergence", "expected an array of numbers");
    for (std::size_t k = 0; k < c.size(); ++k) {
      // null marks an iteration without a finite value (JSON has no infinity).
      if (c[k].is_null()) continue;
      if (!c[k].is_number()) {
        throw InputError(a.route, fmt::format("$.convergence[{}]", k), "expected a number");
      }
      options.convergence.push_back(c[k].get<double>());
    }
  }
  write_file_atomic(a.out, plot_route_svg(mission, route, options));
  if (!a.quiet) std::cerr << fmt::format("wrote {}\n", a.out);
  return kOk;
}

const CommandRegistration registration{Command{
    "plot", "draw a route as SVG: top view, depth profile, timeline, convergence",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<PlotArgs>();
      sub.add_option("route", args->route, "route file (auvplan-route/1)")->required();
      sub.add_option("--mission,-m", args->mission, "the mission it was planned for")->required();
      sub.add_option("--out,-o", args->out, "SVG file to write")->required();
      sub.add_option("--title", args->title, "page title (default: the mission name)");
      sub.add_flag("--quiet,-q", args->quiet, "print nothing but errors");
      return [args] { return run_plot(*args); };
    }}};

}  // namespace
}  // namespace auvplan::cli
