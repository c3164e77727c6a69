// Ratio insertion: every delta equals the change the evaluator measures, and run() inserts
// until nothing that gains weight fits (with and without transit).
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/insertion.hpp"

namespace auvplan::search {
namespace {

using testing::expect_delta_is_measured_change;
using testing::for_each_case;
using testing::OperatorCase;

TEST(RatioInsertionOperator, DeltaIsTheMeasuredChange) {
  for_each_case(5, 5, [](OperatorCase& c) {
    const SearchRoute& r = c.route;
    for (NodeIndex k = 0; k < static_cast<NodeIndex>(c.mission.size()); ++k) {
      if (r.visited(k)) continue;
      for (int p = 0; p < r.legs(); ++p) {
        const Delta d = RatioInsertion::evaluate(c.table, r, k, p, kInfinity);
        ASSERT_TRUE(d.ok) << c.name;  // complete graphs
        SearchRoute after = r;
        RatioInsertion::apply(after, k, p, d);
        EXPECT_EQ(after.position(k), p + 1);
        expect_delta_is_measured_change(c.mission, r, after, d, c.name + " insertion");
      }
    }
  });
}

TEST(RatioInsertionOperator, RunInsertsUntilNothingFits) {
  int inserted = 0;
  for_each_case(
      5, 2,
      [&](OperatorCase& c) {
        SearchState s = c.state();
        RatioInsertion insertion(c.table.size());
        ExchangeOps ops;
        SearchRoute r = c.route;
        if (r.time() > c.table.budget()) return;
        const bool any = insertion.run(s, r, ops, true);
        EXPECT_EQ(any, r.legs() > c.route.legs()) << c.name;
        inserted += r.legs() - c.route.legs();
        EXPECT_LE(r.time(), c.table.budget()) << c.name;
        testing::expect_totals_are_evaluated(c.mission, r, c.name);
        const double slack = c.table.budget() - r.time();
        for (NodeIndex k = 0; k < static_cast<NodeIndex>(c.mission.size()); ++k) {
          if (r.visited(k) || !c.table.reachable(k)) continue;
          for (int p = 0; p < r.legs(); ++p) {
            const Delta d = RatioInsertion::evaluate(c.table, r, k, p, slack);
            EXPECT_FALSE(d.ok && d.dw > kWeightEps && d.dt <= slack)
                << c.name << ": " << k << " still fits into leg " << p;
          }
        }
        // The recording scan leaves every free waypoint's best insertion by weight.
        if (!c.table.allow_transit()) {
          EXPECT_TRUE(ops.spend_ready);
          for (const ExchangeOp& op : ops.spend) {
            const Delta d = RatioInsertion::evaluate(c.table, r, op.k, op.p, kInfinity);
            EXPECT_NEAR(d.dt, op.dt, testing::kDeltaTol) << c.name;
            EXPECT_NEAR(d.dw, op.dw, testing::kDeltaTol) << c.name;
          }
        }
      },
      0.5);
  EXPECT_GT(inserted, 0);
}

}  // namespace
}  // namespace auvplan::search
