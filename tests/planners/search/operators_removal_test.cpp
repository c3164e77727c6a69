// Removal: every delta equals the change the evaluator measures, and
// improve_at applies only what improves.
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/removal.hpp"

namespace auvplan::search {
namespace {

using testing::expect_delta_is_measured_change;
using testing::expect_improve_at_applies_only_improvements;
using testing::for_each_case;
using testing::OperatorCase;

TEST(RemovalOperator, DeltaIsTheMeasuredChange) {
  for_each_case(6, 7, [](OperatorCase& c) {
    const SearchRoute& r = c.route;
    for (int p = 1; p < r.legs(); ++p) {
      const Delta d = Removal::evaluate(c.table, r, p, kInfinity);
      ASSERT_TRUE(d.ok) << c.name;
      SearchRoute after = r;
      Removal::apply(after, p, d);
      EXPECT_FALSE(after.visited(r.node(p)));
      expect_delta_is_measured_change(c.mission, r, after, d, c.name + " removal");
    }
  });
}

TEST(RemovalOperator, ImproveAtAppliesOnlyImprovements) {
  expect_improve_at_applies_only_improvements<Removal>(false);
}

}  // namespace
}  // namespace auvplan::search
