// auvplan export ROUTE --mission MISSION --format F --out FILE: the route for GIS tools and
// vehicle software (docs/exports.md).

#include "auvplan/export/export.hpp"

#include <fmt/format.h>

#include <iostream>

#include "auvplan/env/prepare.hpp"
#include "auvplan/io/files.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/load/load.hpp"
#include "cli/command.hpp"

namespace auvplan::cli {
namespace {

struct ExportArgs {
  std::string route;
  std::string mission;
  std::string format;
  std::string out;
  bool quiet = false;
};

int run_export(const ExportArgs& a) {
  const ExportFormat format = parse_export_format(a.format);
  EnvironmentReport report;
  const Mission mission = load_problem(a.mission, report);
  if (!a.quiet) {
    for (const auto& note : report.notes) std::cerr << "environment: " << note << "\n";
  }
  const Route route = read_route_json(a.route, mission);
  check_route_legs(route, mission, a.route);
  const std::string text = export_route(mission, route, format);
  if (a.out.empty() || a.out == "-") {
    std::cout << text;
  } else {
    write_file_atomic(a.out, text);
    if (!a.quiet)
      std::cerr << fmt::format("wrote {} ({}, {} waypoints)\n", a.out, a.format,
                               route.nodes.size());
  }
  return kOk;
}

const CommandRegistration registration{Command{
    "export", "write a route as GeoJSON, KML, CSV, MOOS-IvP or QGroundControl files",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<ExportArgs>();
      sub.add_option("route", args->route, "route file (auvplan-route/1)")->required();
      sub.add_option("--mission,-m", args->mission, "the mission it was planned for")->required();
      sub.add_option("--format,-f", args->format,
                     "geojson | kml | csv | moos (BHV_Waypoint .bhv block) | qgc-plan "
                     "(QGroundControl .plan, ArduSub) | qgc-wpl (QGC WPL 110 text)")
          ->required();
      sub.add_option("--out,-o", args->out, "output file (default: standard output)");
      sub.add_flag("--quiet,-q", args->quiet, "print nothing but errors");
      return [args] { return run_export(*args); };
    }}};

}  // namespace
}  // namespace auvplan::cli
