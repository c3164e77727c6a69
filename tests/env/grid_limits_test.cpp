// Grid sizes the reader refuses before it allocates, and grids read only around the mission.
// The large grids are NetCDF-4 files that declare huge dimensions and write little or no
// data: they stay a few hundred kilobytes on disk.
#include <gtest/gtest.h>
#include <netcdf.h>

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "auvplan/env/current.hpp"
#include "auvplan/env/environment.hpp"
#include "auvplan/env/grid.hpp"
#include "auvplan/model/errors.hpp"
#include "env/env_fixtures.hpp"

namespace auvplan {
namespace {

void nc_ok(int rc) { ASSERT_EQ(rc, NC_NOERR) << nc_strerror(rc); }

std::vector<double> axis(double from, double step, std::size_t n) {
  std::vector<double> v;
  for (std::size_t k = 0; k < n; ++k) v.push_back(from + step * static_cast<double>(k));
  return v;
}

// A NetCDF-4 file with depth (when nk > 0), lat and lon dimensions of the given lengths and
// one float variable "uo" over them. Coordinates are written when `coordinates` (lat and lon
// evenly spaced from 0 by `step` degrees), the data never: it reads as the fill value.
void write_declared_grid(const std::string& file, std::size_t nk, std::size_t ni, std::size_t nj,
                         bool coordinates, double step = 0.01) {
  int id = -1;
  nc_ok(nc_create(file.c_str(), NC_NETCDF4 | NC_CLOBBER, &id));
  std::vector<int> dims;
  int dk = -1;
  int di = -1;
  int dj = -1;
  if (nk > 0) {
    nc_ok(nc_def_dim(id, "depth", nk, &dk));
    dims.push_back(dk);
  }
  nc_ok(nc_def_dim(id, "lat", ni, &di));
  nc_ok(nc_def_dim(id, "lon", nj, &dj));
  dims.push_back(di);
  dims.push_back(dj);
  int vk = -1;
  int vi = -1;
  int vj = -1;
  if (nk > 0) nc_ok(nc_def_var(id, "depth", NC_DOUBLE, 1, &dk, &vk));
  nc_ok(nc_def_var(id, "lat", NC_DOUBLE, 1, &di, &vi));
  nc_ok(nc_def_var(id, "lon", NC_DOUBLE, 1, &dj, &vj));
  int vu = -1;
  nc_ok(nc_def_var(id, "uo", NC_FLOAT, static_cast<int>(dims.size()), dims.data(), &vu));
  // Compressed, an evenly spaced axis of millions of points takes a few hundred KB.
  for (const int v : {vk, vi, vj}) {
    if (v >= 0) nc_ok(nc_def_var_deflate(id, v, 1, 1, 1));
  }
  nc_ok(nc_enddef(id));
  if (coordinates) {
    if (nk > 0) nc_ok(nc_put_var_double(id, vk, axis(0.0, 10.0, nk).data()));
    nc_ok(nc_put_var_double(id, vi, axis(0.0, step, ni).data()));
    nc_ok(nc_put_var_double(id, vj, axis(0.0, step, nj).data()));
  }
  nc_ok(nc_close(id));
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(GridLimits, AGridWhoseCellCountOverflows64BitsIsAnInputErrorNotACrash) {
  // 2^22 x 2^21 x 2^21 = 2^64 cells with valid coordinates: the product wrapped to 0 and
  // the copy wrote into an empty vector (SIGSEGV).
  test::TempDir dir("overflow");
  const std::string file = dir.file("huge.nc");
  write_declared_grid(file, std::size_t{1} << 22, std::size_t{1} << 21, std::size_t{1} << 21, true,
                      1e-4);
  const std::string message =
      error_of([&] { read_netcdf_grid(file, "uo", "m.json", "$.currents.file"); });
  EXPECT_TRUE(has(message, "huge.nc")) << message;
  EXPECT_TRUE(has(message, "\"uo\"")) << message;
  EXPECT_TRUE(has(message, "limit of 1048576")) << message;
}

TEST(GridLimits, AnAttributeLongerThanANumberIsRefusedBeforeItIsRead) {
  test::TempDir dir("attribute");
  const std::string file = dir.file("a.nc");
  write_netcdf_grid(file, {0, 1}, {0, 1}, {}, {{"uo", "", "", {0, 0, 0, 0}}});
  int id = -1;
  int var = -1;
  nc_ok(nc_open(file.c_str(), NC_WRITE, &id));
  nc_ok(nc_redef(id));
  nc_ok(nc_inq_varid(id, "uo", &var));
  const std::vector<double> many(70000, 2.0);
  nc_ok(nc_put_att_double(id, var, "scale_factor", NC_DOUBLE, many.size(), many.data()));
  nc_ok(nc_close(id));
  const std::string message =
      error_of([&] { read_netcdf_grid(file, "uo", "m.json", "$.currents.file"); });
  EXPECT_TRUE(has(message, "a.nc")) << message;
  EXPECT_TRUE(has(message, "\"scale_factor\" has 70000 values, more than the limit of 65536"))
      << message;
}

nlohmann::json mission_near(double lat, double lon) {
  nlohmann::json doc = test::line_mission(0, 0, 1.5);
  doc["origin"] = {{"lat", lat}, {"lon", lon}};
  doc["waypoints"] = {{{"id", "A"}, {"lat", lat}, {"lon", lon}, {"depth", 5.0}},
                      {{"id", "B"}, {"lat", lat + 0.01}, {"lon", lon + 0.02}, {"depth", 5.0}}};
  doc["currents"] = {{"type", "netcdf"}, {"file", "big.nc"}, {"u", "uo"}, {"v", "uo"}};
  return doc;
}

TEST(GridLimits, AWholeGridAboveTheCellLimitIsRefusedBeforeItIsRead) {
  // 1 x 12000 x 12000 = 144 M cells (the file is a few hundred KB): read whole it took
  // 3.4 GB.
  test::TempDir dir("cells");
  const std::string file = dir.file("big.nc");
  write_declared_grid(file, 1, 12000, 12000, true);
  const std::string message =
      error_of([&] { read_netcdf_grid(file, "uo", "m.json", "$.currents.file"); });
  EXPECT_TRUE(has(message, "big.nc")) << message;
  EXPECT_TRUE(has(message, "144000000 cells")) << message;
  EXPECT_TRUE(has(message, "limit of 16777216 cells")) << message;
}

TEST(GridLimits, AMissionOnAHugeGridReadsOnlyTheCellsAroundIt) {
  test::TempDir dir("around");
  write_declared_grid(dir.file("big.nc"), 1, 12000, 12000, true);
  MissionSpec spec = mission_spec_from_json(mission_near(30.0, 50.0), dir.file("m.json"));
  prepare_environment(spec);
  const Environment env = build_environment(spec);
  const GeoGrid* u = env.current->u_grid();
  ASSERT_NE(u, nullptr);
  // The mission spans 0.01 x 0.02 degrees (1 x 2 cells); the plot's square and the margin
  // add a few cells, nothing like the 12000 of each axis.
  EXPECT_LT(u->lat.size(), 20U);
  EXPECT_LT(u->lon.size(), 20U);
  EXPECT_EQ(u->file_points[0], 12000U);
  EXPECT_TRUE(u->covers(30.005, 50.01));
  EXPECT_TRUE(has(env.current_description, "12000 x 12000 lat/lon"));
}

TEST(GridLimits, AMissionWhoseAreaExceedsTheCellLimitIsRefusedNamingTheArea) {
  // 0.001-degree cells: a mission 0.8 degrees across covers about 900 x 900 cells a level,
  // and 40 levels make over 30 M cells.
  test::TempDir dir("area");
  write_declared_grid(dir.file("big.nc"), 40, 8000, 8000, true, 0.001);
  nlohmann::json doc = mission_near(3.0, 3.0);
  doc["waypoints"][1]["lat"] = 3.8;
  doc["waypoints"][1]["lon"] = 3.8;
  doc["waypoints"][1]["depth"] = 390.0;
  const std::string message = error_of([&] {
    MissionSpec spec = mission_spec_from_json(doc, dir.file("m.json"));
    prepare_environment(spec);
  });
  EXPECT_TRUE(has(message, "big.nc")) << message;
  EXPECT_TRUE(has(message, "around the mission (lat 2.")) << message;
  EXPECT_TRUE(has(message, "limit of 16777216 cells")) << message;
}

// A field with no linear structure, so that any shifted index or weight shows.
double wavy(double lat, double lon, double depth) {
  return std::sin(7.0 * lat) * std::cos(5.0 * lon) + 0.001 * depth * std::sin(lat + lon);
}

std::vector<double> fill(const std::vector<double>& lat, const std::vector<double>& lon,
                         const std::vector<double>& depth) {
  std::vector<double> v;
  for (const double z : depth) {
    for (const double la : lat) {
      for (const double lo : lon) v.push_back(wavy(la, lo, z));
    }
  }
  return v;
}

// Samples of the whole grid and of the region read of it at the same points, bit for bit.
void expect_same_samples(const GeoGrid& whole, const GeoGrid& part,
                         const std::vector<std::array<double, 3>>& points) {
  for (const auto& [la, lo, z] : points) {
    for (const auto mode : {DepthInterpolation::Linear, DepthInterpolation::Nearest}) {
      const double a = whole.sample(la, lo, z, mode);
      const double b = part.sample(la, lo, z, mode);
      ASSERT_FALSE(std::isnan(a)) << la << " " << lo;
      EXPECT_EQ(a, b) << "at " << la << ", " << lo << ", " << z;
    }
    EXPECT_TRUE(part.covers(la, lo));
  }
}

TEST(GridLimits, ARegionSamplesExactlyAsTheWholeGrid) {
  test::TempDir dir("same");
  // Latitudes north to south and longitudes in 0..360, like many products; the mission
  // is given in -180..180.
  std::vector<double> lat = axis(40.0, -0.05, 120);
  const auto lon = axis(300.0, 0.07, 150);
  const std::vector<double> depth = {0, 5, 10, 20, 30, 45, 60, 80, 100, 150, 200, 300, 500};
  write_netcdf_grid(dir.file("g.nc"), lat, lon, depth, {{"uo", "m s-1", "", fill(lat, lon, depth)}},
                    true);
  const GeoGrid whole = read_netcdf_grid(dir.file("g.nc"), "uo", "m.json", "$.currents.file");
  const GridRegion region{36.1, 36.9, -53.5, -52.2, 12.0, 80.0};
  const GeoGrid part =
      read_netcdf_grid(dir.file("g.nc"), "uo", "m.json", "$.currents.file", region);
  EXPECT_LT(part.lat.size(), whole.lat.size() / 2);
  EXPECT_LT(part.lon.size(), whole.lon.size() / 2);
  EXPECT_LT(part.depth.size(), whole.depth.size());
  EXPECT_EQ(part.file_points, whole.file_points);
  expect_same_samples(whole, part,
                      {{36.1, -53.5, 12.0},
                       {36.9, -52.2, 80.0},
                       {36.5, -52.9, 30.0},
                       {36.123, 307.0, 45.5},
                       {36.77, -52.41, 60.0},
                       {36.4, -53.0, 79.9}});
  // Outside the region (and its margin) the part has no values.
  EXPECT_FALSE(part.covers(38.0, -53.0));
}

TEST(GridLimits, ARegionAcrossAGlobalGridsSeamReadsEveryLongitude) {
  test::TempDir dir("seam");
  const auto lat = axis(-10.0, 0.5, 41);
  const auto lon = axis(0.0, 1.0, 360);  // global: 359 -> 0 wraps
  const std::vector<double> depth;
  const std::vector<double> one = {0.0};
  write_netcdf_grid(dir.file("g.nc"), lat, lon, depth, {{"uo", "", "", fill(lat, lon, one)}});
  const GeoGrid whole = read_netcdf_grid(dir.file("g.nc"), "uo", "m.json", "$.currents.file");
  const GeoGrid seam = read_netcdf_grid(dir.file("g.nc"), "uo", "m.json", "$.currents.file",
                                        GridRegion{-1.0, 1.0, -2.0, 2.0, 0.0, 0.0});
  EXPECT_EQ(seam.lon.size(), 360U);
  EXPECT_LT(seam.lat.size(), whole.lat.size());
  expect_same_samples(whole, seam, {{0.0, -1.5, 0.0}, {0.3, 359.5, 0.0}, {-0.7, 1.2, 0.0}});
  const GeoGrid middle = read_netcdf_grid(dir.file("g.nc"), "uo", "m.json", "$.currents.file",
                                          GridRegion{-1.0, 1.0, 170.0, 190.0, 0.0, 0.0});
  EXPECT_LT(middle.lon.size(), 30U);
  expect_same_samples(whole, middle, {{0.0, -179.5, 0.0}, {0.2, 180.0, 0.0}, {0.9, 171.3, 0.0}});
}

TEST(GridLimits, TheMissionsCurrentAtItsWaypointsIsTheWholeGridsCurrent) {
  test::TempDir dir("mission");
  const auto lat = axis(59.0, 0.01, 200);
  const auto lon = axis(354.0, 0.01, 200);
  const std::vector<double> depth = {0.0, 20.0, 50.0};
  auto u = fill(lat, lon, depth);
  auto v = u;
  for (double& x : v) x = 0.3 * x;
  write_netcdf_grid(dir.file("big.nc"), lat, lon, depth, {{"uo", "", "", u}, {"vo", "", "", v}});
  nlohmann::json doc = mission_near(60.0, -5.0);
  doc["currents"] = {{"type", "netcdf"}, {"file", "big.nc"}};
  doc["waypoints"].push_back({{"id", "C"}, {"lat", 59.97}, {"lon", -4.97}, {"depth", 30.0}});
  MissionSpec spec = mission_spec_from_json(doc, dir.file("m.json"));
  prepare_environment(spec);
  const Environment env = build_environment(spec);
  ASSERT_LT(env.current->u_grid()->lat.size(), 40U);
  const LocalFrame frame({60.0, -5.0, 0.0});
  const CurrentField whole =
      CurrentField::gridded(read_netcdf_grid(dir.file("big.nc"), "uo", "m.json", "$.currents.file"),
                            read_netcdf_grid(dir.file("big.nc"), "vo", "m.json", "$.currents.file"),
                            frame, DepthInterpolation::Linear);
  for (const auto& w : spec.waypoints) {
    const LocalPoint p{w.x, w.y, w.z};
    const CurrentVector a = whole.at(p);
    const CurrentVector b = env.current->at(p);
    EXPECT_NE(a.east, 0.0);
    EXPECT_EQ(a.east, b.east) << w.id;
    EXPECT_EQ(a.north, b.north) << w.id;
  }
  // Along every leg too (sampled every 100 m), in both directions.
  for (const auto& p : spec.waypoints) {
    for (const auto& q : spec.waypoints) {
      if (p.id == q.id) continue;
      const LocalPoint a{p.x, p.y, p.z};
      const LocalPoint b{q.x, q.y, q.z};
      EXPECT_EQ(leg_transit_time(a, b, 1.5, whole), leg_transit_time(a, b, 1.5, *env.current))
          << p.id << " -> " << q.id;
    }
  }
}

}  // namespace
}  // namespace auvplan
