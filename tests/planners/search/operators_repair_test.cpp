// Repair: a route over time is made to fit by dropping waypoints or task legs, its totals
// those the evaluator measures; what fits is left alone.
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/repair.hpp"

namespace auvplan::search {
namespace {

using testing::for_each_case;
using testing::OperatorCase;

TEST(RepairOperator, MakesAnOverTimeRouteFit) {
  int repaired = 0;
  for_each_case(
      6, 9,
      [&](OperatorCase& c) {
        SearchState s = c.state();
        SearchRoute r = c.route;
        const bool over = r.time() > c.table.budget();
        if (!Repair::run(s, r)) return;  // nothing left to drop (a closed tour of 3 legs)
        EXPECT_LE(r.time(), c.table.budget()) << c.name;
        testing::expect_totals_are_evaluated(c.mission, r, c.name);
        if (!over) {
          EXPECT_EQ(r.nodes(), c.route.nodes()) << c.name;
          return;
        }
        ++repaired;
        // Only drops: every waypoint left was on the route, in the same order.
        int q = 0;
        for (const NodeIndex v : r.nodes()) {
          while (q < static_cast<int>(c.route.nodes().size()) && c.route.node(q) != v) ++q;
          EXPECT_LT(q, static_cast<int>(c.route.nodes().size())) << c.name;
        }
      },
      0.3);
  EXPECT_GT(repaired, 0);
}

}  // namespace
}  // namespace auvplan::search
