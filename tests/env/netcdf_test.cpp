// Gridded currents from synthetic NetCDF files the tests write themselves.
#include <gtest/gtest.h>

#include <cmath>

#include "auvplan/env/current.hpp"
#include "auvplan/env/grid.hpp"
#include "auvplan/model/errors.hpp"
#include "env/env_fixtures.hpp"

namespace auvplan {
namespace {

std::vector<double> axis(double from, double step, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(from + step * k);
  return v;
}

// A field linear in lat, lon and depth: bilinear/linear interpolation reproduces it.
double linear_u(double lat, double lon, double depth) {
  return 0.1 + 2.0 * (lat - 60.0) - 1.5 * (lon - 355.0) + 0.002 * depth;
}

std::vector<double> fill(const std::vector<double>& lat, const std::vector<double>& lon,
                         const std::vector<double>& depth, double (*f)(double, double, double)) {
  std::vector<double> v;
  const std::vector<double> levels = depth.empty() ? std::vector<double>{0.0} : depth;
  for (const double z : levels) {
    for (const double la : lat) {
      for (const double lo : lon) v.push_back(f(la, lo, z));
    }
  }
  return v;
}

TEST(Netcdf, ReadsBackWhatWasWrittenAndInterpolatesLinearFieldsExactly) {
  test::TempDir dir("read");
  const auto lat = axis(59.9, 0.05, 5);
  const auto lon = axis(354.9, 0.05, 5);  // 0..360 convention
  const std::vector<double> depth = {0.0, 50.0, 200.0};
  write_netcdf_grid(
      dir.file("c.nc"), lat, lon, depth,
      {{"uo", "m s-1", "eastward_sea_water_velocity", fill(lat, lon, depth, linear_u)}}, true);
  const GeoGrid g = read_netcdf_grid(dir.file("c.nc"), "uo", "m.json", "$.currents.file");
  EXPECT_TRUE(g.had_time);
  ASSERT_EQ(g.lat.size(), 5U);
  ASSERT_EQ(g.depth.size(), 3U);
  EXPECT_NEAR(g.sample(60.0, 355.0, 0.0), linear_u(60.0, 355.0, 0.0), 1e-6);
  EXPECT_NEAR(g.sample(59.93, 354.97, 120.0), linear_u(59.93, 354.97, 120.0), 1e-5);
  // The same place in -180..180.
  EXPECT_NEAR(g.sample(60.02, -4.96, 10.0), linear_u(60.02, 355.04, 10.0), 1e-5);
  // Deeper than the last level clamps to it; nearest picks a level.
  EXPECT_NEAR(g.sample(60.0, 355.0, 500.0), linear_u(60.0, 355.0, 200.0), 1e-5);
  EXPECT_NEAR(g.sample(60.0, 355.0, 40.0, DepthInterpolation::Nearest), linear_u(60.0, 355.0, 50.0),
              1e-5);
  EXPECT_TRUE(std::isnan(g.sample(61.0, 355.0, 0.0)));
  EXPECT_TRUE(std::isnan(g.sample(60.0, 10.0, 0.0)));
  EXPECT_FALSE(g.covers(60.0, 10.0));
}

TEST(Netcdf, DescendingLatitudeAndMissingValues) {
  test::TempDir dir("desc");
  const std::vector<double> lat = {1.0, 0.0};  // north to south, as many products store it
  const std::vector<double> lon = {10.0, 11.0};
  // Row lat=1: [1, NaN]; row lat=0: [3, 4].
  const std::vector<double> nan = {std::nan("")};
  write_netcdf_grid(dir.file("d.nc"), lat, lon, {},
                    {{"elevation", "m", "", {1.0, nan[0], 3.0, 4.0}}});
  const GeoGrid g = read_netcdf_grid(dir.file("d.nc"), "elevation", "m.json", "$.bathymetry.file");
  ASSERT_EQ(g.lat.front(), 0.0);
  EXPECT_DOUBLE_EQ(g.sample(0.0, 10.0, 0.0), 3.0);
  EXPECT_DOUBLE_EQ(g.sample(1.0, 10.0, 0.0), 1.0);
  // The missing corner is left out: centre = mean of 1, 3, 4.
  EXPECT_NEAR(g.sample(0.5, 10.5, 0.0), (1.0 + 3.0 + 4.0) / 3.0, 1e-12);
}

TEST(Netcdf, ErrorsNameTheFileAndPath) {
  test::TempDir dir("err");
  try {
    read_netcdf_grid(dir.file("none.nc"), "uo", "m.json", "$.currents.file");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.currents.file");
    EXPECT_NE(std::string(e.what()).find("none.nc"), std::string::npos);
  }
  write_netcdf_grid(dir.file("a.nc"), {0, 1}, {0, 1}, {}, {{"foo", "", "", {0, 0, 0, 0}}});
  try {
    read_netcdf_grid(dir.file("a.nc"), "uo", "m.json", "$.currents.file");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("variables: "), std::string::npos);
  }
}

nlohmann::json geo_line_mission() {
  nlohmann::json doc = test::line_mission(0, 0, 1.5);
  doc["origin"] = {{"lat", 60.0}, {"lon", -5.0}};
  doc["waypoints"] = {{{"id", "A"}, {"lat", 60.0}, {"lon", -5.0}, {"depth", 20.0}},
                      {{"id", "B"}, {"lat", 60.0}, {"lon", -4.92}, {"depth", 20.0}}};
  return doc;
}

TEST(Netcdf, GriddedConstantCurrentMatchesTheUniformClosedForm) {
  test::TempDir dir("hycom");
  const auto lat = axis(59.9, 0.1, 3);
  const auto lon = axis(354.9, 0.1, 3);
  const std::vector<double> u(9, 0.5);
  const std::vector<double> v(9, 0.0);
  // HYCOM names, found without being told.
  write_netcdf_grid(dir.file("hycom.nc"), lat, lon, {},
                    {{"water_u", "m/s", "", u}, {"water_v", "m/s", "", v}}, true);
  nlohmann::json doc = geo_line_mission();
  doc["currents"] = {{"type", "netcdf"}, {"file", "hycom.nc"}};
  EnvironmentReport report;
  const Mission m = test::prepared(doc, dir.file("mission.json"), &report);
  const double d = m.distance(0, 1);
  EXPECT_GT(d, 4000.0);
  EXPECT_NEAR(m.transit_time(0, 1), d / (1.5 + 0.5), 1e-3);
  EXPECT_NEAR(m.transit_time(1, 0), d / (1.5 - 0.5), 1e-3);
  bool time_note = false;
  for (const auto& n : report.notes)
    time_note = time_note || n.find("first step") != std::string::npos;
  EXPECT_TRUE(time_note);
}

TEST(Netcdf, ShearedCurrentIsIntegratedAlongTheLeg) {
  // u grows linearly eastward from 0 to 0.4 m/s over the leg, u = a x, so
  // t = int_0^L dx / (V + a x) = ln((V + a L) / V) / a.
  test::TempDir dir("shear");
  nlohmann::json doc = geo_line_mission();
  const auto lat = axis(59.9, 0.1, 3);
  const std::vector<double> lon = {355.0, 355.08};  // exactly the leg's ends
  std::vector<double> u;
  for (std::size_t i = 0; i < lat.size(); ++i) {
    u.push_back(0.0);
    u.push_back(0.4);
  }
  write_netcdf_grid(dir.file("cmems.nc"), lat, lon, {},
                    {{"uo", "m s-1", "", u}, {"vo", "m s-1", "", std::vector<double>(6, 0.0)}});
  doc["currents"] = {{"type", "netcdf"}, {"file", "cmems.nc"}, {"step", 10}};
  const Mission m = test::prepared(doc, dir.file("mission.json"));
  const double L = m.distance(0, 1);
  const double a = 0.4 / L;
  EXPECT_NEAR(m.transit_time(0, 1), std::log((1.5 + a * L) / 1.5) / a, 0.5);
  EXPECT_GT(m.transit_time(1, 0), m.transit_time(0, 1));  // helped on the way east
}

TEST(Netcdf, UnknownVariableNamesAreAnInputError) {
  test::TempDir dir("names");
  write_netcdf_grid(dir.file("x.nc"), {59, 61}, {354, 356}, {}, {{"speed", "", "", {0, 0, 0, 0}}});
  nlohmann::json doc = geo_line_mission();
  doc["currents"] = {{"type", "netcdf"}, {"file", "x.nc"}};
  try {
    test::prepared(doc, dir.file("mission.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.currents.u");
  }
  doc["currents"] = {{"type", "netcdf"}, {"file", "x.nc"}, {"u", "speed"}, {"v", "nope"}};
  EXPECT_THROW(test::prepared(doc, dir.file("mission.json")), InputError);
}

}  // namespace
}  // namespace auvplan
