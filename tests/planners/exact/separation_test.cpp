// The separator's cuts are valid: no cut is violated by a convex combination of routes
// (every route of small random missions, enumerated), and the classic fractional point of
// two half-triangles joined by a perfect matching is cut off by a blossom.
#include "planners/exact/separation.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <initializer_list>
#include <tuple>
#include <vector>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/rng.hpp"
#include "planners/exact/instances.hpp"
#include "planners/exact/op_model.hpp"

namespace auvplan {
namespace {

using EdgeValues = std::vector<std::tuple<int, int, double>>;

// Two half triangles joined by a matching, a point a blossom cuts off: a closed tour
// through 0..5, or a path 0 -> `dest` (its ends at degree 1).
EdgeValues half_triangles(bool closed, int dest) {
  if (closed) {
    return {{0, 1, 0.5}, {1, 2, 0.5}, {0, 2, 0.5}, {3, 4, 0.5}, {4, 5, 0.5},
            {3, 5, 0.5}, {0, 3, 1.0}, {1, 4, 1.0}, {2, 5, 1.0}};
  }
  return {{0, 1, 0.5}, {0, 2, 0.5}, {1, 2, 0.5},    {1, 3, 1.0},
          {2, 4, 1.0}, {3, 4, 0.5}, {3, dest, 0.5}, {4, dest, 0.5}};
}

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

// The 0/1 vector of every route of `m` the model can encode.
std::vector<std::vector<double>> route_vectors(const Mission& m, const exact::OpModel& model) {
  std::vector<std::vector<double>> out;
  for (const Route& r : RouteEnumerator(m).all()) {
    std::vector<double> x = model.encode(r);
    if (!x.empty()) out.push_back(std::move(x));
  }
  return out;
}

void check_convex_combinations(const test_exact::RandomKind& kind, std::uint64_t first_seed,
                               int missions) {
  int checked = 0;
  for (int k = 0; k < missions; ++k) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(k);
    const Mission m(test_exact::random_spec(kind, seed));
    const exact::OpModel model(m);
    if (model.trivially_infeasible()) continue;
    const std::vector<std::vector<double>> points = route_vectors(m, model);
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

// Root cuts are rewritten after root fixing in their sparsest form on the columns left
// (Separator::reform): a reformed GSEC or blossom must still cut off the point it was found
// for, and must not cut off any route that avoids the fixed columns.
TEST(ExactSeparation, ReformedCutsStayViolatedAndValid) {
  for (const bool closed : {true, false}) {
    MissionSpec spec =
        test_exact::random_spec({.n = 6, .edge_probability = 1.0, .closed = closed}, 5);
    spec.time_available = 1e9;
    const Mission m(spec);
    const exact::OpModel model(m);
    const std::vector<std::vector<double>> routes = route_vectors(m, model);
    ASSERT_GT(routes.size(), 10U);
    // Points: (a) closed: two half-triangles joined by a matching (blossom); path 0 -> 5:
    // 0-3, 3-4-5 path with the triangle 0..2 at 1/2 ... (b) a subtour on {2, 3, 4} (GSEC).
    std::vector<std::vector<double>> points;
    auto point = [&](const EdgeValues& edges) {
      std::vector<double> x(model.columns().size(), 0.0);
      for (const auto& [a, b, v] : edges) {
        const int pi = model.pair_of(a, b);
        const exact::Pair& p = model.pairs()[static_cast<std::size_t>(pi)];
        x[static_cast<std::size_t>(p.travel[0])] = v;
        for (const NodeIndex e : {p.a, p.b})
          x[static_cast<std::size_t>(model.node_col(e))] += 0.5 * v;
      }
      for (NodeIndex i = 0; i < 6; ++i) {
        double& y = x[static_cast<std::size_t>(model.node_col(i))];
        if (!closed && (i == 0 || i == 5)) y = 1.0;  // path ends: degree 1, y = 1
        if (closed && i == 0) y = 1.0;
      }
      points.push_back(std::move(x));
    };
    point(half_triangles(closed, 5));
    if (closed) {
      point({{0, 1, 1.0}, {1, 5, 1.0}, {0, 5, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {2, 4, 1.0}});
    } else {
      point({{0, 5, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {2, 4, 1.0}});
    }
    Rng rng(closed ? 17 : 18);
    int reformed = 0;
    for (const auto& x : points) {
      exact::Separator separator(model);
      separator.set_exact_blossoms(true);
      separator.set_recording(true);
      std::vector<exact::SparseRow> cuts;
      ASSERT_GT(separator.separate(x.data(), cuts), 0);
      auto lhs = [](const exact::SparseRow& r, const std::vector<double>& v) {
        double a = 0.0;
        for (std::size_t k = 0; k < r.idx.size(); ++k)
          a += r.val[k] * v[static_cast<std::size_t>(r.idx[k])];
        return a;
      };
      for (int trial = 0; trial < 30; ++trial) {
        // Fix a random set of columns at zero in x (never a node column).
        std::vector<std::uint8_t> fixed(model.columns().size(), 0);
        for (std::size_t c = 0; c < fixed.size(); ++c) {
          if (x[c] == 0.0 && model.columns()[c].kind != exact::ColumnKind::Node && rng.chance(0.5))
            fixed[c] = 1;
        }
        separator.set_fixed(fixed);
        for (const exact::SparseRow& cut : cuts) {
          exact::SparseRow r = cut;
          separator.reform(r);
          for (const int c : r.idx)
            EXPECT_EQ(fixed[static_cast<std::size_t>(c)], 0) << "fixed column kept";
          const double a = lhs(r, x);
          EXPECT_TRUE(a > r.hi + 1e-6 || a < r.lo - 1e-6)
              << fmt::format("trial {}: the reformed cut no longer cuts x off", trial);
          for (const auto& route : routes) {
            bool avoids = true;
            for (std::size_t c = 0; c < fixed.size(); ++c)
              avoids = avoids && (fixed[c] == 0 || route[c] == 0.0);
            if (!avoids) continue;
            const double b = lhs(r, route);
            EXPECT_TRUE(b <= r.hi + 1e-9 && b >= r.lo - 1e-9)
                << fmt::format("trial {}: a reformed cut removes a route", trial);
          }
          ++reformed;
        }
      }
    }
    EXPECT_GT(reformed, 60);
  }
}

// Cuts written on a core (the other columns fixed, as a root LP before pricing), extended by
// the coefficient() of every column they were stripped of, hold for every route of the whole
// model and still cut off the point; the coefficients of the columns kept are those written.
TEST(ExactSeparation, CutsOnACoreExtendToValidCutsOfTheWholeModel) {
  int extended = 0;
  for (const bool closed : {true, false}) {
    for (std::uint64_t seed = 20; seed < 100; ++seed) {
      MissionSpec spec =
          test_exact::random_spec({.n = 7, .edge_probability = 1.0, .closed = closed}, seed);
      spec.time_available = 1e9;
      const Mission m(spec);
      const exact::OpModel model(m);
      const std::vector<std::vector<double>> routes = route_vectors(m, model);
      // A point off the routes that keeps the degree rows (the forms of a cut are equal only
      // there): the average of up to three routes avoiding a triangle a-b-c, plus that
      // triangle as a subtour (y = 1 on it); averaged routes also violate blossoms.
      Rng rng(seed);
      const auto a = static_cast<NodeIndex>(1 + rng.below(5));
      const auto b = static_cast<NodeIndex>(1 + a % 5);
      const auto c3 = static_cast<NodeIndex>(1 + b % 5);
      std::vector<const std::vector<double>*> avoiding;
      for (const auto& r : routes) {
        bool avoids = true;
        for (const NodeIndex v : {a, b, c3})
          avoids = avoids && r[static_cast<std::size_t>(model.node_col(v))] == 0.0;
        if (avoids) avoiding.push_back(&r);
      }
      ASSERT_FALSE(avoiding.empty());
      std::vector<double> x(model.columns().size(), 0.0);
      const int mixed = seed % 4 == 1 ? 1 + static_cast<int>(rng.below(3)) : 3;
      for (int k = 0; k < mixed; ++k) {
        const auto& r = *avoiding[rng.below(avoiding.size())];
        for (std::size_t c = 0; c < x.size(); ++c) x[c] += r[c] / mixed;
      }
      auto set_edges = [&](const EdgeValues& edges) {
        for (const auto& [u, v, value] : edges) {
          const exact::Pair& p = model.pairs()[static_cast<std::size_t>(model.pair_of(u, v))];
          x[static_cast<std::size_t>(p.travel[0])] = value;
        }
      };
      if (seed % 4 == 1) {
        set_edges({{a, b, 1.0}, {b, c3, 1.0}, {a, c3, 1.0}});
        for (const NodeIndex v : {a, b, c3}) x[static_cast<std::size_t>(model.node_col(v))] = 1.0;
      } else if (seed % 4 == 2) {
        // Two half triangles joined by a matching (a violated blossom; waypoint 6 unvisited):
        // a closed tour through 0..5, or a path 0 -> 6 with its ends at degree 1.
        std::fill(x.begin(), x.end(), 0.0);
        set_edges(half_triangles(closed, 6));
        for (NodeIndex v = 0; v < 7; ++v) {
          const bool visited = closed ? v < 6 : v != 5;
          x[static_cast<std::size_t>(model.node_col(v))] = visited ? 1.0 : 0.0;
        }
      } else if (seed % 4 == 3) {
        // A short route beside a subtour on 1..4 (the start's side the smaller: inner forms
        // on the rest).
        std::fill(x.begin(), x.end(), 0.0);
        set_edges({{1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {1, 4, 1.0}});
        if (closed) {
          set_edges({{0, 5, 1.0}, {5, 6, 1.0}, {0, 6, 1.0}});
        } else {
          set_edges({{0, 6, 1.0}});
        }
        for (NodeIndex v = 0; v < 7; ++v) {
          const bool visited = closed || v != 5;
          x[static_cast<std::size_t>(model.node_col(v))] = visited ? 1.0 : 0.0;
        }
      }  // else the averaged routes alone
      const double share = (seed / 4) % 2 == 0 ? 0.3 : 0.9;
      std::vector<std::uint8_t> fixed(model.columns().size(), 0);
      for (std::size_t c = 0; c < fixed.size(); ++c) {
        if (x[c] == 0.0 && model.columns()[c].kind == exact::ColumnKind::Travel &&
            rng.chance(share))
          fixed[c] = 1;
      }
      exact::Separator separator(model);
      separator.set_exact_blossoms(true);
      separator.set_recording(true);
      separator.set_fixed(fixed);
      std::vector<exact::SparseRow> cuts;
      separator.separate(x.data(), cuts);
      for (const exact::SparseRow& cut : cuts) {
        if (cut.tag < 0) continue;
        SCOPED_TRACE(fmt::format("closed {} seed {} tag {}", closed, seed, cut.tag));
        std::vector<double> row(model.columns().size(), 0.0);
        for (std::size_t k = 0; k < cut.idx.size(); ++k) {
          const auto c = static_cast<std::size_t>(cut.idx[k]);
          EXPECT_EQ(fixed[c], 0) << "a fixed column is written";
          row[c] = cut.val[k];
          if (model.columns()[c].kind == exact::ColumnKind::Travel) {
            EXPECT_EQ(separator.coefficient(cut.tag, cut.idx[k]), cut.val[k]);
          }
        }
        for (std::size_t c = 0; c < row.size(); ++c) {
          if (fixed[c] != 0) row[c] = separator.coefficient(cut.tag, static_cast<int>(c));
        }
        std::vector<double> dual_sum(row.size(), 0.0);
        separator.add_dual(cut.tag, 2.0, dual_sum);
        for (std::size_t c = 0; c < row.size(); ++c) {
          if (model.columns()[c].kind == exact::ColumnKind::Travel) {
            EXPECT_EQ(dual_sum[c], 2.0 * row[c]) << "add_dual and coefficient disagree";
          }
        }
        auto lhs = [&](const std::vector<double>& v) {
          double a = 0.0;
          for (std::size_t c = 0; c < row.size(); ++c) a += row[c] * v[c];
          return a;
        };
        const double a = lhs(x);
        EXPECT_TRUE(a > cut.hi + 1e-6 || a < cut.lo - 1e-6) << "the point is no longer cut off";
        for (const auto& route : routes) {
          const double b = lhs(route);
          ASSERT_TRUE(b <= cut.hi + 1e-9 && b >= cut.lo - 1e-9)
              << "an extended cut removes a route";
        }
        ++extended;
      }
    }
  }
  EXPECT_GT(extended, 20);
}

}  // namespace
}  // namespace auvplan
