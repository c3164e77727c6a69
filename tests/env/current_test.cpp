#include "auvplan/env/current.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "auvplan/model/errors.hpp"
#include "env/env_fixtures.hpp"

namespace auvplan {
namespace {

constexpr double kD = 5000.0;
constexpr double kV = 1.5;

TEST(Current, StillWaterIsDistanceOverSpeed) {
  const auto f = CurrentField::uniform(0.0, 0.0);
  EXPECT_NEAR(leg_transit_time({0, 0, 0}, {3000, 4000, 0}, kV, f), 5000.0 / kV, 1e-9);
}

TEST(Current, AlongTheTrackIsFaster) {
  const auto f = CurrentField::uniform(0.5, 0.0);
  EXPECT_NEAR(leg_transit_time({0, 0, 0}, {kD, 0, 0}, kV, f), kD / (kV + 0.5), 1e-9);
}

TEST(Current, AgainstTheTrackIsSlower) {
  const auto f = CurrentField::uniform(0.5, 0.0);
  EXPECT_NEAR(leg_transit_time({kD, 0, 0}, {0, 0, 0}, kV, f), kD / (kV - 0.5), 1e-9);
}

TEST(Current, AgainstACurrentAsFastAsTheVehicleIsUnusable) {
  EXPECT_TRUE(
      std::isinf(leg_transit_time({kD, 0, 0}, {0, 0, 0}, kV, CurrentField::uniform(kV, 0))));
  EXPECT_TRUE(
      std::isinf(leg_transit_time({kD, 0, 0}, {0, 0, 0}, kV, CurrentField::uniform(2.0, 0))));
}

TEST(Current, AcrossTheTrackTheVehicleCrabs) {
  const auto f = CurrentField::uniform(0.0, 0.9);
  EXPECT_NEAR(leg_transit_time({0, 0, 0}, {kD, 0, 0}, kV, f), kD / std::sqrt(kV * kV - 0.81), 1e-9);
  EXPECT_NEAR(leg_transit_time({kD, 0, 0}, {0, 0, 0}, kV, f), kD / std::sqrt(kV * kV - 0.81), 1e-9);
  // A cross current of at least V cannot be crabbed against.
  EXPECT_TRUE(
      std::isinf(leg_transit_time({0, 0, 0}, {kD, 0, 0}, kV, CurrentField::uniform(0, 1.5))));
}

TEST(Current, ObliqueCurrentMatchesTheFormula) {
  // A current (c, c) on an eastward track: c_a = c along, c_c = c across.
  const double c = 0.6;
  const auto f = CurrentField::uniform(c, c);
  const double expected = kD / (c + std::sqrt(kV * kV - c * c));
  EXPECT_NEAR(leg_transit_time({0, 0, 0}, {kD, 0, 0}, kV, f), expected, 1e-9);
}

TEST(Current, GroundSpeedIsZeroWhenNoHeadway) {
  EXPECT_EQ(ground_speed(1, 0, 0, 1.0, {-1.0, 0.0}), 0.0);
  EXPECT_NEAR(ground_speed(1, 0, 0, 1.0, {-0.4, 0.0}), 0.6, 1e-12);
  EXPECT_NEAR(ground_speed(0, 1, 0, 1.0, {0.6, 0.0}), 0.8, 1e-12);
}

TEST(Current, SteepLegsOnlyFeelTheHorizontalCurrent) {
  // A purely vertical leg: the current is all cross-track.
  const auto f = CurrentField::uniform(0.3, 0.4);
  EXPECT_NEAR(leg_transit_time({0, 0, 0}, {0, 0, 100}, 1.0, f), 100.0 / std::sqrt(1.0 - 0.25),
              1e-9);
}

RC_GTEST_PROP(Current, ReversingTheLegIsReversingTheCurrent, ()) {
  const double u = *rc::gen::inRange(-100, 100) / 100.0;
  const double v = *rc::gen::inRange(-100, 100) / 100.0;
  const double x = *rc::gen::inRange(-5000, 5000) * 1.0;
  const double y = *rc::gen::inRange(-5000, 5000) * 1.0;
  const double a = leg_transit_time({0, 0, 0}, {x, y, 0}, kV, CurrentField::uniform(u, v));
  const double b = leg_transit_time({x, y, 0}, {0, 0, 0}, kV, CurrentField::uniform(-u, -v));
  RC_ASSERT(std::abs(a - b) <= 1e-9 * std::max(1.0, a));
  // A current never makes a round trip faster than still water.
  const double back = leg_transit_time({x, y, 0}, {0, 0, 0}, kV, CurrentField::uniform(u, v));
  RC_ASSERT(a + back >= 2.0 * std::hypot(x, y) / kV - 1e-6);
}

TEST(Current, UniformSectionGivesDirectedTransitTimes) {
  nlohmann::json doc = test::line_mission(kD, 0.0, kV);
  doc["currents"] = {{"type", "uniform"}, {"east", 0.5}, {"north", 0.0}};
  EnvironmentReport report;
  const Mission m = test::prepared(doc, "uniform.json", &report);
  EXPECT_NEAR(m.transit_time(0, 1), kD / (kV + 0.5), 1e-9);
  EXPECT_NEAR(m.transit_time(1, 0), kD / (kV - 0.5), 1e-9);
  ASSERT_FALSE(report.notes.empty());
  EXPECT_NE(report.notes.back().find("2 directed legs"), std::string::npos);
  EXPECT_NE(report.notes.back().find("0 cannot be made good"), std::string::npos);
}

TEST(Current, UnusableLegIsLeftOutOfTheAdjacency) {
  nlohmann::json doc = test::line_mission(kD, 0.0, kV);
  doc["currents"] = {{"type", "uniform"}, {"east", 2.0}, {"north", 0.0}};
  EnvironmentReport report;
  const Mission m = test::prepared(doc, "strong.json", &report);
  EXPECT_TRUE(std::isinf(m.transit_time(1, 0)));
  EXPECT_NEAR(m.transit_time(0, 1), kD / (kV + 2.0), 1e-9);
  EXPECT_EQ(m.neighbours(1).size(), 0U);
  EXPECT_NE(report.notes.back().find("1 cannot be made good"), std::string::npos);
}

TEST(Current, BadSectionsNameTheirPath) {
  nlohmann::json doc = test::line_mission(kD, 0.0, kV);
  doc["currents"] = {{"type", "uniform"}, {"east", 0.5}, {"north", 0.0}, {"up", 1}};
  try {
    test::prepared(doc, "bad.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "bad.json");
    EXPECT_EQ(e.path(), "$.currents.up");
  }
  doc["currents"] = {{"type", "tidal"}};
  EXPECT_THROW(test::prepared(doc, "bad.json"), InputError);
  doc["currents"] = {{"type", "uniform"}, {"east", "fast"}, {"north", 0.0}};
  EXPECT_THROW(test::prepared(doc, "bad.json"), InputError);
  doc["currents"] = {{"type", "netcdf"}, {"file", "x.nc"}};
  try {
    test::prepared(doc, "bad.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.currents");  // a gridded current needs the origin
    EXPECT_NE(std::string(e.what()).find("origin"), std::string::npos);
  }
}

}  // namespace
}  // namespace auvplan
