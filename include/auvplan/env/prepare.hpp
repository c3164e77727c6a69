#pragma once
// The environment step: turns a mission spec's geography and environment sections
// (lat/lon waypoints, currents, no-go zones, bathymetry, energy) into plain local
// coordinates, edge availability and directed transit times, once, before the Mission is
// built. Planners never know why an edge is slow or gone.

#include <string>
#include <vector>

#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

struct EnvironmentReport {
  /// One line per effect applied, for the terminal (the load pipeline puts its readers'
  /// notes, such as a skipped header keyword, first).
  std::vector<std::string> notes;
};

/// Applies every environment effect to `spec` in place; InputError on bad sections.
EnvironmentReport prepare_environment(MissionSpec& spec);

}  // namespace auvplan
