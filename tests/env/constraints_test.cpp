// No-go zones, bathymetry and energy: edges removed and the binding budget.
#include <gtest/gtest.h>

#include <cmath>

#include "auvplan/env/energy.hpp"
#include "auvplan/env/grid.hpp"
#include "auvplan/env/no_go.hpp"
#include "auvplan/model/errors.hpp"
#include "env/env_fixtures.hpp"

namespace auvplan {
namespace {

NoGoZone square(double x0, double y0, double x1, double y1) {
  NoGoZone z;
  z.polygon = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
  return z;
}

TEST(NoGo, PointInPolygon) {
  const auto z = square(0, 0, 10, 10);
  EXPECT_TRUE(point_in_polygon(5, 5, z.polygon));
  EXPECT_FALSE(point_in_polygon(15, 5, z.polygon));
  // A concave L shape: the notch is outside.
  const std::vector<LocalPoint> l = {{0, 0, 0}, {10, 0, 0}, {10, 4, 0},
                                     {4, 4, 0}, {4, 10, 0}, {0, 10, 0}};
  EXPECT_FALSE(point_in_polygon(7, 7, l));
  EXPECT_TRUE(point_in_polygon(2, 7, l));
}

TEST(NoGo, SegmentCrossingMissingAndInside) {
  const auto z = square(0, 0, 10, 10);
  EXPECT_TRUE(segment_hits_zone({-5, 5, 0}, {15, 5, 0}, z));     // straight through
  EXPECT_FALSE(segment_hits_zone({-5, 15, 0}, {15, 15, 0}, z));  // passes north of it
  EXPECT_TRUE(segment_hits_zone({2, 2, 0}, {3, 3, 0}, z));       // wholly inside
  EXPECT_TRUE(segment_hits_zone({-5, 5, 0}, {5, 5, 0}, z));      // ends inside
  EXPECT_TRUE(segment_hits_zone({-5, 10, 0}, {15, 10, 0}, z));   // along a side
  EXPECT_FALSE(segment_hits_zone({-5, -5, 0}, {-1, 15, 0}, z));
  // Concave: a segment across the notch of an L misses it.
  NoGoZone l;
  l.polygon = {{0, 0, 0}, {10, 0, 0}, {10, 4, 0}, {4, 4, 0}, {4, 10, 0}, {0, 10, 0}};
  EXPECT_FALSE(segment_hits_zone({6, 12, 0}, {12, 6, 0}, l));
  EXPECT_TRUE(segment_hits_zone({2, 12, 0}, {12, 2, 0}, l));
}

TEST(NoGo, DepthBandIsRespected) {
  auto z = square(0, 0, 10, 10);
  z.min_depth = 0.0;
  z.max_depth = 30.0;  // e.g. a fish farm: only the upper 30 m is closed
  EXPECT_TRUE(segment_hits_zone({-5, 5, 20}, {15, 5, 20}, z));
  EXPECT_FALSE(segment_hits_zone({-5, 5, 50}, {15, 5, 50}, z));
  // Descending from 0 to 100 m over 20 m: inside the square (x 0..10) it is at 25..75 m,
  // so it is still in the band at x = 0..1.
  EXPECT_TRUE(segment_hits_zone({-5, 5, 0}, {15, 5, 100}, z));
  // Descending from 40 to 100: never in the band.
  EXPECT_FALSE(segment_hits_zone({-5, 5, 40}, {15, 5, 100}, z));
}

// A 3 x 3 grid of waypoints 1 km apart with all 8-neighbour edges.
nlohmann::json grid_mission() {
  nlohmann::json doc = test::line_mission(0, 0, 1.0);
  nlohmann::json wps = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      wps.push_back({{"id", r * 3 + c}, {"x", c * 1000.0}, {"y", r * 1000.0}, {"z", 10.0}});
    }
  }
  nlohmann::json edges = nlohmann::json::array();
  for (int a = 0; a < 9; ++a) {
    for (int b = a + 1; b < 9; ++b) {
      if (std::abs(a / 3 - b / 3) <= 1 && std::abs(a % 3 - b % 3) <= 1) {
        edges.push_back({{"from", a}, {"to", b}, {"task", {{"priority", 1}, {"risk", 1}}}});
      }
    }
  }
  doc["waypoints"] = wps;
  doc["edges"] = edges;
  doc["start"] = 0;
  doc["destination"] = 0;
  return doc;
}

TEST(NoGo, PrepareRemovesCrossingEdgesAndCountsThem) {
  nlohmann::json doc = grid_mission();
  ASSERT_EQ(doc["edges"].size(), 20U);
  // A small square around the centre waypoint's north-east quarter (1200..1800).
  nlohmann::json zone;
  zone["name"] = "wreck";
  zone["polygon"] = nlohmann::json::array();
  for (const auto& [x, y] : {std::pair{1200, 1200}, {1800, 1200}, {1800, 1800}, {1200, 1800}}) {
    zone["polygon"].push_back({{"x", x}, {"y", y}});
  }
  doc["no_go_zones"] = nlohmann::json::array({zone});
  EnvironmentReport report;
  const Mission m = test::prepared(doc, "zones.json", &report);
  // Edges through (1200..1800)^2: diagonals 4-8 and 5-7 only.
  EXPECT_EQ(m.edges().size(), 18U);
  EXPECT_FALSE(m.has_edge(m.find("4"), m.find("8")));
  EXPECT_FALSE(m.has_edge(m.find("5"), m.find("7")));
  EXPECT_TRUE(m.has_edge(m.find("4"), m.find("5")));
  bool counted = false;
  for (const auto& n : report.notes)
    counted = counted || n == "no-go zone \"wreck\": 2 edges removed";
  EXPECT_TRUE(counted);
}

TEST(NoGo, LatLonZoneNeedsOriginAndIsConverted) {
  nlohmann::json doc = grid_mission();
  const nlohmann::json poly = {{{"lat", 0.0108}, {"lon", 0.0108}},
                               {{"lat", 0.0108}, {"lon", 0.0162}},
                               {{"lat", 0.0162}, {"lon", 0.0162}},
                               {{"lat", 0.0162}, {"lon", 0.0108}}};
  doc["no_go_zones"] = {{{"polygon", poly}}};
  try {
    test::prepared(doc, "zones.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.no_go_zones[0].polygon[0]");
  }
  doc["origin"] = {{"lat", 0.0}, {"lon", 0.0}};  // 0.001 deg ~ 111 m at the equator
  const Mission m = test::prepared(doc, "zones.json");
  EXPECT_EQ(m.edges().size(), 18U);
}

TEST(NoGo, BadZonesAreInputErrors) {
  nlohmann::json doc = grid_mission();
  doc["no_go_zones"] = {{{"polygon", {{{"x", 0}, {"y", 0}}, {{"x", 1}, {"y", 0}}}}}};
  EXPECT_THROW(test::prepared(doc, "z.json"), InputError);  // 2 vertices
  doc["no_go_zones"] = {
      {{"polygon", {{{"x", 0}, {"y", 0}}, {{"x", 1}, {"y", 0}}, {{"x", 1}, {"y", 1}}}},
       {"max_depth", -1}}};
  EXPECT_THROW(test::prepared(doc, "z.json"), InputError);
  doc["no_go_zones"] = {{"polygon", 1}};
  EXPECT_THROW(test::prepared(doc, "z.json"), InputError);  // not an array of zones
}

TEST(Bathymetry, ShoalRemovesEdgesWithinMinimumAltitude) {
  test::TempDir dir("bathy");
  // Seafloor 100 m deep everywhere except a shoal (15 m) around the grid's north-east.
  nlohmann::json doc = grid_mission();
  doc["origin"] = {{"lat", 0.0}, {"lon", 0.0}};
  std::vector<double> lat;
  std::vector<double> lon;
  for (int k = -2; k <= 24; ++k) lat.push_back(k * 0.001);
  lon = lat;
  std::vector<double> elevation;
  for (const double la : lat) {
    for (const double lo : lon) {
      const bool shoal = la >= 0.0160 && lo >= 0.0160;
      elevation.push_back(shoal ? -15.0 : -100.0);
    }
  }
  write_netcdf_grid(dir.file("gebco.nc"), lat, lon, {}, {{"elevation", "m", "height", elevation}});
  doc["bathymetry"] = {{"file", "gebco.nc"}, {"min_altitude", 10.0}, {"step", 20}};
  EnvironmentReport report;
  const Mission m = test::prepared(doc, dir.file("m.json"), &report);
  // Waypoint 8 (2000, 2000) sits on the shoal at 10 m depth: 10 + 10 > 15, all 3 edges go.
  EXPECT_EQ(m.edges().size(), 17U);
  EXPECT_EQ(m.neighbours(m.find("8")).size(), 0U);
  // With 4 m clearance it is fine.
  doc["bathymetry"]["min_altitude"] = 4.0;
  EXPECT_EQ(test::prepared(doc, dir.file("m.json")).edges().size(), 20U);
  bool counted = false;
  for (const auto& n : report.notes)
    counted = counted || n.find("bathymetry: 3 edges removed") == 0;
  EXPECT_TRUE(counted);
}

TEST(Energy, CubicPropulsionAndTable) {
  EnergyModel e;
  e.battery_wh = 1000.0;
  e.hotel_w = 20.0;
  e.k = 10.0;
  EXPECT_DOUBLE_EQ(e.propulsion_w(2.0), 80.0);
  EXPECT_DOUBLE_EQ(e.endurance_s(2.0), 1000.0 * 3600.0 / 100.0);
  e.table = {{1.0, 30.0}, {2.0, 90.0}};
  EXPECT_DOUBLE_EQ(e.propulsion_w(1.5), 60.0);
  EXPECT_TRUE(e.in_range(2.0));
  EXPECT_FALSE(e.in_range(2.5));
}

TEST(Energy, TheBindingBudgetBecomesTheTimeAvailable) {
  nlohmann::json doc = test::line_mission(1000, 0, 1.5);
  doc["time_available"] = 36000.0;
  // 500 Wh at 20 W + 10 * 1.5^3 = 53.75 W lasts 33488 s < 36000 s: energy binds.
  doc["energy"] = {{"battery_wh", 500.0}, {"hotel_w", 20.0}, {"propulsion", {{"k", 10.0}}}};
  EnvironmentReport report;
  Mission m = test::prepared(doc, "e.json", &report);
  EXPECT_NEAR(m.time_available(), 500.0 * 3600.0 / 53.75, 1e-6);
  EXPECT_NE(report.notes.back().find("the energy budget binds"), std::string::npos);
  doc["energy"]["battery_wh"] = 5000.0;
  m = test::prepared(doc, "e.json", &report);
  EXPECT_DOUBLE_EQ(m.time_available(), 36000.0);
  EXPECT_NE(report.notes.back().find("the time budget binds"), std::string::npos);
  doc["energy"]["propulsion"] = {
      {"table", {{{"speed", 1.0}, {"power_w", 20}}, {{"speed", 2.0}, {"power_w", 60}}}}};
  m = test::prepared(doc, "e.json", &report);  // 20 + 40 W
  EXPECT_DOUBLE_EQ(m.time_available(), 36000.0);
  doc["energy"]["battery_wh"] = 100.0;
  EXPECT_DOUBLE_EQ(test::prepared(doc, "e.json").time_available(), 100.0 * 3600.0 / 60.0);
}

TEST(Energy, BadSectionsAreInputErrors) {
  nlohmann::json doc = test::line_mission(1000, 0, 1.5);
  doc["energy"] = {{"battery_wh", 0.0}, {"propulsion", {{"k", 10.0}}}};
  EXPECT_THROW(test::prepared(doc, "e.json"), InputError);
  doc["energy"] = {{"battery_wh", 10.0},
                   {"propulsion", {{"table", {{{"speed", 0.5}, {"power_w", 1}}}}}}};
  try {
    test::prepared(doc, "e.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.energy.propulsion.table");  // 1.5 m/s is outside the table
  }
  doc["energy"] = {{"battery_wh", 10.0}, {"propulsion", {{"k", 1.0}}}, {"solar", 1}};
  try {
    test::prepared(doc, "e.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.energy.solar");
  }
}

}  // namespace
}  // namespace auvplan
