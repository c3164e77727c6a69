// Swap: every delta equals the change the evaluator measures; improve_at improves.
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/swap.hpp"

namespace auvplan::search {
namespace {

using testing::expect_delta_is_measured_change;
using testing::expect_improve_at_improves;
using testing::for_each_case;
using testing::OperatorCase;

TEST(SwapOperator, DeltaIsTheMeasuredChange) {
  for_each_case(5, 7, [](OperatorCase& c) {
    const SearchRoute& r = c.route;
    for (int p = 1; p < r.legs(); ++p) {
      for (int q = p + 1; q < r.legs(); ++q) {
        const Delta d = Swap::evaluate(c.table, r, p, q, kInfinity);
        ASSERT_TRUE(d.ok) << c.name;
        SearchRoute after = r;
        Swap::apply(after, p, q, d);
        EXPECT_EQ(after.node(p), r.node(q));
        expect_delta_is_measured_change(c.mission, r, after, d, c.name + " swap");
      }
    }
  });
}

TEST(SwapOperator, ImproveAtImproves) { expect_improve_at_improves<Swap>(LocalSearchParams{}); }

}  // namespace
}  // namespace auvplan::search
