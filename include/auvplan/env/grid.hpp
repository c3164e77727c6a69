#pragma once
// A gridded field on latitude/longitude (and optionally depth) read from a CF-style NetCDF
// file: ocean currents (CMEMS uo/vo, HYCOM water_u/water_v) and bathymetry (GEBCO
// elevation). One time step only: fields are time-invariant (docs/environment.md).

#include <string>
#include <vector>

#include "auvplan/model/environment_spec.hpp"  // DepthInterpolation

namespace auvplan {

struct GeoGrid {
  std::string variable;        ///< the NetCDF variable it was read from
  std::vector<double> lat;     ///< ascending, degrees north
  std::vector<double> lon;     ///< ascending, degrees east (0..360 or -180..180 as in the file)
  std::vector<double> depth;   ///< ascending, metres positive down; empty for a 2-D field
  std::vector<double> values;  ///< [depth][lat][lon]; NaN where the file has no value
  bool had_time = false;       ///< the variable had a time dimension (its first step was read)

  std::size_t levels() const noexcept { return depth.empty() ? 1 : depth.size(); }
  double at(std::size_t k, std::size_t i, std::size_t j) const noexcept {
    return values[(k * lat.size() + i) * lon.size() + j];
  }

  /// Bilinear in lat/lon, linear (or nearest) in depth; depths outside the levels clamp to
  /// the nearest one. Missing corners are left out of the weighting; NaN when the point
  /// is outside the grid or every neighbour is missing.
  double sample(double lat_deg, double lon_deg, double depth_m,
                DepthInterpolation mode = DepthInterpolation::Linear) const;
  /// True when (lat, lon) lies inside the grid's extent (longitude wrapped as needed).
  bool covers(double lat_deg, double lon_deg) const;
};

/// Reads `variable` from a NetCDF file. Dimensions are recognised by their coordinate
/// variables (names lat/latitude/y, lon/longitude/x, depth/lev/z, time; or CF units and
/// standard_name); _FillValue/missing_value become NaN; scale_factor/add_offset applied.
/// Errors are InputErrors naming `source` (the mission file) and `json_path`.
GeoGrid read_netcdf_grid(const std::string& file, const std::string& variable,
                         const std::string& source, const std::string& json_path);

/// The first of `candidates` that names a variable in the file, or "" when none does.
std::string find_netcdf_variable(const std::string& file,
                                 const std::vector<std::string>& candidates,
                                 const std::string& source, const std::string& json_path);

/// One variable to write with write_netcdf_grid.
struct NetcdfVariable {
  std::string name;
  std::string units;
  std::string standard_name;
  std::vector<double> values;  ///< [depth][lat][lon] like GeoGrid::values
};

/// Writes a CF-style NetCDF file (lat, lon, optional depth and a single time step when
/// `with_time`) holding `variables`; for tests and the example data. IoError on failure.
void write_netcdf_grid(const std::string& file, const std::vector<double>& lat,
                       const std::vector<double>& lon, const std::vector<double>& depth,
                       const std::vector<NetcdfVariable>& variables, bool with_time = false);

}  // namespace auvplan
