#pragma once
// Route exports for GIS tools and vehicle software (docs/exports.md has the field maps).

#include <string>
#include <string_view>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"

namespace auvplan {

enum class ExportFormat { GeoJson, Kml, Csv, Moos, QgcPlan, QgcWpl };

/// The formats' names as the CLI takes them: geojson, kml, csv, moos, qgc-plan, qgc-wpl.
std::vector<std::string> export_format_names();
/// InputError (at `--format`) for an unknown name.
ExportFormat parse_export_format(std::string_view name);

/// The route in `format`. Geographic formats (all but csv) need the mission to have an
/// origin (or lat/lon waypoints); else InputError at "$.origin".
std::string export_route(const Mission& mission, const Route& route, ExportFormat format);

std::string export_geojson(const Mission& mission, const Route& route);
std::string export_kml(const Mission& mission, const Route& route);
std::string export_csv(const Mission& mission, const Route& route);
std::string export_moos(const Mission& mission, const Route& route);
std::string export_qgc_plan(const Mission& mission, const Route& route);
std::string export_qgc_wpl(const Mission& mission, const Route& route);

}  // namespace auvplan
