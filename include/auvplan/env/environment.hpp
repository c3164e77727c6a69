#pragma once
// The environment sections of a mission, built but not yet applied: what
// prepare_environment applies to the spec, and what the plots draw.

#include <optional>
#include <string>
#include <vector>

#include "auvplan/env/current.hpp"
#include "auvplan/env/energy.hpp"
#include "auvplan/env/geodesy.hpp"
#include "auvplan/env/grid.hpp"
#include "auvplan/env/no_go.hpp"
#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

struct Bathymetry {
  GeoGrid grid;               ///< elevation, metres, negative below sea level
  double min_altitude = 0.0;  ///< metres the vehicle keeps above the seafloor
  double step = 100.0;        ///< sampling interval along an edge, metres
  std::string file;
};

struct Environment {
  std::optional<LocalFrame> frame;  ///< from the mission origin, when it has one
  std::optional<CurrentField> current;
  double current_step = 100.0;  ///< sub-segment length for the travel-time integral, metres
  std::string current_description;
  std::vector<NoGoZone> zones;
  std::optional<Bathymetry> bathymetry;
  std::optional<EnergyModel> energy;
  std::vector<std::string> notes;  ///< facts found while reading (e.g. a time dimension)
};

/// The environment of spec.environment (typed and checked by the reader, src/io): reads the
/// NetCDF grids it names (paths relative to the mission file's folder), converts lat/lon
/// zones to the local frame, checks the energy model at the vehicle speed. InputError
/// naming spec.source and "$.currents.file" style paths.
Environment build_environment(const MissionSpec& spec);

/// A path given in the mission, resolved against the mission file's folder.
std::string resolve_mission_path(const MissionSpec& spec, const std::string& file);

}  // namespace auvplan
