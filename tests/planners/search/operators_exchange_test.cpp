// Exchange: an insertion paid for by a removal that does not conflict with it changes the
// route by the sum of their deltas (as the evaluator measures it), and run() improves.
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/exchange.hpp"

namespace auvplan::search {
namespace {

using testing::for_each_case;
using testing::OperatorCase;

TEST(ExchangeOperator, NonConflictingPairsChangeTheRouteByTheSumOfTheirDeltas) {
  int pairs = 0;
  for_each_case(4, 6, [&](OperatorCase& c) {
    const SearchRoute& r = c.route;
    SearchState s = c.state();
    for (NodeIndex k = 0; k < static_cast<NodeIndex>(c.mission.size()); ++k) {
      if (r.visited(k)) continue;
      for (int p = 0; p < r.legs(); ++p) {
        const Delta in = insert_delta(c.table, r, k, p, kInfinity);
        const ExchangeOp spend{ExchangeOp::Insert, p, k, in.dt, in.dw, {in.modes[0], in.modes[1]}};
        for (int q = 1; q < r.legs(); ++q) {
          const Delta out = remove_delta(c.table, r, q, kInfinity);
          if (!out.ok) continue;
          const ExchangeOp free{ExchangeOp::Remove, q, -1, out.dt, out.dw, {out.modes[0], 0}};
          const bool conflict = Exchange::conflict(spend, free);
          // A removal touches legs q-1 and q: the insertion's leg p must be neither.
          EXPECT_EQ(conflict, p == q - 1 || p == q) << c.name;
          if (conflict) continue;
          SearchRoute after = r;
          Exchange::apply(s, after, spend, &free);
          Delta sum;
          sum.ok = true;
          sum.dt = in.dt + out.dt;
          sum.dw = in.dw + out.dw;
          testing::expect_delta_is_measured_change(c.mission, r, after, sum, c.name + " pair");
          ++pairs;
        }
      }
    }
  });
  EXPECT_GT(pairs, 0);
}

TEST(ExchangeOperator, RunImprovesAndFits) {
  int exchanged = 0;
  for_each_case(
      5, 4,
      [&](OperatorCase& c) {
        SearchState s = c.state();
        ExchangeOps ops;
        SearchRoute r = c.route;
        if (r.time() > c.table.budget()) return;
        if (!Exchange::run(s, r, ops, false)) {
          EXPECT_EQ(r.nodes(), c.route.nodes()) << c.name;
          return;
        }
        ++exchanged;
        EXPECT_LE(r.time(), c.table.budget()) << c.name;
        // More weight, or (unit scores) as much in less time.
        EXPECT_TRUE(r.weight() > c.route.weight() + kWeightEps ||
                    (r.weight() >= c.route.weight() - kWeightEps && r.time() < c.route.time()))
            << c.name;
        testing::expect_totals_are_evaluated(c.mission, r, c.name);
      },
      0.4);
  EXPECT_GT(exchanged, 0);
}

}  // namespace
}  // namespace auvplan::search
