#pragma once
// The environment sections of an auvplan-mission/1 document ("currents", "no_go_zones",
// "bathymetry", "energy"), typed and checked by the reader (src/io) but not applied: the
// environment step (src/env) reads the grids they name and applies them to the spec.
// Optional keys stay optional here so that a mission is written back as it was read.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace auvplan {

/// How a gridded field is sampled between its depth levels.
enum class DepthInterpolation { Linear, Nearest };

struct CurrentsSpec {
  enum class Type { Uniform, Netcdf };
  Type type = Type::Uniform;
  double east = 0.0;             ///< uniform: m/s
  double north = 0.0;            ///< uniform: m/s
  std::string file;              ///< netcdf: as written in the mission (relative to its folder)
  std::optional<std::string> u;  ///< netcdf: the eastward variable; absent: looked up by name
  std::optional<std::string> v;  ///< netcdf: the northward variable; absent: looked up by name
  std::optional<DepthInterpolation> depth_interpolation;  ///< netcdf; absent: linear
  std::optional<double> step;  ///< sub-segment length of the travel-time integral, metres
};

/// A vertex of a no-go polygon: local x/y, or lat/lon when `geo` (then x/y are unused).
struct ZoneVertexSpec {
  bool geo = false;
  double x = 0.0;
  double y = 0.0;
  double lat = 0.0;
  double lon = 0.0;
};

struct NoGoZoneSpec {
  std::optional<std::string> name;      ///< absent: "zone K"
  std::vector<ZoneVertexSpec> polygon;  ///< at least 3 vertices, all local or all lat/lon
  std::optional<double> min_depth;      ///< absent: 0
  std::optional<double> max_depth;      ///< absent: no lower bound of the band
};

struct BathymetrySpec {
  std::string file;                     ///< as written in the mission
  std::optional<std::string> variable;  ///< absent: looked up by name
  double min_altitude = 0.0;            ///< metres kept above the seafloor, >= 0
  std::optional<double> step;           ///< sampling interval along an edge, metres
};

struct EnergySpec {
  double battery_wh = 0.0;        ///< > 0
  std::optional<double> hotel_w;  ///< >= 0; absent: 0
  /// Propulsion: P = k V^3 when `k` is given, else the (speed, power W) table (ascending).
  std::optional<double> k;
  std::vector<std::pair<double, double>> table;
};

struct EnvironmentSpec {
  std::optional<CurrentsSpec> currents;
  std::optional<std::vector<NoGoZoneSpec>> no_go_zones;  ///< given (possibly empty) or not
  std::optional<BathymetrySpec> bathymetry;
  std::optional<EnergySpec> energy;

  bool empty() const noexcept { return !currents && !no_go_zones && !bathymetry && !energy; }
  /// The first section given in alphabetical order ("bathymetry", "currents", "energy",
  /// "no_go_zones"), for messages about the sections as a whole; "" when none is.
  const char* first_section() const noexcept {
    if (bathymetry) return "bathymetry";
    if (currents) return "currents";
    if (energy) return "energy";
    if (no_go_zones) return "no_go_zones";
    return "";
  }
};

}  // namespace auvplan
