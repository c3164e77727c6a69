// `auvplan solve` end to end on the good example missions with every available planner:
// the route file it writes is accepted by `auvplan evaluate` as feasible.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "auvplan/model/errors.hpp"
#include "auvplan/planners/registry.hpp"
#include "cli/cli_run.hpp"

namespace auvplan {
namespace {

using testing::run_cli;
using testing::slurp;
using testing::TempDir;

// Every planner is built in: dropping one fails here rather than skipping the tests below.
TEST(CliSolve, TheCatalogueHoldsEveryPlanner) {
  std::vector<std::string> names;
  for (const auto& info : planner_catalogue()) names.push_back(info.name);
  EXPECT_EQ(names, (std::vector<std::string>{"auto", "exact", "ils", "ga", "pso"}));
}

TEST(CliSolve, RoutesOfEveryPlannerPassEvaluate) {
  for (const auto& info : planner_catalogue()) {
    for (const char* name :
         {"small.json", "closed_tour.json", "transit.json", "node_tasks.json", "mixed_ids.json"}) {
      SCOPED_TRACE(info.name + " on " + name);
      const TempDir dir;
      const std::string mission = std::string(AUVPLAN_TEST_DATA) + "/good/" + name;
      const std::string out = dir.file("route.json");
      const auto r = run_cli({"solve", mission, "--planner", info.name, "--time-limit", "0.05",
                              "--iterations", "50", "--seed", "3", "-q", "--out", out});
      // Every example mission has a feasible route; a planner may still miss it in 50
      // iterations (exit 1), but then it must say so and still write a valid file.
      ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
      const auto doc = nlohmann::json::parse(slurp(out));
      EXPECT_EQ(doc["format"], "auvplan-route/1");
      EXPECT_EQ(doc["planner"], info.name);
      const auto e = run_cli({"evaluate", out, "--mission", mission});
      if (r.exit_code == 0) {
        EXPECT_EQ(e.exit_code, 0) << e.out << e.err;
        EXPECT_EQ(doc["metrics"]["feasible"], true);
      } else {
        EXPECT_EQ(r.err_lines(), 1U) << r.err;
      }
      EXPECT_EQ(dir.entries().size(), 1U);  // the route, no temporary left behind
    }
  }
}

TEST(CliSolve, ACpuTimeLimitIsHonouredAndReported) {
  // `auto` with tour merging on a paper-style edge-profit mission, limited in CPU seconds.
  const TempDir dir;
  const std::string out = dir.file("route.json");
  const auto r = run_cli({"solve", std::string(AUVPLAN_TEST_DATA) + "/good/small.json",
                          "--time-limit", "0.05", "--cpu-time", "-q", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(doc["metrics"]["feasible"], true);
  // The run stops at its CPU limit (plus one step), not at some other clock's.
  EXPECT_LT(doc["cpu_seconds"].get<double>(), 0.5);
  const auto bad = run_cli(
      {"solve", std::string(AUVPLAN_TEST_DATA) + "/good/small.json", "--cpu-time=maybe", "-q"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

TEST(CliSolve, UnwritableOutputIsAnIoError) {
  const TempDir dir;
  const auto r = run_cli({"solve", std::string(AUVPLAN_TEST_DATA) + "/good/small.json",
                          "--time-limit", "0.01", "-q", "--out", dir.file("no/such/dir/r.json")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
}  // namespace auvplan
