// The ruins remove waypoints (a run, random ones, a neighbourhood) and make them tabu, the
// route's totals those the evaluator measures.
#include <gtest/gtest.h>

#include <vector>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/ruin.hpp"

namespace auvplan::search {
namespace {

using testing::expect_totals_are_evaluated;
using testing::for_each_case;
using testing::OperatorCase;

/// A ruin removes between 1 and `count` waypoints, all of them tabu afterwards.
template <typename Ruin>
void expect_ruin_removes_tabu_waypoints(Ruin ruin) {
  int removed = 0;
  for_each_case(4, 9, [&](OperatorCase& c) {
    SearchState s = c.state();
    SearchRoute r = c.route;
    Rng rng(11);
    ruin(s, r, rng, 3);
    const int gone = c.route.legs() - r.legs();
    EXPECT_GE(gone, 0) << c.name;
    EXPECT_LE(gone, 3) << c.name;
    removed += gone;
    for (const NodeIndex v : c.route.nodes()) {
      if (!r.visited(v)) {
        EXPECT_TRUE(s.tabu(v)) << c.name;
      }
    }
    for (const NodeIndex v : r.nodes()) EXPECT_TRUE(c.route.visited(v)) << c.name;
    expect_totals_are_evaluated(c.mission, r, c.name);
  });
  EXPECT_GT(removed, 0);
}

TEST(RuinOperator, SegmentRemovesTabuWaypoints) {
  expect_ruin_removes_tabu_waypoints(
      [](SearchState& s, SearchRoute& r, Rng& rng, int n) { Ruin::segment(s, r, rng, n); });
}

TEST(RuinOperator, RandomRemovesTabuWaypoints) {
  expect_ruin_removes_tabu_waypoints(
      [](SearchState& s, SearchRoute& r, Rng& rng, int n) { Ruin::random(s, r, rng, n); });
}

TEST(RuinOperator, SpatialRemovesTabuWaypoints) {
  expect_ruin_removes_tabu_waypoints(
      [](SearchState& s, SearchRoute& r, Rng& rng, int n) { Ruin::spatial(s, r, rng, n); });
}

TEST(RuinOperator, SegmentRemovesConsecutiveWaypoints) {
  for_each_case(4, 9, [](OperatorCase& c) {
    SearchState s = c.state();
    SearchRoute r = c.route;
    Rng rng(5);
    Ruin::segment(s, r, rng, 3);
    // Complete graphs: every removal succeeds, so the gone waypoints are one run.
    std::vector<int> gone;
    for (int p = 1; p < c.route.legs(); ++p) {
      if (!r.visited(c.route.node(p))) gone.push_back(p);
    }
    if (gone.empty()) return;
    EXPECT_EQ(gone.back() - gone.front() + 1, static_cast<int>(gone.size())) << c.name;
  });
}

}  // namespace
}  // namespace auvplan::search
