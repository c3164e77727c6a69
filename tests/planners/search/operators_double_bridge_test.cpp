// The double bridge: A B C D -> A C B D, the waypoints kept, the route's totals those the
// evaluator measures.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "planners/search/operator_fixtures.hpp"
#include "planners/search/operators/double_bridge.hpp"

namespace auvplan::search {
namespace {

using testing::expect_totals_are_evaluated;
using testing::for_each_case;
using testing::OperatorCase;

std::vector<NodeIndex> sorted(std::vector<NodeIndex> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(DoubleBridgeOperator, MovesTwoSegmentsAndKeepsTheWaypoints) {
  for_each_case(4, 10, [](OperatorCase& c) {
    const SearchRoute& r = c.route;
    ASSERT_GE(r.legs(), 8);
    const int p1 = 2;
    const int p2 = 5;
    const int p3 = 8;
    if (!DoubleBridge::feasible(c.table, r, p1, p2, p3)) return;
    SearchRoute after = r;
    DoubleBridge::apply(after, p1, p2, p3);
    // A B C D -> A C B D with B = [p1, p2), C = [p2, p3).
    std::vector<NodeIndex> expected(r.nodes().begin(), r.nodes().begin() + p1);
    expected.insert(expected.end(), r.nodes().begin() + p2, r.nodes().begin() + p3);
    expected.insert(expected.end(), r.nodes().begin() + p1, r.nodes().begin() + p2);
    expected.insert(expected.end(), r.nodes().begin() + p3, r.nodes().end());
    EXPECT_EQ(after.nodes(), expected) << c.name;
    expect_totals_are_evaluated(c.mission, after, c.name);
    SearchState s = c.state();
    SearchRoute drawn = r;
    Rng rng(3);
    if (DoubleBridge::run(s, drawn, rng)) {
      EXPECT_EQ(sorted(drawn.nodes()), sorted(r.nodes())) << c.name;
      expect_totals_are_evaluated(c.mission, drawn, c.name);
    }
  });
}

}  // namespace
}  // namespace auvplan::search
