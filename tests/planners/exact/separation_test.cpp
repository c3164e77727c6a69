// The separator's cuts are valid: no cut is violated by a convex combination of routes
// (every route of small random missions, enumerated), and the classic fractional point of
// two half-triangles joined by a perfect matching is cut off by a blossom.
#include "planners/exact/separation.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <vector>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/rng.hpp"
#include "planners/exact/instances.hpp"
#include "planners/exact/op_model.hpp"

namespace auvplan {
namespace {

// Every feasible simple route of a mission without transit legs.
class RouteEnumerator {
 public:
  explicit RouteEnumerator(const Mission& m) : m_(m), visited_(m.size(), 0) {}
  std::vector<Route> all() {
    routes_.clear();
    Route r;
    r.nodes.push_back(m_.start());
    visited_[static_cast<std::size_t>(m_.start())] = 1;
    dfs(r);
    return routes_;
  }

 private:
  void dfs(Route& r) {
    const NodeIndex u = r.nodes.back();
    for (const NodeIndex v : m_.neighbours(u)) {
      const bool closing = m_.closed_tour() && v == m_.start();
      if (!closing && visited_[static_cast<std::size_t>(v)] != 0) continue;
      r.nodes.push_back(v);
      if (validate(m_, r).ok()) routes_.push_back(r);
      if (!closing && v != m_.destination()) {
        visited_[static_cast<std::size_t>(v)] = 1;
        dfs(r);
        visited_[static_cast<std::size_t>(v)] = 0;
      }
      r.nodes.pop_back();
    }
  }

  const Mission& m_;
  std::vector<std::uint8_t> visited_;
  std::vector<Route> routes_;
};

void check_convex_combinations(const test_exact::RandomKind& kind, std::uint64_t first_seed,
                               int missions) {
  int checked = 0;
  for (int k = 0; k < missions; ++k) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(k);
    const Mission m(test_exact::random_spec(kind, seed));
    const exact::OpModel model(m);
    if (model.trivially_infeasible()) continue;
    std::vector<std::vector<double>> points;
    for (const Route& r : RouteEnumerator(m).all()) {
      std::vector<double> x = model.encode(r);
      if (!x.empty()) points.push_back(std::move(x));
    }
    if (points.size() < 2) continue;
    exact::Separator separator(model);
    separator.set_exact_blossoms(true);
    Rng rng(seed);
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<double> x(model.columns().size(), 0.0);
      const int parts = static_cast<int>(rng.between(2, 4));
      std::vector<double> w(static_cast<std::size_t>(parts));
      double sum = 0.0;
      for (double& v : w) sum += (v = rng.uniform(0.1, 1.0));
      for (int p = 0; p < parts; ++p) {
        const auto& pt = points[static_cast<std::size_t>(rng.below(points.size()))];
        for (std::size_t c = 0; c < x.size(); ++c)
          x[c] += w[static_cast<std::size_t>(p)] / sum * pt[c];
      }
      std::vector<exact::SparseRow> cuts;
      EXPECT_EQ(separator.separate(x.data(), cuts), 0) << fmt::format(
          "seed {} trial {}: a cut separates a convex combination of routes", seed, trial);
      ++checked;
    }
  }
  EXPECT_GT(checked, 40 * missions / 4);
}

TEST(ExactSeparation, NoCutSeparatesConvexCombinationsOfPaths) {
  check_convex_combinations({.n = 7, .edge_probability = 0.9, .node_tasks = true}, 2000, 12);
}

TEST(ExactSeparation, NoCutSeparatesConvexCombinationsOfTours) {
  check_convex_combinations({.n = 7, .edge_probability = 0.9, .node_tasks = true, .closed = true},
                            2100, 12);
}

// Two triangles {0,1,2}, {3,4,5} at 1/2 joined by the matching 0-3, 1-4, 2-5 at 1: degrees
// 2, every subtour cut satisfied, but the blossom x(E(H)) + x(T) <= |H| + 1 on H = {0,1,2}
// with the three matching edges as teeth reads 4.5 <= 4.
TEST(ExactSeparation, BlossomCutsOffTwoTriangles) {
  for (const bool exact : {false, true}) {
    MissionSpec spec =
        test_exact::random_spec({.n = 6, .edge_probability = 1.0, .closed = true}, 5);
    spec.time_available = 1e9;
    const Mission m(spec);
    const exact::OpModel model(m);
    std::vector<double> x(model.columns().size(), 0.0);
    for (NodeIndex i = 0; i < 6; ++i) x[static_cast<std::size_t>(model.node_col(i))] = 1.0;
    auto set = [&](NodeIndex a, NodeIndex b, double v) {
      const int pi = model.pair_of(a, b);
      ASSERT_GE(pi, 0);
      x[static_cast<std::size_t>(model.pairs()[static_cast<std::size_t>(pi)].travel[0])] = v;
    };
    for (const auto& [a, b] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}}) {
      set(a, b, 0.5);
    }
    for (const auto& [a, b] : {std::pair{0, 3}, {1, 4}, {2, 5}}) set(a, b, 1.0);
    exact::Separator separator(model);
    separator.set_exact_blossoms(exact);
    std::vector<exact::SparseRow> cuts;
    ASSERT_GT(separator.separate(x.data(), cuts), 0);
    EXPECT_GT(separator.stats().blossom, 0);
    for (const exact::SparseRow& r : cuts) {
      double lhs = 0.0;
      for (std::size_t k = 0; k < r.idx.size(); ++k)
        lhs += r.val[k] * x[static_cast<std::size_t>(r.idx[k])];
      EXPECT_TRUE(lhs > r.hi + 1e-6 || lhs < r.lo - 1e-6) << "a returned cut is not violated";
    }
  }
}

}  // namespace
}  // namespace auvplan
