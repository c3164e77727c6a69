// Replacement in place: every delta equals the change the evaluator measures, and the best
// replacement search() returns is one that fits and gains weight.
#include <gtest/gtest.h>

#include <vector>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/replacement.hpp"

namespace auvplan::search {
namespace {

using testing::expect_delta_is_measured_change;
using testing::for_each_case;
using testing::OperatorCase;

TEST(ReplacementOperator, DeltaIsTheMeasuredChange) {
  for_each_case(4, 6, [](OperatorCase& c) {
    const SearchRoute& r = c.route;
    std::vector<NodeIndex> unvisited;
    for (NodeIndex k = 0; k < static_cast<NodeIndex>(c.mission.size()); ++k) {
      if (!r.visited(k)) unvisited.push_back(k);
    }
    ASSERT_GE(unvisited.size(), 3U);
    for (int p = 1; p < r.legs(); ++p) {
      for (int len = 1; len <= 2; ++len) {
        for (int count = 1; count <= 3; ++count) {
          const Delta d =
              Replacement::evaluate(c.table, r, p, len, unvisited.data(), count, kInfinity);
          if (!d.ok) continue;
          Replacement::Best b;
          b.p = p;
          b.len = len;
          std::copy(unvisited.begin(), unvisited.begin() + count, b.ks);
          b.count = count;
          b.d = d;
          SearchRoute after = r;
          Replacement::apply(after, b);
          EXPECT_EQ(after.legs(), r.legs() - len + count);
          expect_delta_is_measured_change(c.mission, r, after, d, c.name + " replacement");
        }
      }
    }
  });
}

TEST(ReplacementOperator, SearchFindsAReplacementThatFitsAndGains) {
  int found = 0;
  for_each_case(
      5, 4,
      [&](OperatorCase& c) {
        LocalSearchParams params;
        params.run_moves = true;
        SearchState s = c.state(params);
        const SearchRoute& r = c.route;
        if (r.time() > c.table.budget()) return;
        s.collect_free(r);
        const double slack = c.table.budget() - r.time();
        double best_gain = kWeightEps;
        Replacement::Best b;
        Replacement::search(s, r, slack, best_gain, b);
        if (b.p < 0) return;
        ++found;
        SearchRoute after = r;
        Replacement::apply(after, b);
        expect_delta_is_measured_change(c.mission, r, after, b.d, c.name + " best");
        EXPECT_LE(after.time(), c.table.budget()) << c.name;
        if (b.d.dw > kWeightEps) {
          EXPECT_DOUBLE_EQ(best_gain, b.d.dw);
        }
      },
      0.5);
  EXPECT_GT(found, 0);
}

}  // namespace
}  // namespace auvplan::search
