#include "auvplan/export/export.hpp"

#include <fmt/format.h>

#include "auvplan/model/errors.hpp"

namespace auvplan {

std::vector<std::string> export_format_names() {
  return {"geojson", "kml", "csv", "moos", "qgc-plan", "qgc-wpl"};
}

ExportFormat parse_export_format(std::string_view name) {
  if (name == "geojson") return ExportFormat::GeoJson;
  if (name == "kml") return ExportFormat::Kml;
  if (name == "csv") return ExportFormat::Csv;
  if (name == "moos") return ExportFormat::Moos;
  if (name == "qgc-plan") return ExportFormat::QgcPlan;
  if (name == "qgc-wpl") return ExportFormat::QgcWpl;
  throw InputError("", "--format",
                   fmt::format("unknown export format \"{}\"; expected one of: {}", name,
                               fmt::join(export_format_names(), ", ")));
}

std::string export_route(const Mission& mission, const Route& route, ExportFormat format) {
  switch (format) {
    case ExportFormat::GeoJson:
      return export_geojson(mission, route);
    case ExportFormat::Kml:
      return export_kml(mission, route);
    case ExportFormat::Csv:
      return export_csv(mission, route);
    case ExportFormat::Moos:
      return export_moos(mission, route);
    case ExportFormat::QgcPlan:
      return export_qgc_plan(mission, route);
    case ExportFormat::QgcWpl:
      return export_qgc_wpl(mission, route);
  }
  throw InternalError("export_route: unhandled format");
}

}  // namespace auvplan
