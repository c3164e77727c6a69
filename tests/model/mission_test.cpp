// The model of eq. 1-7 as the Mission precomputes it, with numbers worked out by hand.

#include "auvplan/model/mission.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

WaypointSpec wp(std::string id, double x, double y, double z = 0.0) {
  WaypointSpec w;
  w.id = std::move(id);
  w.x = x;
  w.y = y;
  w.z = z;
  return w;
}

TaskSpec task(double priority, double risk, double duration, std::string id = "") {
  TaskSpec t;
  t.id = std::move(id);
  t.priority = priority;
  t.risk = risk;
  t.duration = duration;
  return t;
}

EdgeSpec edge(std::string from, std::string to, std::optional<TaskSpec> t = std::nullopt) {
  return {std::move(from), std::move(to), std::move(t)};
}

// p = (1, 2, 3), q = (4, 6, 15): the difference (3, 4, 12) has length 13 (a 3-4-5 triangle
// lifted by 12: sqrt(9 + 16 + 144) = sqrt(169)). r = (4, 6, 3) lies 5 m from p in the plane.
MissionSpec three_points() {
  MissionSpec s;
  s.source = "three.json";
  s.name = "three";
  s.speed = 2.0;
  s.time_available = 100.0;
  s.start = "p";
  s.destination = "q";
  s.waypoints = {wp("p", 1, 2, 3), wp("q", 4, 6, 15), wp("r", 4, 6, 3)};
  s.edges = {edge("p", "q", task(6.0, 1.5, 10.0, "survey")), edge("r", "p")};
  return s;
}

TEST(MissionModel, DistanceIsThreeDimensionalEuclidean) {
  const Mission m(three_points());
  EXPECT_DOUBLE_EQ(m.distance(0, 1), 13.0);
  EXPECT_DOUBLE_EQ(m.distance(1, 0), 13.0);
  EXPECT_DOUBLE_EQ(m.distance(0, 2), 5.0);
  EXPECT_EQ(m.distance(1, 2), kInfinity);  // no edge q-r
}

TEST(MissionModel, LegTimeIsDistanceOverSpeedPlusTaskDuration) {
  const Mission m(three_points());
  // eq. 2: t_pq = 13 m / 2 m/s + 10 s = 16.5 s; transit alone 6.5 s.
  EXPECT_DOUBLE_EQ(m.transit_time(0, 1), 6.5);
  EXPECT_DOUBLE_EQ(m.leg_time(0, 1), 16.5);
  EXPECT_DOUBLE_EQ(m.leg_time(1, 0), 16.5);
  // p-r has no task: t = 5 / 2 = 2.5 s either way.
  EXPECT_DOUBLE_EQ(m.leg_time(0, 2), 2.5);
  EXPECT_DOUBLE_EQ(m.transit_time(2, 0), 2.5);
  EXPECT_EQ(m.leg_time(1, 2), kInfinity);
}

TEST(MissionModel, WeightIsPriorityOverRisk) {
  const Mission m(three_points());
  // eq. 5: w = rho / xi = 6 / 1.5 = 4.
  EXPECT_DOUBLE_EQ(m.edge_weight(0, 1), 4.0);
  EXPECT_DOUBLE_EQ(m.edge_weight(1, 0), 4.0);
  EXPECT_DOUBLE_EQ(m.edge_weight(0, 2), 0.0);
  EXPECT_DOUBLE_EQ(m.edge(m.edge_index(0, 1)).weight, 4.0);
  EXPECT_TRUE(m.has_edge_tasks());
  EXPECT_FALSE(m.has_node_profits());
}

TEST(MissionModel, EdgesAreStoredOnceWithSortedEnds) {
  const Mission m(three_points());
  ASSERT_EQ(m.edges().size(), 2U);
  EXPECT_EQ(m.edge(1).a, 0);  // given as r-p
  EXPECT_EQ(m.edge(1).b, 2);
  EXPECT_EQ(m.edge_index(2, 0), 1);
  EXPECT_EQ(m.edge_index(1, 2), kNoEdge);
  ASSERT_EQ(m.neighbours(0).size(), 2U);
  EXPECT_EQ(m.neighbours(0)[0], 1);
  EXPECT_EQ(m.neighbours(0)[1], 2);
  EXPECT_EQ(m.neighbours(1).size(), 1U);
}

TEST(MissionModel, StartDestinationAndIds) {
  MissionSpec s = three_points();
  s.destination = "p";
  const Mission m(s);
  EXPECT_TRUE(m.closed_tour());
  EXPECT_EQ(m.start(), 0);
  EXPECT_EQ(m.destination(), 0);
  EXPECT_EQ(m.find("r"), 2);
  EXPECT_EQ(m.find("nope"), -1);
  EXPECT_EQ(m.name(), "three");
}

TEST(MissionModel, NodeTasksGiveNodeWeightAndTime) {
  MissionSpec s = three_points();
  s.waypoints[2].task = task(9.0, 3.0, 40.0);
  const Mission m(s);
  EXPECT_TRUE(m.has_node_profits());
  EXPECT_DOUBLE_EQ(m.node_weight(2), 3.0);  // 9 / 3
  EXPECT_DOUBLE_EQ(m.node_time(2), 40.0);
  EXPECT_DOUBLE_EQ(m.node_weight(0), 0.0);
  // The node's time is not folded into the leg times.
  EXPECT_DOUBLE_EQ(m.leg_time(0, 2), 2.5);
}

TEST(MissionModel, DirectedTransitTimesReplaceDistanceOverSpeed) {
  MissionSpec s = three_points();
  // Row-major 3 x 3: p->q 4 s, q->p 9 s; r->p unusable (+inf), p->r 1 s.
  s.transit_time_matrix = std::vector<double>{0, 4, 1, 9, 0, 0, kInfinity, 0, 0};
  const Mission m(s);
  EXPECT_DOUBLE_EQ(m.transit_time(0, 1), 4.0);
  EXPECT_DOUBLE_EQ(m.transit_time(1, 0), 9.0);
  EXPECT_DOUBLE_EQ(m.leg_time(0, 1), 14.0);  // + the 10 s task
  EXPECT_DOUBLE_EQ(m.leg_time(1, 0), 19.0);
  EXPECT_EQ(m.transit_time(2, 0), kInfinity);
  // The unusable direction is not a neighbour; the usable one is.
  EXPECT_EQ(m.neighbours(2).size(), 0U);
  EXPECT_EQ(m.neighbours(0).size(), 2U);
}

TEST(MissionModel, DistanceMatrixReplacesCoordinates) {
  MissionSpec s = three_points();
  s.distance_matrix = std::vector<double>{0, 20, 7, 20, 0, 0, 7, 0, 0};
  const Mission m(s);
  EXPECT_DOUBLE_EQ(m.distance(0, 1), 20.0);
  EXPECT_DOUBLE_EQ(m.leg_time(0, 1), 20.0 / 2.0 + 10.0);
}

void expect_input_error(const MissionSpec& s, const std::string& path, const std::string& text) {
  try {
    const Mission m(s);
    ADD_FAILURE() << "accepted; expected an error at " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), s.source);
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(MissionValidation, NonFiniteNumbersFromCodeAreRejected) {
  MissionSpec s = three_points();
  s.speed = std::nan("");
  expect_input_error(s, "$.vehicle.speed", "must be a finite number");
  s = three_points();
  s.time_available = kInfinity;
  expect_input_error(s, "$.time_available", "must be a finite number");
  s = three_points();
  s.waypoints[1].z = std::nan("");
  expect_input_error(s, "$.waypoints[1].z", "must be a finite number");
  s = three_points();
  s.edges[0].task->duration = kInfinity;
  expect_input_error(s, "$.edges[0].task.duration", "must be a finite number");
}

TEST(MissionValidation, StructuralErrorsNameTheirPath) {
  MissionSpec s = three_points();
  s.edges.push_back(edge("q", "p"));
  expect_input_error(s, "$.edges[2]", "duplicate edge \"q\"-\"p\" (also $.edges[0]");
  s = three_points();
  s.edges.push_back(edge("r", "r"));
  expect_input_error(s, "$.edges[2]", "self-loop");
  s = three_points();
  s.waypoints[2].id = "p";
  expect_input_error(s, "$.waypoints[2].id", "duplicate waypoint id \"p\"");
  s = three_points();
  s.destination = "z";
  expect_input_error(s, "$.destination", "unknown waypoint id \"z\"");
  s = three_points();
  s.edges.clear();
  expect_input_error(s, "$.edges", "at least one edge");
  s = three_points();
  s.distance_matrix = std::vector<double>{1, 2, 3};
  expect_input_error(s, "distance_matrix", "has 3 entries, expected 3 x 3");
}

TEST(MissionValidation, OtherFormatsKeepTheirOwnPaths) {
  MissionSpec s = three_points();
  s.waypoints_path = "NODE_COORD_SECTION";
  s.waypoints[1].id = "p";
  expect_input_error(s, "NODE_COORD_SECTION[1].id", "duplicate waypoint id");
}

TEST(MissionValidation, TooManyWaypointsIsAnInputErrorNotAnAllocation) {
  MissionSpec s = three_points();
  for (int k = 0; k < 6000; ++k) s.waypoints.push_back(wp(std::to_string(k), k, 0));
  expect_input_error(s, "$.waypoints", "at most 5000 are supported");
}

// Sized for the paper's largest graphs and beyond: 2000 waypoints on a ring plus chords.
// The four n x n matrices take 28 bytes per pair, 112 MB here (docs/model.md).
TEST(MissionModel, TwoThousandWaypointsBuild) {
  MissionSpec s;
  s.source = "ring";
  s.speed = 1.0;
  s.time_available = 1e6;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const double angle = 2.0 * 3.141592653589793 * k / n;
    s.waypoints.push_back(
        wp(std::to_string(k), 1000.0 * std::cos(angle), 1000.0 * std::sin(angle)));
  }
  for (int k = 0; k < n; ++k) {
    s.edges.push_back(edge(std::to_string(k), std::to_string((k + 1) % n), task(1, 1, 0)));
    if (k % 2 == 0) s.edges.push_back(edge(std::to_string(k), std::to_string((k + n / 2 + 1) % n)));
  }
  s.start = "0";
  s.destination = "1000";
  const Mission m(s);
  EXPECT_EQ(m.size(), 2000U);
  EXPECT_EQ(m.edges().size(), 3000U);
  EXPECT_EQ(m.leg_time_matrix().rows(), 2000U);
  EXPECT_EQ(m.neighbours(0).size(), 3U);  // 1, 1001 and 1999
  EXPECT_NEAR(m.distance(0, 1), 2.0 * 1000.0 * std::sin(3.141592653589793 / n), 1e-9);
}

}  // namespace
}  // namespace auvplan
