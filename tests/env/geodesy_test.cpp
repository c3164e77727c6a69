#include "auvplan/env/geodesy.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <cmath>

#include "env/env_fixtures.hpp"

namespace auvplan {
namespace {

TEST(Geodesy, OriginIsZero) {
  const LocalFrame f({59.9, 10.7, 0.0});
  const LocalPoint p = f.to_local({59.9, 10.7, 12.0});
  EXPECT_NEAR(p.x, 0.0, 1e-9);
  EXPECT_NEAR(p.y, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(p.z, 12.0);  // depth carried through
}

TEST(Geodesy, AxesPointEastAndNorthWithGeodesicDistances) {
  const GeoPoint o{43.0, -70.0, 0.0};
  const LocalFrame f(o);
  const auto& geod = GeographicLib::Geodesic::WGS84();
  // 0.05 deg north: y positive, x ~ 0, |p| equals the geodesic distance to < 1 m.
  const LocalPoint n = f.to_local({43.05, -70.0, 0.0});
  double s12 = 0.0;
  geod.Inverse(o.lat, o.lon, 43.05, -70.0, s12);
  EXPECT_NEAR(n.x, 0.0, 1e-6);
  EXPECT_GT(n.y, 5500.0);
  EXPECT_NEAR(std::hypot(n.x, n.y), s12, 1.0);
  const LocalPoint e = f.to_local({43.0, -69.93, 0.0});
  geod.Inverse(o.lat, o.lon, 43.0, -69.93, s12);
  EXPECT_GT(e.x, 5600.0);
  EXPECT_NEAR(std::hypot(e.x, e.y), s12, 1.0);
}

TEST(Geodesy, LongitudeAbove180IsTheSamePlace) {
  const LocalFrame f({10.0, 359.5, 0.0});
  const LocalPoint a = f.to_local({10.01, 359.51, 0.0});
  const LocalPoint b = f.to_local({10.01, -0.49, 0.0});
  EXPECT_NEAR(a.x, b.x, 1e-6);
  EXPECT_NEAR(a.y, b.y, 1e-6);
}

RC_GTEST_PROP(Geodesy, RoundTripWithinAMillimetre, ()) {
  const double lat0 = *rc::gen::inRange(-700, 700) / 10.0;
  const double lon0 = *rc::gen::inRange(-1790, 1790) / 10.0;
  const double x = *rc::gen::inRange(-20000, 20000) * 1.0;
  const double y = *rc::gen::inRange(-20000, 20000) * 1.0;
  const LocalFrame f({lat0, lon0, 0.0});
  const GeoPoint g = f.to_geo({x, y, 30.0});
  const LocalPoint back = f.to_local(g);
  RC_ASSERT(std::abs(back.x - x) < 1e-3);
  RC_ASSERT(std::abs(back.y - y) < 1e-3);
  RC_ASSERT(back.z == 30.0);
}

TEST(Geodesy, LatLonMissionIsConvertedByPrepare) {
  nlohmann::json doc = test::line_mission(0, 0, 1.0);
  doc["origin"] = {{"lat", 60.0}, {"lon", 5.0}};
  doc["waypoints"] = {{{"id", "A"}, {"lat", 60.0}, {"lon", 5.0}, {"depth", 5.0}},
                      {{"id", "B"}, {"lat", 60.01}, {"lon", 5.0}, {"depth", 5.0}}};
  EnvironmentReport report;
  const Mission m = test::prepared(doc, "geo.json", &report);
  EXPECT_NEAR(m.waypoint(1).x, 0.0, 1e-6);
  EXPECT_NEAR(m.waypoint(1).y, 1114.0, 3.0);  // meridian arc 111.41 km per degree at 60N
  EXPECT_DOUBLE_EQ(m.waypoint(1).z, 5.0);
  EXPECT_NEAR(m.distance(0, 1), m.waypoint(1).y, 1e-9);
  ASSERT_EQ(report.notes.size(), 1U);
  EXPECT_NE(report.notes[0].find("2 waypoints converted"), std::string::npos);
}

TEST(Geodesy, WaypointGeoUsesOwnLatLonOrFrame) {
  const LocalFrame f({50.0, 1.0, 0.0});
  WaypointSpec w;
  w.x = 1000.0;
  w.y = 2000.0;
  w.z = 7.0;
  const GeoPoint g = waypoint_geo(w, f);
  EXPECT_GT(g.lat, 50.0);
  EXPECT_GT(g.lon, 1.0);
  EXPECT_DOUBLE_EQ(g.depth, 7.0);
  w.geo = GeoPoint{1.0, 2.0, 3.0};
  EXPECT_DOUBLE_EQ(waypoint_geo(w, f).lat, 1.0);
}

}  // namespace
}  // namespace auvplan
