// auvplan-route/1: writing and reading back routes, transit legs, ids as the mission gave
// them; auvplan-mission/1 round trip; the good example missions load.

#include "auvplan/io/route_json.hpp"

#include <gtest/gtest.h>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

using nlohmann::json;

Mission good(const std::string& name) {
  return read_mission_json(std::string(AUVPLAN_TEST_DATA) + "/good/" + name);
}

Route ids(const Mission& m, std::initializer_list<const char*> names) {
  Route r;
  for (const char* n : names) r.nodes.push_back(m.find(n));
  return r;
}

std::string error_of(const json& doc, const Mission& m) {
  try {
    (void)route_from_json(doc, m, "r.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(GoodMissions, AllLoad) {
  for (const char* name :
       {"small.json", "closed_tour.json", "transit.json", "node_tasks.json", "mixed_ids.json"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW((void)good(name));
  }
  EXPECT_TRUE(good("closed_tour.json").closed_tour());
  EXPECT_TRUE(good("transit.json").allow_transit());
  EXPECT_TRUE(good("node_tasks.json").has_node_profits());
}

TEST(RouteJson, WritesTheRequiredKeys) {
  const Mission m = good("small.json");
  const Route r = ids(m, {"s", "a", "d"});
  const json doc = route_to_json(m, r, evaluate(m, r));
  EXPECT_EQ(doc["format"], "auvplan-route/1");
  EXPECT_EQ(doc["mission"], "small");
  EXPECT_EQ(doc["route"], json::parse(R"(["s", "a", "d"])"));
  EXPECT_FALSE(doc.contains("transit_legs"));  // the mission does not allow transit
  const json& metrics = doc["metrics"];
  // s-a: 500 m / 2 m/s + 100 s = 350 s; a-d: 600 m / 2 = 300 s (t3 has no duration)
  EXPECT_DOUBLE_EQ(metrics["travel_time"].get<double>(), 650.0);
  EXPECT_DOUBLE_EQ(metrics["distance"].get<double>(), 1100.0);
  EXPECT_DOUBLE_EQ(metrics["weight"].get<double>(), 3.5);  // 5/2 + 4/4
  EXPECT_EQ(metrics["tasks"], 2);
  EXPECT_DOUBLE_EQ(metrics["violation"].get<double>(), 0.0);
  EXPECT_EQ(metrics["feasible"], true);
  // 0.5 * (6 / 9) + 0.5 * (3600 - 650) / 3600
  EXPECT_NEAR(metrics["cost"].get<double>(), 0.5 * 6.0 / 9.0 + 0.5 * 2950.0 / 3600.0, 1e-12);
}

TEST(RouteJson, IntegerIdsAreWrittenBackAsIntegers) {
  const Mission m = good("node_tasks.json");
  const Route r = ids(m, {"1", "2", "3", "4"});
  const json doc = route_to_json(m, r, evaluate(m, r));
  EXPECT_EQ(doc["route"].dump(), "[1,2,3,4]");
}

TEST(RouteJson, MixedAndHugeIdsKeepTheirType) {
  const Mission m = good("mixed_ids.json");
  const Route r = ids(m, {"dock", "-7", "18446744073709551615"});
  const json doc = route_to_json(m, r, evaluate(m, r));
  EXPECT_EQ(doc["route"].dump(), R"(["dock",-7,18446744073709551615])");
  EXPECT_EQ(route_from_json(doc, m, "r.json"), r);
}

TEST(RouteJson, RoundTripWithTransitLegs) {
  const Mission m = good("transit.json");
  Route r = ids(m, {"s", "a", "d"});
  r.transit = {0, 1};
  const RouteMetrics metrics = evaluate(m, r);
  // s-a with its task 350 s, a-d passed without its 5000 s task: 600 / 2 = 300 s
  EXPECT_DOUBLE_EQ(metrics.travel_time, 650.0);
  EXPECT_DOUBLE_EQ(metrics.weight, 2.5);
  const json doc = route_to_json(m, r, metrics);
  EXPECT_EQ(doc["transit_legs"].dump(), R"([["a","d"]])");
  EXPECT_EQ(route_from_json(json::parse(doc.dump()), m, "r.json"), r);
}

TEST(RouteJson, AllowTransitMissionsAlwaysListTransitLegs) {
  const Mission m = good("transit.json");
  const Route r = ids(m, {"s", "b", "d"});
  const json doc = route_to_json(m, r, evaluate(m, r));
  ASSERT_TRUE(doc.contains("transit_legs"));
  EXPECT_TRUE(doc["transit_legs"].empty());
  EXPECT_TRUE(route_from_json(doc, m, "r.json").transit.empty());
}

TEST(RouteJson, ReadsTheExampleRouteFiles) {
  const Mission m = good("transit.json");
  const Route r = read_route_json(std::string(AUVPLAN_TEST_DATA) + "/good/transit.route.json", m);
  EXPECT_EQ(r.nodes, ids(m, {"s", "a", "d"}).nodes);
  EXPECT_EQ(r.transit, (std::vector<std::uint8_t>{0, 1}));
}

TEST(RouteJson, SolveResultRoundTrips) {
  const Mission m = good("small.json");
  SolveResult result;
  result.planner = "test";
  result.status = SolveStatus::Feasible;
  result.route = ids(m, {"s", "a", "b", "d"});
  result.found_feasible = true;
  result.best_cost_route = ids(m, {"s", "a", "d"});
  result.convergence = {3.0, 2.0, 1.5};
  result.iterations = 3;
  const json doc = solve_result_to_json(m, result, evaluate(m, result.route), 42);
  EXPECT_EQ(doc["status"], "feasible");
  EXPECT_EQ(doc["seed"], 42);
  EXPECT_TRUE(doc["bound"].is_null());
  EXPECT_EQ(doc["best_cost_route"].dump(), R"(["s","a","d"])");
  // Every key a solve writes is accepted when the file is read back.
  EXPECT_EQ(route_from_json(json::parse(doc.dump()), m, "r.json"), result.route);
}

TEST(RouteJson, LegsThatAreNoEdgeNameTheRouteFileTheFieldAndTheMissionFile) {
  const Mission m = good("small.json");  // s-d is no edge
  const std::string mission = std::string(AUVPLAN_TEST_DATA) + "/good/small.json";
  EXPECT_NO_THROW(check_route_legs(ids(m, {"s", "a", "d"}), m, "r.json"));
  try {
    check_route_legs(ids(m, {"s", "a", "b", "s", "d"}), m, "r.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              R"(r.json: $.route[4]: leg "s"-"d" is not an edge of mission )" + mission +
                  " (never there, or removed by a no-go zone or the bathymetry)");
    EXPECT_EQ(e.source(), "r.json");
    EXPECT_EQ(e.path(), "$.route[4]");
  }
}

TEST(RouteJson, ReadErrorsNameFilePathAndProblem) {
  const Mission m = good("small.json");
  const json ok = json::parse(R"({"format": "auvplan-route/1", "route": ["s", "a", "d"]})");
  EXPECT_EQ(error_of(ok, m), "accepted");
  json bad = ok;
  bad["format"] = "auvplan-mission/1";
  EXPECT_EQ(error_of(bad, m),
            R"(r.json: $.format: expected "auvplan-route/1", got "auvplan-mission/1")");
  bad = ok;
  bad["route"][1] = "zz";
  EXPECT_EQ(error_of(bad, m), R"(r.json: $.route[1]: waypoint "zz" is not in mission "small")");
  bad = ok;
  bad["route"] = "s a d";
  EXPECT_EQ(error_of(bad, m), "r.json: $.route: expected an array, got string");
  bad = ok;
  bad["transit_legs"] = json::parse(R"([["d", "a"]])");
  EXPECT_EQ(error_of(bad, m), "r.json: $.transit_legs[0]: this leg is not in the route");
  bad["transit_legs"] = json::parse(R"([["a"]])");
  EXPECT_EQ(error_of(bad, m), "r.json: $.transit_legs[0]: expected a [from, to] pair");
  bad = ok;
  bad["transit_leg"] = json::parse(R"([["a", "d"]])");
  EXPECT_EQ(error_of(bad, m),
            R"(r.json: $.transit_leg: unknown key; did you mean "transit_legs"?)");
  bad = ok;
  bad["routes"] = bad["route"];
  EXPECT_NE(error_of(bad, m).find(R"(did you mean "route")"), std::string::npos);
  bad = ok;
  bad.erase("route");
  EXPECT_EQ(error_of(bad, m), "r.json: $.route: missing required key");
}

TEST(MissionJson, SpecRoundTripsThroughJson) {
  for (const char* name :
       {"small.json", "closed_tour.json", "transit.json", "node_tasks.json", "mixed_ids.json"}) {
    SCOPED_TRACE(name);
    const Mission a = good(name);
    const json doc = mission_spec_to_json(a.spec());
    const Mission b(mission_spec_from_json(json::parse(doc.dump()), "again"));
    EXPECT_EQ(mission_spec_to_json(b.spec()), doc);
    EXPECT_EQ(a.leg_time_matrix().data(), b.leg_time_matrix().data());
    EXPECT_EQ(a.edge_weight_matrix().data(), b.edge_weight_matrix().data());
    EXPECT_EQ(a.start(), b.start());
    EXPECT_EQ(a.destination(), b.destination());
    EXPECT_EQ(a.allow_transit(), b.allow_transit());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a.waypoint(static_cast<NodeIndex>(i)).numeric_id,
                b.waypoint(static_cast<NodeIndex>(i)).numeric_id);
    }
  }
}

TEST(MissionJson, DefaultsOfOptionalKeys) {
  const MissionSpec s = mission_spec_from_text(R"({"format": "auvplan-mission/1",
      "vehicle": {"speed": 1}, "time_available": 10, "start": "a", "destination": "b",
      "waypoints": [{"id": "a", "x": 0, "y": 0}, {"id": "b", "x": 3, "y": 4}],
      "edges": [{"from": "a", "to": "b", "task": {"priority": 1, "risk": 1}}]})",
                                               "min.json");
  EXPECT_EQ(s.name, "unnamed");
  EXPECT_FALSE(s.allow_transit);
  EXPECT_EQ(s.waypoints[1].z, 0.0);
  EXPECT_EQ(s.edges[0].task->duration, 0.0);
  EXPECT_EQ(s.edges[0].task->id, "");
  EXPECT_EQ(s.source, "min.json");
}

}  // namespace
}  // namespace auvplan
