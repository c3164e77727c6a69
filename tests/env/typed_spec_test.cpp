// The environment step on a spec built in code: src/env takes the typed EnvironmentSpec, no
// JSON, and applies each section as the mission file's sections are applied.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "auvplan/env/environment.hpp"
#include "auvplan/env/prepare.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/mission.hpp"

namespace auvplan {
namespace {

// A(0,0) - B(1000,0) - C(1000,1000) - A, speed 2 m/s, a task on A-B.
MissionSpec triangle() {
  const std::vector<std::string> ids = {"A", "B", "C"};
  const double xs[] = {0.0, 1000.0, 1000.0};
  const double ys[] = {0.0, 0.0, 1000.0};
  MissionSpec s;
  s.source = ids[0];
  s.name = ids[0];
  s.speed = 2.0;
  s.time_available = 1e5;
  s.start = ids[0];
  s.destination = ids[0];
  for (std::size_t k = 0; k < ids.size(); ++k) {
    WaypointSpec w;
    w.id = ids[k];
    w.x = xs[k];
    w.y = ys[k];
    s.waypoints.push_back(w);
  }
  s.edges = {{ids[0], ids[1], TaskSpec{"ab", 1.0, 1.0, 0.0}},
             {ids[1], ids[2], std::nullopt},
             {ids[2], ids[0], std::nullopt}};
  return s;
}

TEST(TypedEnvironment, AUniformCurrentMakesLegsDirected) {
  MissionSpec s = triangle();
  CurrentsSpec c;
  c.type = CurrentsSpec::Type::Uniform;
  c.east = 1.0;
  s.environment.currents = c;
  const EnvironmentReport report = prepare_environment(s);
  const Mission m(std::move(s));
  const NodeIndex a = m.find("A");
  const NodeIndex b = m.find("B");
  EXPECT_NEAR(m.transit_time(a, b), 1000.0 / 3.0, 1e-6);  // 2 m/s with 1 m/s behind
  EXPECT_NEAR(m.transit_time(b, a), 1000.0 / 1.0, 1e-6);  // and against
  ASSERT_FALSE(report.notes.empty());
  EXPECT_NE(report.notes[0].find("uniform 1 m/s east"), std::string::npos) << report.notes[0];
}

TEST(TypedEnvironment, AZoneRemovesTheEdgesItCrossesAndEnergyBindsTheBudget) {
  MissionSpec s = triangle();
  NoGoZoneSpec zone;
  zone.name = "shoal";
  zone.polygon = {{false, 400.0, -100.0, 0, 0},
                  {false, 600.0, -100.0, 0, 0},
                  {false, 500.0, 100.0, 0, 0}};  // across A-B only
  s.environment.no_go_zones = std::vector<NoGoZoneSpec>{zone};
  EnergySpec e;
  e.battery_wh = 1.0;
  e.hotel_w = 3.6;
  e.k = 0.0;
  s.environment.energy = e;  // 3600 Wh s / 3.6 W = 1000 s
  const EnvironmentReport report = prepare_environment(s);
  EXPECT_EQ(s.edges.size(), 2u);
  EXPECT_EQ(s.time_available, 1000.0);
  bool named = false;
  for (const auto& n : report.notes) named = named || n == "no-go zone \"shoal\": 1 edges removed";
  EXPECT_TRUE(named);
}

TEST(TypedEnvironment, ALatLonZoneWithoutAnOriginIsRefused) {
  MissionSpec s = triangle();
  NoGoZoneSpec zone;
  zone.polygon = {{true, 0, 0, 43.6, -70.2}, {true, 0, 0, 43.7, -70.2}, {true, 0, 0, 43.7, -70.1}};
  s.environment.no_go_zones = std::vector<NoGoZoneSpec>{zone};
  try {
    build_environment(s);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.no_go_zones[0].polygon[0]");
  }
}

TEST(TypedEnvironment, ADistanceMatrixMissionRefusesSections) {
  MissionSpec s = triangle();
  s.distance_matrix = std::vector<double>(9, 1.0);
  s.environment.energy = EnergySpec{1.0, std::nullopt, 1.0, {}};
  s.environment.currents = CurrentsSpec{};
  try {
    prepare_environment(s);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "$.currents");  // the first section by name, as in the file's map
  }
}

}  // namespace
}  // namespace auvplan
