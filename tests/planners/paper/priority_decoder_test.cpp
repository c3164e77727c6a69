#include "auvplan/planners/paper/priority_decoder.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "auvplan/eval/validator.hpp"
#include "planners/paper/test_missions.hpp"

namespace auvplan {
namespace {

using testing::graph_spec;

// Waypoint indices of `route` as the 1-based ids the tests are written in.
std::vector<int> ids(const Mission& m, const std::vector<NodeIndex>& route) {
  std::vector<int> out;
  for (const NodeIndex i : route) out.push_back(std::stoi(m.waypoint(i).id));
  return out;
}

// One priority per waypoint, 1-based: u[0] is waypoint "1".
std::vector<double> by_id(const Mission& m, const std::vector<double>& u) {
  std::vector<double> out(m.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    out[static_cast<std::size_t>(m.find(std::to_string(k + 1)))] = u[k];
  }
  return out;
}

TEST(PriorityDecoder, ReproducesFigure5) {
  // An adjacency consistent with Fig. 5: node 1's neighbours are {2, 3, 4, 5}; from 3 the
  // best unvisited neighbour is 8, from 8 it is 13, from 13 the destination 18.
  const Mission m(graph_spec(
      18, {{1, 2},  {1, 3},   {1, 4},   {1, 5},   {3, 6},   {3, 7},   {3, 8},   {8, 12}, {8, 13},
           {8, 14}, {13, 10}, {13, 16}, {13, 18}, {2, 6},   {4, 7},   {5, 9},   {6, 10}, {7, 11},
           {9, 17}, {10, 15}, {11, 15}, {12, 16}, {14, 17}, {15, 18}, {17, 18}, {16, 18}}));
  ASSERT_EQ(ids(m, {m.neighbours(m.find("1")).begin(), m.neighbours(m.find("1")).end()}),
            (std::vector<int>{2, 3, 4, 5}));
  const std::vector<double> u =
      by_id(m, {44, -38, 76, -78, 18, 47, 42, 61, 66, -69, -25, -93, 58, -15, 11, -43, 81, 97});
  PriorityDecoder decoder(m);
  std::vector<NodeIndex> route;
  EXPECT_EQ(decoder.decode(u, route), DecodeEnd::Destination);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 3, 8, 13, 18}));
  EXPECT_TRUE(validate(m, Route{route, {}}).ok());
}

TEST(PriorityDecoder, TiesGoToTheLowestIndex) {
  const Mission m(graph_spec(4, {{1, 2}, {1, 3}, {2, 4}, {3, 4}}));
  PriorityDecoder decoder(m);
  std::vector<NodeIndex> route;
  decoder.decode(by_id(m, {0, 5, 5, 0}), route);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 2, 4}));
}

TEST(PriorityDecoder, DeadEndReplacesTheLastNodeByTheDestination) {
  // 1 -> 2 -> 3 is a dead end (3's only neighbour 2 is visited); 5 hangs off 4.
  const Mission m(graph_spec(5, {{1, 2}, {2, 3}, {1, 4}, {4, 5}}));
  PriorityDecoder decoder(m);
  std::vector<NodeIndex> route;
  EXPECT_EQ(decoder.decode(by_id(m, {0, 50, 40, 10, 0}), route), DecodeEnd::DeadEnd);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 2, 5}));
  // The repaired route is left infeasible for the cost function to punish.
  EXPECT_TRUE(validate(m, Route{route, {}}).violates(Criterion::MissingEdge));
  // With 4 preferred, the same graph decodes to a valid route.
  EXPECT_EQ(decoder.decode(by_id(m, {0, 10, 40, 50, 0}), route), DecodeEnd::Destination);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 4, 5}));
}

TEST(PriorityDecoder, IsolatedStartGetsTheDestinationAppended) {
  const Mission m(graph_spec(3, {{2, 3}}));
  PriorityDecoder decoder(m);
  std::vector<NodeIndex> route;
  EXPECT_EQ(decoder.decode(by_id(m, {1, 2, 3}), route), DecodeEnd::DeadEnd);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 3}));
}

TEST(PriorityDecoder, LengthLimitReplacesTheLastNodeByTheDestination) {
  const Mission m(graph_spec(5, {{1, 2}, {2, 3}, {3, 4}, {4, 5}}));
  std::vector<NodeIndex> route;
  PriorityDecoder paper_limit(m);
  EXPECT_EQ(paper_limit.max_nodes(), 5U);
  EXPECT_EQ(paper_limit.decode(by_id(m, {0, 1, 1, 1, 1}), route), DecodeEnd::Destination);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 2, 3, 4, 5}));
  PriorityDecoder short_limit(m, 3);
  EXPECT_EQ(short_limit.decode(by_id(m, {0, 1, 1, 1, 1}), route), DecodeEnd::LengthLimit);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 2, 5}));
}

TEST(PriorityDecoder, ClosedTourReturnsWhenTheStartOutranksTheRest) {
  // Square 1-2-3-4 with the chord 1-3; start = destination = 1.
  const Mission m(graph_spec(4, {{1, 2}, {2, 3}, {3, 4}, {4, 1}, {1, 3}}, 1, 1));
  PriorityDecoder decoder(m);
  EXPECT_EQ(decoder.max_nodes(), 5U);
  std::vector<NodeIndex> route;
  // The start's own priority (0) is below 4's (30): the tour goes round.
  EXPECT_EQ(decoder.decode(by_id(m, {0, 50, 40, 30}), route), DecodeEnd::Destination);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 2, 3, 4, 1}));
  EXPECT_TRUE(validate(m, Route{route, {}}).ok());
  // Start priority 35 > 30: it closes from 3.
  decoder.decode(by_id(m, {35, 50, 40, 30}), route);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 2, 3, 1}));
  EXPECT_TRUE(validate(m, Route{route, {}}).ok());
  // However high the start ranks, it is not eligible right after the first leg: no [1,2,1].
  decoder.decode(by_id(m, {100, 50, -10, 30}), route);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 2, 3, 1}));
}

TEST(PriorityDecoder, ClosedTourDeadEndIsRepairedToTheStart) {
  const Mission m(graph_spec(3, {{1, 2}, {2, 3}}, 1, 1));
  PriorityDecoder decoder(m);
  std::vector<NodeIndex> route;
  EXPECT_EQ(decoder.decode(by_id(m, {0, 10, 20}), route), DecodeEnd::DeadEnd);
  EXPECT_EQ(ids(m, route), (std::vector<int>{1, 2, 1}));
  // The only way back is the edge just used: [1, 2, 1] repeats it.
  EXPECT_TRUE(validate(m, Route{route, {}}).violates(Criterion::RepeatedEdge));
}

TEST(PriorityDecoder, DecodedRoutesAreSimpleAndEndAtTheDestination) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    testing::RandomMissionOptions o;
    o.closed = seed % 2 == 0;
    o.nodes = 25;
    o.edges = 80;
    const Mission m(testing::random_spec(seed, o));
    PriorityDecoder decoder(m);
    Rng rng(seed);
    std::vector<double> u(m.size());
    std::vector<NodeIndex> route;
    for (int draw = 0; draw < 50; ++draw) {
      for (double& x : u) x = rng.uniform(-100, 100);
      const DecodeEnd end = decoder.decode(u, route);
      ASSERT_GE(route.size(), 2U);
      ASSERT_LE(route.size(), decoder.max_nodes());
      EXPECT_EQ(route.front(), m.start());
      EXPECT_EQ(route.back(), m.destination());
      const ValidationReport r = validate(m, Route{route, {}});
      EXPECT_FALSE(r.violates(Criterion::RepeatedNode)) << r.summary();
      if (end == DecodeEnd::Destination) {
        EXPECT_FALSE(r.violates(Criterion::MissingEdge)) << r.summary();
        EXPECT_FALSE(r.violates(Criterion::RepeatedEdge)) << r.summary();
      }
    }
  }
}

TEST(PriorityDecoder, PrioritiesForRouteDecodeBackToTheRoute) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    testing::RandomMissionOptions o;
    o.closed = seed % 2 == 1;
    const Mission m(testing::random_spec(seed, o));
    PriorityDecoder decoder(m);
    Rng rng(seed + 100);
    std::vector<double> u(m.size());
    std::vector<NodeIndex> route;
    std::vector<NodeIndex> again;
    for (int draw = 0; draw < 20; ++draw) {
      for (double& x : u) x = rng.uniform(-100, 100);
      if (decoder.decode(u, route) != DecodeEnd::Destination) continue;
      const std::vector<double> back = priorities_for_route(m, Route{route, {}});
      for (const double x : back) {
        EXPECT_GE(x, -100.0);
        EXPECT_LE(x, 100.0);
      }
      decoder.decode(back, again);
      EXPECT_EQ(again, route);
    }
  }
}

}  // namespace
}  // namespace auvplan
