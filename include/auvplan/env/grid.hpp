#pragma once
// A gridded field on latitude/longitude (and optionally depth) read from a CF-style NetCDF
// file: ocean currents (CMEMS uo/vo, HYCOM water_u/water_v) and bathymetry (GEBCO
// elevation). One time step only: fields are time-invariant (docs/environment.md).

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "auvplan/model/environment_spec.hpp"  // DepthInterpolation

namespace auvplan {

/// The most points a grid axis may have (lat, lon or depth): GEBCO's global 15-arc-second
/// grid has 86400. Checked before the coordinate variable is read.
inline constexpr std::size_t kMaxGridAxisPoints = std::size_t{1} << 20;
/// The most cells of one variable that are read (16 Mi cells, 128 MiB as doubles): the part
/// of the grid around the mission, or the whole grid when no region is given.
inline constexpr std::size_t kMaxGridCells = std::size_t{1} << 24;

/// The part of the globe a mission can sample: latitudes, a longitude interval (lon_min <=
/// lon_max, in any 360-degree convention) and depths (metres, positive down).
struct GridRegion {
  double lat_min = 0.0;
  double lat_max = 0.0;
  double lon_min = 0.0;
  double lon_max = 0.0;
  double depth_min = 0.0;
  double depth_max = 0.0;
};

struct GeoGrid {
  std::string variable;        ///< the NetCDF variable it was read from
  std::vector<double> lat;     ///< ascending, degrees north
  std::vector<double> lon;     ///< ascending, degrees east (0..360 or -180..180 as in the file)
  std::vector<double> depth;   ///< ascending, metres positive down; empty for a 2-D field
  std::vector<double> values;  ///< [depth][lat][lon]; NaN where the file has no value
  bool had_time = false;       ///< the variable had a time dimension (its first step was read)
  /// Points of lat, lon and depth in the file (depth 0 for a 2-D field); more than the
  /// vectors above hold when only a region was read.
  std::array<std::size_t, 3> file_points{};
  /// The file's first longitude, from which longitudes are wrapped into its 360 degrees:
  /// the same origin for a region as for the whole grid, so both sample alike. NaN: lon[0].
  double lon_origin = std::numeric_limits<double>::quiet_NaN();

  double lon_wrap_origin() const noexcept {
    return lon_origin == lon_origin ? lon_origin : lon.front();  // NaN != NaN
  }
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
/// With a `region`, only the cells around it are read (two cells beyond it on each axis,
/// all longitudes when it crosses a global grid's seam): inside the region such a grid
/// samples exactly as the whole one. Axes above kMaxGridAxisPoints and reads above
/// kMaxGridCells are refused before anything is allocated for them.
/// Errors are InputErrors naming `source` (the mission file), `json_path` and the file.
GeoGrid read_netcdf_grid(const std::string& file, const std::string& variable,
                         const std::string& source, const std::string& json_path,
                         const std::optional<GridRegion>& region = std::nullopt);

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
