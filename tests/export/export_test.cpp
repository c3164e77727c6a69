// Every export format is parsed back and its coordinates compared with the mission's.
#include "auvplan/export/export.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "auvplan/env/geodesy.hpp"
#include "auvplan/export/stops.hpp"
#include "auvplan/model/errors.hpp"
#include "export/export_fixtures.hpp"
#include "export/xml_check.hpp"

namespace auvplan {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

class Exports : public ::testing::Test {
 protected:
  Mission mission = test::make_mission(test::geo_mission_json());
  Route route = test::square_route();
  const GeoPoint& geo(std::size_t stop) const { return *mission.waypoint(route.nodes[stop]).geo; }
};

TEST_F(Exports, StopsCarryArrivalTimesAndTasks) {
  const RouteStops rs = route_stops(mission, route);
  ASSERT_EQ(rs.stops.size(), 5U);
  // Leg 0 -> 1 does its task (100 s) on top of the current-aware transit, then 60 s at 1.
  const double t1 = mission.transit_time(0, 1) + 100.0;
  EXPECT_NEAR(rs.stops[1].arrival, t1, 1e-9);
  EXPECT_EQ(rs.stops[1].task, "survey, north; drop");
  EXPECT_DOUBLE_EQ(rs.stops[1].hold, 60.0);
  EXPECT_DOUBLE_EQ(rs.stops[1].leg_weight, 2.0);
  EXPECT_NEAR(rs.stops[2].arrival, t1 + 60.0 + mission.transit_time(1, 2), 1e-9);
  EXPECT_EQ(rs.stops[2].task, "1-2");  // a task without id is named by its edge
  EXPECT_EQ(rs.stops[3].task, "");
  // The total matches the mission's own evaluation of the route's legs.
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < route.nodes.size(); ++k) {
    total += mission.leg_time(route.nodes[k], route.nodes[k + 1]);
  }
  EXPECT_NEAR(rs.stops.back().arrival, total + 60.0, 1e-9);
}

TEST_F(Exports, GeoJsonRoundTrips) {
  const auto doc = nlohmann::json::parse(export_geojson(mission, route));
  EXPECT_EQ(doc["type"], "FeatureCollection");
  const auto& features = doc["features"];
  ASSERT_EQ(features.size(), 1U + route.nodes.size());
  const auto& line = features[0]["geometry"];
  EXPECT_EQ(line["type"], "LineString");
  ASSERT_EQ(line["coordinates"].size(), route.nodes.size());
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    const auto& c = line["coordinates"][k];
    EXPECT_DOUBLE_EQ(c[0].get<double>(), geo(k).lon);  // [lon, lat, elevation]
    EXPECT_DOUBLE_EQ(c[1].get<double>(), geo(k).lat);
    EXPECT_DOUBLE_EQ(c[2].get<double>(), -geo(k).depth);
    const auto& p = features[k + 1];
    EXPECT_EQ(p["geometry"]["type"], "Point");
    EXPECT_EQ(p["properties"]["seq"], k);
    EXPECT_EQ(p["properties"]["id"], mission.waypoint(route.nodes[k]).id);
  }
  EXPECT_EQ(features[2]["properties"]["task"], "survey, north; drop");
}

TEST_F(Exports, KmlIsWellFormedAndRoundTrips) {
  const std::string kml = export_kml(mission, route);
  const auto elements = test::parse_xml(kml);
  EXPECT_EQ(elements.front().name, "kml");
  std::vector<std::string> coords;
  int placemarks = 0;
  for (const auto& e : elements) {
    if (e.name == "coordinates") coords.push_back(e.text);
    if (e.name == "Placemark") ++placemarks;
    if (e.name == "name" && e.ancestors.back() == "Document") {
      EXPECT_EQ(e.text, "casco &quot;bay&quot; &amp; co");  // escaped
    }
  }
  EXPECT_EQ(placemarks, 1 + static_cast<int>(route.nodes.size()));
  ASSERT_EQ(coords.size(), 1U + route.nodes.size());
  const auto line = split(coords[0], ' ');
  ASSERT_EQ(line.size(), route.nodes.size());
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    const auto lla = split(line[k], ',');
    ASSERT_EQ(lla.size(), 3U);
    EXPECT_NEAR(std::stod(lla[0]), geo(k).lon, 1e-8);
    EXPECT_NEAR(std::stod(lla[1]), geo(k).lat, 1e-8);
    EXPECT_NEAR(std::stod(lla[2]), -geo(k).depth, 1e-3);
    EXPECT_EQ(coords[k + 1], line[k]);  // the point placemarks agree with the line
  }
}

TEST_F(Exports, CsvRoundTripsAndQuotes) {
  const auto lines = split(export_csv(mission, route), '\n');
  ASSERT_EQ(lines.size(), 1U + route.nodes.size());
  EXPECT_EQ(lines[0], "seq,id,lat,lon,depth_m,x_m,y_m,arrival_s,hold_s,task");
  EXPECT_NE(lines[2].find(",\"survey, north; drop\""), std::string::npos);
  const RouteStops rs = route_stops(mission, route);
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    const auto f = split(lines[k + 1], ',');
    ASSERT_GE(f.size(), 9U);  // getline drops an empty last field
    EXPECT_EQ(std::stoul(f[0]), k);
    EXPECT_NEAR(std::stod(f[2]), geo(k).lat, 1e-8);
    EXPECT_NEAR(std::stod(f[3]), geo(k).lon, 1e-8);
    EXPECT_NEAR(std::stod(f[4]), geo(k).depth, 1e-3);
    EXPECT_NEAR(std::stod(f[5]), mission.waypoint(route.nodes[k]).x, 1e-3);
    EXPECT_NEAR(std::stod(f[6]), mission.waypoint(route.nodes[k]).y, 1e-3);
    EXPECT_NEAR(std::stod(f[7]), rs.stops[k].arrival, 1e-3);
  }
}

TEST_F(Exports, MoosPointsAreLocalMetresOfTheOrigin) {
  const std::string moos = export_moos(mission, route);
  double lat0 = 0.0;
  double lon0 = 0.0;
  std::vector<std::pair<double, double>> points;
  std::vector<double> depths;
  std::vector<int> conditions;
  for (const auto& raw : split(moos, '\n')) {
    const auto eq = raw.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string t) {
      t.erase(0, t.find_first_not_of(" /"));
      t.erase(t.find_last_not_of(' ') + 1);
      return t;
    };
    const std::string key = trim(raw.substr(0, eq));
    const std::string value = trim(raw.substr(eq + 1));
    if (key == "LatOrigin") lat0 = std::stod(value);
    if (key == "LongOrigin") lon0 = std::stod(value);
    if (key == "depth") depths.push_back(std::stod(value));
    if (key == "condition" && value.rfind("WPT_INDEX", 0) == 0) {
      conditions.push_back(std::stoi(value.substr(value.find('=') + 1)));
    }
    if (key == "points") {
      for (const auto& pt : split(value, ':')) {
        const auto xy = split(pt, ',');
        points.emplace_back(std::stod(xy.at(0)), std::stod(xy.at(1)));
      }
    }
  }
  EXPECT_DOUBLE_EQ(lat0, 43.0);
  EXPECT_DOUBLE_EQ(lon0, -70.0);
  ASSERT_EQ(points.size(), route.nodes.size());
  ASSERT_EQ(depths.size(), route.nodes.size());
  const LocalFrame frame({lat0, lon0, 0.0});
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    // Back to lat/lon through the origin the .moos file declares.
    const GeoPoint g = frame.to_geo({points[k].first, points[k].second, 0.0});
    EXPECT_NEAR(g.lat, geo(k).lat, 1e-6);
    EXPECT_NEAR(g.lon, geo(k).lon, 1e-6);
    EXPECT_NEAR(depths[k], geo(k).depth, 1e-2);
    EXPECT_EQ(conditions[k], static_cast<int>(k));
  }
  EXPECT_NE(moos.find("Behavior = BHV_Waypoint"), std::string::npos);
  EXPECT_NE(moos.find("speed          = 1.5"), std::string::npos);
}

TEST_F(Exports, QgcPlanIsArduSubMission) {
  const auto doc = nlohmann::json::parse(export_qgc_plan(mission, route));
  EXPECT_EQ(doc["fileType"], "Plan");
  const auto& m = doc["mission"];
  EXPECT_EQ(m["vehicleType"], 12);
  EXPECT_EQ(m["firmwareType"], 3);
  EXPECT_DOUBLE_EQ(m["plannedHomePosition"][0].get<double>(), geo(0).lat);
  EXPECT_DOUBLE_EQ(m["plannedHomePosition"][1].get<double>(), geo(0).lon);
  const auto& items = m["items"];
  ASSERT_EQ(items.size(), route.nodes.size());
  for (std::size_t k = 0; k < items.size(); ++k) {
    const auto& it = items[k];
    EXPECT_EQ(it["command"], 16);
    EXPECT_EQ(it["frame"], 3);
    EXPECT_EQ(it["doJumpId"], k + 1);
    ASSERT_EQ(it["params"].size(), 7U);
    EXPECT_TRUE(it["params"][3].is_null());
    EXPECT_DOUBLE_EQ(it["params"][4].get<double>(), geo(k).lat);
    EXPECT_DOUBLE_EQ(it["params"][5].get<double>(), geo(k).lon);
    EXPECT_DOUBLE_EQ(it["params"][6].get<double>(), -geo(k).depth);
    EXPECT_DOUBLE_EQ(it["Altitude"].get<double>(), -geo(k).depth);
  }
  EXPECT_DOUBLE_EQ(items[1]["params"][0].get<double>(), 60.0);  // hold for the waypoint task
}

TEST_F(Exports, QgcWplRoundTrips) {
  const auto lines = split(export_qgc_wpl(mission, route), '\n');
  ASSERT_EQ(lines.size(), 2U + route.nodes.size());
  EXPECT_EQ(lines[0], "QGC WPL 110");
  const auto home = split(lines[1], '\t');
  ASSERT_EQ(home.size(), 12U);
  EXPECT_EQ(home[0], "0");
  EXPECT_EQ(home[1], "1");  // current waypoint
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    const auto f = split(lines[k + 2], '\t');
    ASSERT_EQ(f.size(), 12U);
    EXPECT_EQ(std::stoul(f[0]), k + 1);
    EXPECT_EQ(f[2], "3");
    EXPECT_EQ(f[3], "16");
    EXPECT_NEAR(std::stod(f[8]), geo(k).lat, 1e-8);
    EXPECT_NEAR(std::stod(f[9]), geo(k).lon, 1e-8);
    EXPECT_NEAR(std::stod(f[10]), -geo(k).depth, 1e-6);
    EXPECT_EQ(f[11], "1");
  }
}

TEST(ExportsLocal, LocalMissionWithOriginIsPlacedOnTheGlobe) {
  auto doc = test::geo_mission_json();
  doc.erase("no_go_zones");
  doc["waypoints"] = nlohmann::json::parse(R"([
      {"id": 0, "x": 0, "y": 0}, {"id": 1, "x": 0, "y": 1000, "z": 5},
      {"id": 2, "x": 1000, "y": 1000}, {"id": 3, "x": 1000, "y": 0}])");
  const Mission m = test::make_mission(doc);
  const RouteStops rs = route_stops(m, test::square_route());
  const LocalFrame frame({43.0, -70.0, 0.0});
  for (const auto& s : rs.stops) {
    ASSERT_TRUE(s.geo.has_value());
    const LocalPoint back = frame.to_local(*s.geo);
    EXPECT_NEAR(back.x, s.x, 1e-3);
    EXPECT_NEAR(back.y, s.y, 1e-3);
  }
  EXPECT_GT(rs.stops[1].geo->lat, 43.0);
}

TEST(ExportsLocal, GeographicFormatsNeedAnOrigin) {
  auto doc = test::geo_mission_json();
  doc.erase("origin");
  doc.erase("no_go_zones");
  doc["waypoints"] = nlohmann::json::parse(R"([
      {"id": 0, "x": 0, "y": 0}, {"id": 1, "x": 0, "y": 1000},
      {"id": 2, "x": 1000, "y": 1000}, {"id": 3, "x": 1000, "y": 0}])");
  const Mission m = test::make_mission(doc);
  for (const auto& name : export_format_names()) {
    const ExportFormat f = parse_export_format(name);
    if (f == ExportFormat::Csv) {
      const auto lines = split(export_route(m, test::square_route(), f), '\n');
      EXPECT_EQ(lines[1].substr(0, 6), "0,0,,,");  // lat/lon left empty
      continue;
    }
    try {
      export_route(m, test::square_route(), f);
      FAIL() << name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "geo.json");
      EXPECT_EQ(e.path(), "$.origin");
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos);
    }
  }
  EXPECT_THROW(parse_export_format("gpx"), InputError);
}

}  // namespace
}  // namespace auvplan

namespace auvplan {
namespace {

TEST(ExportsSafety, LegsTheEnvironmentRuledOutAreRefused) {
  const Mission m = test::make_mission(test::geo_mission_json());
  // 0 -> 2 is no edge of the mission.
  try {
    route_stops(m, Route{{0, 2, 3, 0}, {}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              R"(route position 1: leg "0"-"2" is not an edge of mission geo.json (never )"
              "there, or removed by a no-go zone or the bathymetry)");
  }
  // A current faster than the vehicle makes the westward leg 3 -> 0 unusable.
  auto doc = test::geo_mission_json();
  doc["currents"] = {{"type", "uniform"}, {"east", 2.0}, {"north", 0.0}};
  const Mission strong = test::make_mission(doc);
  EXPECT_THROW(export_kml(strong, test::square_route()), InputError);
  EXPECT_NO_THROW(export_kml(strong, Route{{0, 3}, {}}));  // eastward is fine
}

}  // namespace
}  // namespace auvplan
