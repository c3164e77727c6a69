// A forced insertion adds one pinned waypoint (or two through a neighbour), the route's
// totals those the evaluator measures.
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/force_insert.hpp"

namespace auvplan::search {
namespace {

using testing::expect_totals_are_evaluated;
using testing::for_each_case;
using testing::OperatorCase;

TEST(ForceInsertOperator, AddsOnePinnedWaypoint) {
  for_each_case(4, 5, [](OperatorCase& c) {
    SearchState s = c.state();
    SearchRoute r = c.route;
    Rng rng(7);
    if (!ForceInsert::run(s, r, rng)) return;
    // One waypoint, or two when no leg reaches it directly (then through a neighbour).
    const int added = r.legs() - c.route.legs();
    EXPECT_TRUE(added == 1 || added == 2) << c.name;
    for (const NodeIndex v : r.nodes()) {
      if (!c.route.visited(v)) {
        EXPECT_TRUE(s.pinned(v)) << c.name;
      }
    }
    expect_totals_are_evaluated(c.mission, r, c.name);
  });
}

}  // namespace
}  // namespace auvplan::search
