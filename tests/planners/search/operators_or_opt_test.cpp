// Or-opt: every delta equals the change the evaluator measures; improve_at improves, and
// moves nothing without segments.
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/or_opt.hpp"

namespace auvplan::search {
namespace {

using testing::expect_delta_is_measured_change;
using testing::expect_improve_at_improves;
using testing::for_each_case;
using testing::OperatorCase;

TEST(OrOptOperator, DeltaIsTheMeasuredChange) {
  for_each_case(4, 7, [](OperatorCase& c) {
    const SearchRoute& r = c.route;
    for (int i = 1; i < r.legs(); ++i) {
      for (int e = i; e < std::min(r.legs(), i + 3); ++e) {
        for (int p = 0; p < r.legs(); ++p) {
          if (p >= i - 1 && p <= e) continue;
          for (const bool reversed : {false, true}) {
            const Delta d = OrOpt::evaluate(c.table, r, i, e, p, reversed, kInfinity);
            if (!d.ok) continue;
            SearchRoute after = r;
            OrOpt::apply(after, i, e, p, reversed, d);
            EXPECT_EQ(after.legs(), r.legs());
            expect_delta_is_measured_change(c.mission, r, after, d, c.name + " or-opt");
          }
        }
      }
    }
  });
}

TEST(OrOptOperator, ImproveAtImproves) { expect_improve_at_improves<OrOpt>(LocalSearchParams{}); }

TEST(OrOptOperator, NoSegmentsMeansNoMove) {
  // or_opt_max 0: Or-opt has nothing to move.
  for_each_case(3, 7, [](OperatorCase& c) {
    LocalSearchParams params;
    params.or_opt_max = 0;
    SearchState s = c.state(params);
    for (int p = 0; p <= c.route.legs(); ++p) {
      SearchRoute r = c.route;
      EXPECT_FALSE(OrOpt::improve_at(s, r, p));
    }
  });
}

}  // namespace
}  // namespace auvplan::search
