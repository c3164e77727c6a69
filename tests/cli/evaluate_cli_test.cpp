// `auvplan evaluate`: exit 0 for a feasible route, 1 with each violation listed for an
// infeasible one, 2 for a route that does not fit the mission, 3 for a missing file.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

namespace auvplan {
namespace {

using testing::run_cli;

std::string good(const std::string& name) {
  return std::string(AUVPLAN_TEST_DATA) + "/good/" + name;
}

TEST(CliEvaluate, FeasibleRouteExitsZero) {
  const auto r = run_cli({"evaluate", good("small.route.json"), "--mission", good("small.json")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("feasible         yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("650.0 s of 3600.0 s"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("violation        "), r.out.find("violation        0.0000")) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CliEvaluate, InfeasibleRouteExitsOneAndListsEachViolation) {
  const auto r =
      run_cli({"evaluate", good("small_bad.route.json"), "--mission", good("small.json")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("feasible         no"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrong-end: ends at \"s\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("repeated-node: waypoint \"s\""), std::string::npos) << r.out;
}

TEST(CliEvaluate, JsonOutputCarriesMetricsAndViolations) {
  const auto r = run_cli(
      {"evaluate", good("small_bad.route.json"), "--mission", good("small.json"), "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["format"], "auvplan-route/1");
  EXPECT_EQ(doc["metrics"]["feasible"], false);
  ASSERT_EQ(doc["violations"].size(), 2U);
  EXPECT_EQ(doc["violations"][0]["criterion"], "wrong-end");
  EXPECT_EQ(doc["violations"][1]["criterion"], "repeated-node");
}

TEST(CliEvaluate, TransitLegsAreHonouredWhereAllowed) {
  const auto ok = run_cli(
      {"evaluate", good("transit.route.json"), "--mission", good("transit.json"), "--json"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  const auto doc = nlohmann::json::parse(ok.out);
  // 350 s for s-a with its task, 300 s for a-d passed without its 5000 s task
  EXPECT_DOUBLE_EQ(doc["metrics"]["travel_time"].get<double>(), 650.0);
  EXPECT_DOUBLE_EQ(doc["metrics"]["weight"].get<double>(), 2.5);
  EXPECT_EQ(doc["transit_legs"].dump(), R"([["a","d"]])");
  // The same legs on a mission without allow_transit are a violation.
  const auto no =
      run_cli({"evaluate", good("transit.route.json"), "--mission", good("small.json")});
  EXPECT_EQ(no.exit_code, 1) << no.err;
  EXPECT_NE(no.out.find("transit-not-allowed"), std::string::npos) << no.out;
}

TEST(CliEvaluate, ClosedTourAndIntegerIds) {
  EXPECT_EQ(
      run_cli({"evaluate", good("closed_tour.route.json"), "--mission", good("closed_tour.json")})
          .exit_code,
      0);
  const auto r = run_cli(
      {"evaluate", good("node_tasks.route.json"), "--mission", good("node_tasks.json"), "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["route"].dump(), "[1,2,3,4]");
}

TEST(CliEvaluate, RouteForAnotherMissionIsBadInput) {
  const auto r =
      run_cli({"evaluate", good("node_tasks.route.json"), "--mission", good("small.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_NE(r.err.find("$.route[0]: waypoint \"1\" is not in mission \"small\""), std::string::npos)
      << r.err;
}

TEST(CliEvaluate, BadMissionAndMissingRoute) {
  const auto bad = run_cli({"evaluate", good("small.route.json"), "--mission",
                            std::string(AUVPLAN_TEST_DATA) + "/bad/self_loop.json"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_EQ(bad.err_lines(), 1U) << bad.err;
  const auto missing =
      run_cli({"evaluate", good("no-such.route.json"), "--mission", good("small.json")});
  EXPECT_EQ(missing.exit_code, 3) << missing.err;
  EXPECT_EQ(missing.err_lines(), 1U) << missing.err;
}

}  // namespace
}  // namespace auvplan
