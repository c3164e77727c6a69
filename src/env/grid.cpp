#include "auvplan/env/grid.hpp"

#include <fmt/format.h>
#include <netcdf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "auvplan/model/errors.hpp"
#include "netcdf_header.hpp"

namespace auvplan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxAttributeLength = std::size_t{1} << 16;

enum class Axis { Lat, Lon, Depth, Time, Unknown };

// Owns an open NetCDF handle; every call's status becomes an InputError naming the file.
// A classic header is walked before nc_open (netcdf_header.hpp): libnetcdf trusts its counts.
class NcFile {
 public:
  NcFile(const std::string& file, std::string source, std::string path)
      : file_(file), source_(std::move(source)), path_(std::move(path)) {
    netcdf_header::check(file, source_, path_);
    const int rc = nc_open(file.c_str(), NC_NOWRITE, &id_);
    if (rc != NC_NOERR) {
      throw InputError(source_, path_,
                       fmt::format("cannot open NetCDF file \"{}\": {}", file, nc_strerror(rc)));
    }
  }
  ~NcFile() { nc_close(id_); }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;

  int id() const noexcept { return id_; }
  void check(int rc, const std::string& what) const {
    if (rc != NC_NOERR) fail(fmt::format("{}: {}", what, nc_strerror(rc)));
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(source_, path_, fmt::format("NetCDF file \"{}\": {}", file_, problem));
  }

  int var_id(const std::string& name) const {
    int v = -1;
    return nc_inq_varid(id_, name.c_str(), &v) == NC_NOERR ? v : -1;
  }
  std::vector<std::string> var_names() const {
    int n = 0;
    nc_inq_nvars(id_, &n);
    std::vector<std::string> names;
    for (int v = 0; v < n; ++v) {
      std::array<char, NC_MAX_NAME + 1> buf{};
      nc_inq_varname(id_, v, buf.data());
      names.emplace_back(buf.data());
    }
    return names;
  }
  std::string text_attribute(int var, const char* name) const {
    std::size_t len = 0;
    nc_type type = NC_NAT;
    if (nc_inq_att(id_, var, name, &type, &len) != NC_NOERR || type != NC_CHAR) return "";
    check_attribute_length(name, len);
    std::string s(len, '\0');
    nc_get_att_text(id_, var, name, s.data());
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  std::optional<double> number_attribute(int var, const char* name) const {
    std::size_t len = 0;
    nc_type type = NC_NAT;
    if (nc_inq_att(id_, var, name, &type, &len) != NC_NOERR || type == NC_CHAR || len < 1) {
      return std::nullopt;
    }
    check_attribute_length(name, len);
    std::vector<double> v(len);
    if (nc_get_att_double(id_, var, name, v.data()) != NC_NOERR) return std::nullopt;
    return v[0];
  }
  std::vector<double> read_all(int var, std::size_t n) const {
    std::vector<double> v(n);
    check(nc_get_var_double(id_, var, v.data()), "reading a coordinate variable");
    return v;
  }

 private:
  // The attributes read here are a name or a number; a longer one is a damaged file, refused
  // before a buffer of its declared length is allocated.
  void check_attribute_length(const char* name, std::size_t len) const {
    if (len > kMaxAttributeLength) {
      fail(fmt::format("attribute \"{}\" has {} values, more than the limit of {}", name, len,
                       kMaxAttributeLength));
    }
  }

  std::string file_;
  std::string source_;
  std::string path_;
  int id_ = -1;
};

bool one_of(const std::string& s, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (s == n) return true;
  }
  return false;
}

Axis classify(const NcFile& nc, const std::string& dim_name, bool unlimited) {
  const int cv = nc.var_id(dim_name);
  std::string standard;
  std::string units;
  std::string axis;
  if (cv >= 0) {
    standard = nc.text_attribute(cv, "standard_name");
    units = nc.text_attribute(cv, "units");
    axis = nc.text_attribute(cv, "axis");
  }
  if (one_of(dim_name, {"lat", "latitude", "Latitude", "LAT", "nav_lat", "y"}) ||
      standard == "latitude" || axis == "Y" ||
      one_of(units, {"degrees_north", "degree_north", "degree_N", "degrees_N"})) {
    return Axis::Lat;
  }
  if (one_of(dim_name, {"lon", "longitude", "Longitude", "LON", "nav_lon", "x"}) ||
      standard == "longitude" || axis == "X" ||
      one_of(units, {"degrees_east", "degree_east", "degree_E", "degrees_E"})) {
    return Axis::Lon;
  }
  if (one_of(dim_name, {"depth", "Depth", "DEPTH", "lev", "level", "z", "deptht", "depthu"}) ||
      standard == "depth" || axis == "Z") {
    return Axis::Depth;
  }
  if (one_of(dim_name, {"time", "Time", "TIME", "t", "MT"}) || standard == "time" || axis == "T" ||
      unlimited) {
    return Axis::Time;
  }
  return Axis::Unknown;
}

// Index of the largest value <= x in ascending `axis` (size >= 2), clamped so i+1 exists.
std::size_t bracket(const std::vector<double>& axis, double x) {
  const auto it = std::upper_bound(axis.begin(), axis.end(), x);
  std::size_t i = it == axis.begin() ? 0 : static_cast<std::size_t>(it - axis.begin()) - 1;
  return std::min(i, axis.size() - 2);
}

}  // namespace

namespace {

// a * b, or an InputError through `nc` when it does not fit in std::size_t.
std::size_t checked_mul(const NcFile& nc, std::size_t a, std::size_t b, const std::string& what) {
  std::size_t out = 0;
  if (__builtin_mul_overflow(a, b, &out)) {
    nc.fail(fmt::format("{} overflows a 64-bit size ({} x {})", what, a, b));
  }
  return out;
}

// The longitude x wrapped into the 360 degrees that start at `origin`.
double wrap_from(double origin, double x) {
  return origin + std::fmod(std::fmod(x - origin, 360.0) + 360.0, 360.0);
}

// Index range [first, last] of ascending `axis` that holds [lo, hi] with `margin` more
// points each side (clamped to the axis), at least two points.
std::pair<std::size_t, std::size_t> index_range(const std::vector<double>& axis, double lo,
                                                double hi, std::size_t margin) {
  const std::size_t n = axis.size();
  std::size_t a =
      static_cast<std::size_t>(std::upper_bound(axis.begin(), axis.end(), lo) - axis.begin());
  a = a == 0 ? 0 : a - 1;
  std::size_t b =
      static_cast<std::size_t>(std::lower_bound(axis.begin(), axis.end(), hi) - axis.begin());
  b = std::min(b, n - 1);
  a = a > margin ? a - margin : 0;
  b = std::min(n - 1, b + margin);
  if (a > b) std::swap(a, b);
  if (b == a) {
    if (b + 1 < n) {
      ++b;
    } else {
      --a;
    }
  }
  return {a, b};
}

constexpr std::size_t kRegionMargin = 2;

// The longitude columns that hold [lo, hi]: all of them when the interval crosses the
// seam of a global grid or wraps onto a regional grid twice.
std::pair<std::size_t, std::size_t> lon_range(const std::vector<double>& lon, double lo,
                                              double hi) {
  const std::pair<std::size_t, std::size_t> all{0, lon.size() - 1};
  if (!(hi - lo < 360.0)) return all;
  const double first = lon.front();
  const double last = lon.back();
  const double step = lon[1] - lon[0];
  double a = wrap_from(first, lo);
  double b = a + (hi - lo);
  if (last - first + step >= 360.0 - 1e-6) {
    const double m = static_cast<double>(kRegionMargin) * step;
    if (a - m < first || b + m > last) return all;
  } else if (b >= first + 360.0) {
    if (a <= last) return all;
    a -= 360.0;
    b -= 360.0;
  }
  return index_range(lon, a, b, kRegionMargin);
}

// Reverses a descending axis; false when it did.
bool make_ascending(std::vector<double>& axis) {
  if (axis.size() >= 2 && axis.front() > axis.back()) {
    std::reverse(axis.begin(), axis.end());
    return false;
  }
  return true;
}

// The dimensions of a variable as read from the file, in the file's order.
struct FileDims {
  std::vector<Axis> axes;
  std::vector<std::size_t> lengths;  ///< time counts 1: only its first step is read
};

// The variable's dimensions and coordinate axes (each at most kMaxGridAxisPoints).
FileDims read_axes(const NcFile& nc, int var, const std::string& variable, GeoGrid& g) {
  int ndims = 0;
  nc.check(nc_inq_varndims(nc.id(), var, &ndims), "inquiring the variable");
  std::vector<int> dims(static_cast<std::size_t>(ndims));
  nc.check(nc_inq_vardimid(nc.id(), var, dims.data()), "inquiring the variable's dimensions");
  int unlimited = -1;
  nc_inq_unlimdim(nc.id(), &unlimited);
  FileDims fd;
  std::array<int, 4> seen{};  // per Axis (Lat, Lon, Depth, Time)
  for (const int d : dims) {
    std::array<char, NC_MAX_NAME + 1> name{};
    std::size_t len = 0;
    nc.check(nc_inq_dim(nc.id(), d, name.data(), &len), "inquiring a dimension");
    const Axis a = classify(nc, name.data(), d == unlimited);
    if (a == Axis::Unknown) {
      nc.fail(fmt::format("dimension \"{}\" of \"{}\" is not latitude, longitude, depth or time",
                          name.data(), variable));
    }
    if (++seen[static_cast<std::size_t>(a)] > 1) {
      nc.fail(fmt::format("\"{}\" has two {} dimensions", variable, name.data()));
    }
    fd.axes.push_back(a);
    fd.lengths.push_back(a == Axis::Time ? 1 : len);
    if (a == Axis::Time) {
      g.had_time = true;
      continue;
    }
    if (len > kMaxGridAxisPoints) {
      nc.fail(fmt::format("dimension \"{}\" of \"{}\" has {} points, more than the limit of {}",
                          name.data(), variable, len, kMaxGridAxisPoints));
    }
    const int cv = nc.var_id(name.data());
    if (cv < 0) nc.fail(fmt::format("dimension \"{}\" has no coordinate variable", name.data()));
    std::vector<double> values = nc.read_all(cv, len);
    if (a == Axis::Depth) {
      const bool up = nc.text_attribute(cv, "positive") == "up";
      bool all_nonpositive = true;
      for (const double v : values) all_nonpositive = all_nonpositive && v <= 0.0;
      if (up || (all_nonpositive && len > 1)) {
        for (double& v : values) v = -v;
      }
    }
    (a == Axis::Lat ? g.lat : a == Axis::Lon ? g.lon : g.depth) = std::move(values);
  }
  return fd;
}

// Fill and missing values to NaN, packed values unpacked.
void unpack(const NcFile& nc, int var, std::vector<double>& raw) {
  const auto fill = nc.number_attribute(var, "_FillValue");
  const auto missing = nc.number_attribute(var, "missing_value");
  const double scale = nc.number_attribute(var, "scale_factor").value_or(1.0);
  const double offset = nc.number_attribute(var, "add_offset").value_or(0.0);
  for (double& v : raw) {
    // Unpacked files without _FillValue still use the library's default fill (~9.97e36).
    if ((fill && v == *fill) || (missing && v == *missing) || !std::isfinite(v) ||
        std::abs(v) > 1e30) {
      v = kNaN;
    } else {
      v = v * scale + offset;
    }
  }
}

}  // namespace

GeoGrid read_netcdf_grid(const std::string& file, const std::string& variable,
                         const std::string& source, const std::string& json_path,
                         const std::optional<GridRegion>& region) {
  const NcFile nc(file, source, json_path);
  const int var = nc.var_id(variable);
  if (var < 0) {
    std::string names;
    for (const auto& n : nc.var_names()) names += (names.empty() ? "" : ", ") + n;
    nc.fail(fmt::format("has no variable \"{}\" (variables: {})", variable, names));
  }
  GeoGrid g;
  g.variable = variable;
  const FileDims fd = read_axes(nc, var, variable, g);
  if (g.lat.size() < 2 || g.lon.size() < 2) {
    nc.fail(fmt::format("\"{}\" needs latitude and longitude dimensions of at least 2 points",
                        variable));
  }
  g.file_points = {g.lat.size(), g.lon.size(), g.depth.size()};
  const bool lat_up = make_ascending(g.lat);
  const bool lon_up = make_ascending(g.lon);
  const bool depth_up = make_ascending(g.depth);
  for (auto* axis : {&g.lat, &g.lon, &g.depth}) {
    for (std::size_t k = 1; k < axis->size(); ++k) {
      if (!((*axis)[k] > (*axis)[k - 1])) nc.fail("a coordinate axis is not strictly monotonic");
    }
  }
  g.lon_origin = g.lon.front();

  // The ascending index ranges to read: the region's, or everything.
  std::pair<std::size_t, std::size_t> ri{0, g.lat.size() - 1};
  std::pair<std::size_t, std::size_t> rj{0, g.lon.size() - 1};
  std::pair<std::size_t, std::size_t> rk{0, g.levels() - 1};
  if (region) {
    ri = index_range(g.lat, region->lat_min, region->lat_max, kRegionMargin);
    rj = lon_range(g.lon, region->lon_min, region->lon_max);
    if (g.depth.size() >= 2) {
      rk = index_range(g.depth, region->depth_min, region->depth_max, kRegionMargin);
    }
  }
  const std::size_t ni = ri.second - ri.first + 1;
  const std::size_t nj = rj.second - rj.first + 1;
  const std::size_t nk = rk.second - rk.first + 1;
  const std::size_t cells =
      checked_mul(nc, checked_mul(nc, nk, ni, "the cell count"), nj, "the cell count");
  if (cells > kMaxGridCells) {
    const std::string where =
        region ? fmt::format(
                     " around the mission (lat {:.4f} to {:.4f}, lon {:.4f} to {:.4f}, "
                     "depth {:g} to {:g} m)",
                     region->lat_min, region->lat_max, region->lon_min, region->lon_max,
                     region->depth_min, region->depth_max)
               : std::string();
    nc.fail(
        fmt::format("\"{}\" has {} x {} x {} = {} cells (depth x lat x lon){}, more than "
                    "the limit of {} cells (docs/environment.md)",
                    variable, nk, ni, nj, cells, where, kMaxGridCells));
  }

  // The same ranges in the file's order and orientation (time: its first step).
  std::vector<std::size_t> start(fd.axes.size(), 0);
  std::vector<std::size_t> count(fd.lengths);
  for (std::size_t d = 0; d < fd.axes.size(); ++d) {
    const Axis a = fd.axes[d];
    if (a == Axis::Time || (a == Axis::Depth && g.depth.size() < 2)) continue;
    const auto& r = a == Axis::Lat ? ri : a == Axis::Lon ? rj : rk;
    const bool up = a == Axis::Lat ? lat_up : a == Axis::Lon ? lon_up : depth_up;
    start[d] = up ? r.first : fd.lengths[d] - 1 - r.second;
    count[d] = r.second - r.first + 1;
  }
  std::vector<double> raw(cells);
  nc.check(nc_get_vara_double(nc.id(), var, start.data(), count.data(), raw.data()),
           fmt::format("reading \"{}\"", variable));
  unpack(nc, var, raw);

  // Strides of the file's dimension order, then copy into [depth][lat][lon] ascending.
  std::vector<std::size_t> stride(count.size(), 1);
  for (std::size_t k = count.size(); k-- > 1;) stride[k - 1] = stride[k] * count[k];
  auto stride_of = [&](Axis a) -> std::size_t {
    for (std::size_t k = 0; k < fd.axes.size(); ++k) {
      if (fd.axes[k] == a) return stride[k];
    }
    return 0;
  };
  auto crop = [](std::vector<double>& axis, const std::pair<std::size_t, std::size_t>& r) {
    if (axis.size() < 2) return;
    axis = std::vector<double>(axis.begin() + static_cast<std::ptrdiff_t>(r.first),
                               axis.begin() + static_cast<std::ptrdiff_t>(r.second) + 1);
  };
  crop(g.lat, ri);
  crop(g.lon, rj);
  crop(g.depth, rk);
  const std::size_t sk = stride_of(Axis::Depth);
  const std::size_t si = stride_of(Axis::Lat);
  const std::size_t sj = stride_of(Axis::Lon);
  g.values.resize(cells);
  for (std::size_t k = 0; k < nk; ++k) {
    const std::size_t fk = depth_up ? k : nk - 1 - k;
    for (std::size_t i = 0; i < ni; ++i) {
      const std::size_t fi = lat_up ? i : ni - 1 - i;
      for (std::size_t j = 0; j < nj; ++j) {
        const std::size_t fj = lon_up ? j : nj - 1 - j;
        g.values[(k * ni + i) * nj + j] = raw[fk * sk + fi * si + fj * sj];
      }
    }
  }
  return g;
}

std::string find_netcdf_variable(const std::string& file,
                                 const std::vector<std::string>& candidates,
                                 const std::string& source, const std::string& json_path) {
  const NcFile nc(file, source, json_path);
  for (const auto& c : candidates) {
    if (nc.var_id(c) >= 0) return c;
  }
  return "";
}

namespace {

// Longitude position in the grid: (index of the left column, fraction towards the right
// one, right column index); false when outside. A global grid wraps last -> first.
// Longitudes are wrapped from the file's first one, `origin`, even in a region of it, so
// that the arithmetic (and the result) is the whole grid's.
bool lon_position(const std::vector<double>& lon, double origin, double x, std::size_t& j0,
                  std::size_t& j1, double& f) {
  const double lo = lon.front();
  const double hi = lon.back();
  double l = wrap_from(origin, x);
  if (l > hi && std::abs(l - 360.0 - origin) < 1e-9) l -= 360.0;  // exactly on the first column
  // l < lo only for a region of the file's grid that does not start at its first column.
  if (l >= lo && l <= hi) {
    j0 = bracket(lon, l);
    j1 = j0 + 1;
    f = (l - lon[j0]) / (lon[j1] - lon[j0]);
    return true;
  }
  const double step = lon[1] - lon[0];
  if (hi - lo + step < 360.0 - 1e-6) return false;
  j0 = lon.size() - 1;
  j1 = 0;
  f = (l - hi) / (lo + 360.0 - hi);
  return true;
}

}  // namespace

bool GeoGrid::covers(double lat_deg, double lon_deg) const {
  std::size_t j0 = 0;
  std::size_t j1 = 0;
  double f = 0.0;
  return lat_deg >= lat.front() && lat_deg <= lat.back() &&
         lon_position(lon, lon_wrap_origin(), lon_deg, j0, j1, f);
}

double GeoGrid::sample(double lat_deg, double lon_deg, double depth_m,
                       DepthInterpolation mode) const {
  if (!(lat_deg >= lat.front() && lat_deg <= lat.back())) return kNaN;
  std::size_t j0 = 0;
  std::size_t j1 = 0;
  double fx = 0.0;
  if (!lon_position(lon, lon_wrap_origin(), lon_deg, j0, j1, fx)) return kNaN;
  const std::size_t i0 = bracket(lat, lat_deg);
  const double fy = (lat_deg - lat[i0]) / (lat[i0 + 1] - lat[i0]);

  auto horizontal = [&](std::size_t k) {
    const std::array<double, 4> v = {at(k, i0, j0), at(k, i0, j1), at(k, i0 + 1, j0),
                                     at(k, i0 + 1, j1)};
    const std::array<double, 4> w = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
    double sum = 0.0;
    double wsum = 0.0;
    for (std::size_t c = 0; c < 4; ++c) {
      if (std::isnan(v[c])) continue;
      sum += w[c] * v[c];
      wsum += w[c];
    }
    // A point right on a missing corner gets no weight from the others; still NaN then.
    return wsum > 1e-12 ? sum / wsum : kNaN;
  };

  if (depth.size() < 2) return horizontal(0);
  if (depth_m <= depth.front()) return horizontal(0);
  if (depth_m >= depth.back()) return horizontal(depth.size() - 1);
  const std::size_t k0 = bracket(depth, depth_m);
  const double fz = (depth_m - depth[k0]) / (depth[k0 + 1] - depth[k0]);
  if (mode == DepthInterpolation::Nearest) return horizontal(fz < 0.5 ? k0 : k0 + 1);
  const double a = horizontal(k0);
  const double b = horizontal(k0 + 1);
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return (1 - fz) * a + fz * b;
}

void write_netcdf_grid(const std::string& file, const std::vector<double>& lat,
                       const std::vector<double>& lon, const std::vector<double>& depth,
                       const std::vector<NetcdfVariable>& variables, bool with_time) {
  int id = -1;
  auto check = [&](int rc, const char* what) {
    if (rc != NC_NOERR) {
      if (id >= 0) nc_close(id);
      throw IoError(fmt::format("writing NetCDF file \"{}\": {}: {}", file, what, nc_strerror(rc)));
    }
  };
  check(nc_create(file.c_str(), NC_CLOBBER, &id), "create");
  std::vector<int> dims;
  int time_dim = -1;
  int depth_dim = -1;
  int lat_dim = -1;
  int lon_dim = -1;
  if (with_time) check(nc_def_dim(id, "time", NC_UNLIMITED, &time_dim), "time dimension");
  if (!depth.empty()) check(nc_def_dim(id, "depth", depth.size(), &depth_dim), "depth dimension");
  check(nc_def_dim(id, "lat", lat.size(), &lat_dim), "lat dimension");
  check(nc_def_dim(id, "lon", lon.size(), &lon_dim), "lon dimension");
  auto text = [&](int var, const char* name, const std::string& value) {
    if (!value.empty()) check(nc_put_att_text(id, var, name, value.size(), value.c_str()), name);
  };
  int time_var = -1;
  int depth_var = -1;
  int lat_var = -1;
  int lon_var = -1;
  if (with_time) {
    check(nc_def_var(id, "time", NC_DOUBLE, 1, &time_dim, &time_var), "time variable");
    text(time_var, "units", "hours since 2026-01-01 00:00:00");
    text(time_var, "standard_name", "time");
    dims.push_back(time_dim);
  }
  if (!depth.empty()) {
    check(nc_def_var(id, "depth", NC_DOUBLE, 1, &depth_dim, &depth_var), "depth variable");
    text(depth_var, "units", "m");
    text(depth_var, "standard_name", "depth");
    text(depth_var, "positive", "down");
    dims.push_back(depth_dim);
  }
  check(nc_def_var(id, "lat", NC_DOUBLE, 1, &lat_dim, &lat_var), "lat variable");
  text(lat_var, "units", "degrees_north");
  text(lat_var, "standard_name", "latitude");
  check(nc_def_var(id, "lon", NC_DOUBLE, 1, &lon_dim, &lon_var), "lon variable");
  text(lon_var, "units", "degrees_east");
  text(lon_var, "standard_name", "longitude");
  dims.push_back(lat_dim);
  dims.push_back(lon_dim);
  constexpr float kFill = 1e20F;
  std::vector<int> var_ids;
  for (const auto& v : variables) {
    int vid = -1;
    check(
        nc_def_var(id, v.name.c_str(), NC_FLOAT, static_cast<int>(dims.size()), dims.data(), &vid),
        "data variable");
    text(vid, "units", v.units);
    text(vid, "standard_name", v.standard_name);
    check(nc_put_att_float(id, vid, "_FillValue", NC_FLOAT, 1, &kFill), "_FillValue");
    var_ids.push_back(vid);
  }
  check(nc_enddef(id), "enddef");
  if (with_time) {
    const std::size_t s = 0;
    const std::size_t c = 1;
    const double t0 = 0.0;
    check(nc_put_vara_double(id, time_var, &s, &c, &t0), "time values");
  }
  if (!depth.empty()) check(nc_put_var_double(id, depth_var, depth.data()), "depth values");
  check(nc_put_var_double(id, lat_var, lat.data()), "lat values");
  check(nc_put_var_double(id, lon_var, lon.data()), "lon values");
  const std::size_t n = std::max<std::size_t>(1, depth.size()) * lat.size() * lon.size();
  for (std::size_t k = 0; k < variables.size(); ++k) {
    if (variables[k].values.size() != n) {
      check(NC_EINVAL, "a variable's value count does not match the grid");
    }
    std::vector<float> f(n);
    for (std::size_t i = 0; i < n; ++i) {
      f[i] =
          std::isnan(variables[k].values[i]) ? kFill : static_cast<float>(variables[k].values[i]);
    }
    std::vector<std::size_t> start(dims.size(), 0);
    std::vector<std::size_t> count;
    if (with_time) count.push_back(1);
    if (!depth.empty()) count.push_back(depth.size());
    count.push_back(lat.size());
    count.push_back(lon.size());
    check(nc_put_vara_float(id, var_ids[k], start.data(), count.data(), f.data()), "data values");
  }
  check(nc_close(id), "close");
}

}  // namespace auvplan
