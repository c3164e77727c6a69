// `auvplan simulate --event`: the scripted events are checked in the order the runs meet
// them, each against the mission as the earlier ones changed it.

#include <gtest/gtest.h>

#include "cli/cli_run.hpp"

namespace auvplan {
namespace {

using testing::run_cli;

std::vector<std::string> simulate(std::initializer_list<const char*> events) {
  std::vector<std::string> args = {"simulate",
                                   std::string(AUVPLAN_TEST_DATA) + "/good/small.json",
                                   "--runs",
                                   "2",
                                   "--planner",
                                   "repair",
                                   "--initial-time-limit",
                                   "0.05"};
  for (const char* e : events) {
    args.emplace_back("--event");
    args.emplace_back(e);
  }
  return args;
}

TEST(CliSimulate, AnEdgeAddedByAnEarlierEventCanBeClosedLater) {
  // s-d is no edge of small.json: the first event makes it.
  const auto r = run_cli(simulate({"add:s-d:5:2@0", "close:s-d@0"}));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("waypoint "), std::string::npos) << r.out;
}

TEST(CliSimulate, AClosedEdgeCannotBeSlowedLaterOneLineExitTwo) {
  const auto r = run_cli(simulate({"close:s-b@0", "slow:s-b*2@10"}));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines(), 1U) << r.err;
  EXPECT_EQ(r.err,
            "auvplan: error: --event slow:s-b*2@10: edge \"s\"-\"b\" was closed by an earlier "
            "event; it cannot be slowed\n");
  // Refused before the route is planned: nothing else is printed.
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace auvplan
