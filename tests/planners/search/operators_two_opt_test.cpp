// 2-opt: every delta equals the change the evaluator measures; improve_at improves.
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/two_opt.hpp"

namespace auvplan::search {
namespace {

using testing::expect_delta_is_measured_change;
using testing::expect_improve_at_improves;
using testing::for_each_case;
using testing::OperatorCase;

TEST(TwoOptOperator, DeltaIsTheMeasuredChange) {
  for_each_case(5, 7, [](OperatorCase& c) {
    const SearchRoute& r = c.route;
    for (int i = 0; i < r.legs(); ++i) {
      for (int j = i + 2; j < r.legs(); ++j) {
        const Delta d = TwoOpt::evaluate(c.table, r, i, j, kInfinity);
        if (!d.ok) continue;  // a reversed leg has no edge (directed times)
        SearchRoute after = r;
        TwoOpt::apply(after, i, j, d);
        EXPECT_EQ(after.node(i + 1), r.node(j));
        expect_delta_is_measured_change(c.mission, r, after, d, c.name + " 2-opt");
      }
    }
  });
}

TEST(TwoOptOperator, ImproveAtImproves) { expect_improve_at_improves<TwoOpt>(LocalSearchParams{}); }

}  // namespace
}  // namespace auvplan::search
