// Run removal: every delta equals the change the evaluator measures, and improve_at applies
// only what improves.
#include <gtest/gtest.h>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/run_removal.hpp"

namespace auvplan::search {
namespace {

using testing::expect_delta_is_measured_change;
using testing::expect_improve_at_applies_only_improvements;
using testing::for_each_case;
using testing::OperatorCase;

TEST(RunRemovalOperator, DeltaIsTheMeasuredChange) {
  for_each_case(6, 7, [](OperatorCase& c) {
    const SearchRoute& r = c.route;
    for (int q = 1; q + 2 <= r.legs(); ++q) {
      const Delta d = RunRemoval::evaluate(c.table, r, q, kInfinity);
      if (!d.ok) continue;  // a closed tour keeps three legs
      SearchRoute after = r;
      RunRemoval::apply(after, q, d);
      EXPECT_EQ(after.legs(), r.legs() - 2);
      expect_delta_is_measured_change(c.mission, r, after, d, c.name + " run removal");
    }
  });
}

TEST(RunRemovalOperator, ImproveAtAppliesOnlyImprovements) {
  expect_improve_at_applies_only_improvements<RunRemoval>(true);
}

}  // namespace
}  // namespace auvplan::search
