// Google Benchmark of the auto planner's move evaluation on a G2-sized paper mission
// (100 waypoints, 98% of pairs joined, a task on every edge): every delta is O(1), so the
// time per evaluation does not grow with the route length (compare the route sizes).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/rng.hpp"
#include "paper_missions.hpp"
#include "planners/search/leg_table.hpp"
#include "planners/search/local_search.hpp"
#include "planners/search/moves.hpp"
#include "planners/search/neighbours.hpp"
#include "planners/search/search_route.hpp"

namespace {

using namespace auvplan;
using namespace auvplan::search;

struct Fixture {
  Mission mission = bench::paper_mission(100, 7, 0.98, false);
  LegTable table{mission};

  /// A route through `interior` waypoints in index order (feasibility is irrelevant here).
  SearchRoute route(int interior) const {
    std::vector<NodeIndex> nodes{mission.start()};
    for (NodeIndex v = 1; v <= interior; ++v) nodes.push_back(v);
    nodes.push_back(mission.destination());
    SearchRoute r;
    r.assign(table, nodes, {});
    return r;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_InsertDelta(benchmark::State& state) {
  const Fixture& f = fixture();
  const SearchRoute r = f.route(static_cast<int>(state.range(0)));
  const NodeIndex k = 98;  // not on the route
  int p = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(insert_delta(f.table, r, k, p, 1e9));
    if (++p == r.legs()) p = 0;
  }
}
BENCHMARK(BM_InsertDelta)->Arg(10)->Arg(40)->Arg(90);

void BM_RemoveDelta(benchmark::State& state) {
  const Fixture& f = fixture();
  const SearchRoute r = f.route(static_cast<int>(state.range(0)));
  int p = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(remove_delta(f.table, r, p, 1e9));
    if (++p == r.legs()) p = 1;
  }
}
BENCHMARK(BM_RemoveDelta)->Arg(10)->Arg(40)->Arg(90);

void BM_TwoOptDelta(benchmark::State& state) {
  const Fixture& f = fixture();
  const SearchRoute r = f.route(static_cast<int>(state.range(0)));
  // Reversals of every length: the reversed-segment time comes from prefix sums.
  int i = 0;
  int j = 2;
  for (auto _ : state) {
    benchmark::DoNotOptimize(two_opt_delta(f.table, r, i, j, 1e9));
    if (++j >= r.legs()) {
      if (++i + 2 >= r.legs()) i = 0;
      j = i + 2;
    }
  }
}
BENCHMARK(BM_TwoOptDelta)->Arg(10)->Arg(40)->Arg(90);

void BM_OrOptDelta(benchmark::State& state) {
  const Fixture& f = fixture();
  const SearchRoute r = f.route(static_cast<int>(state.range(0)));
  const int i = 3;
  const int e = 5;
  int p = e + 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(or_opt_delta(f.table, r, i, e, p, true, 1e9));
    if (++p >= r.legs()) p = e + 1;
  }
}
BENCHMARK(BM_OrOptDelta)->Arg(10)->Arg(40)->Arg(90);

void BM_SwapDelta(benchmark::State& state) {
  const Fixture& f = fixture();
  const SearchRoute r = f.route(static_cast<int>(state.range(0)));
  int q = 3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(swap_delta(f.table, r, 1, q, 1e9));
    if (++q >= r.legs()) q = 3;
  }
}
BENCHMARK(BM_SwapDelta)->Arg(10)->Arg(40)->Arg(90);

// For contrast: applying a move rebuilds the prefix sums, O(route length).
void BM_ApplyInsertRemove(benchmark::State& state) {
  const Fixture& f = fixture();
  SearchRoute r = f.route(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    r.insert(1, 98, kTask, kTask);
    r.remove(2, kTask);
    benchmark::DoNotOptimize(r.time());
  }
}
BENCHMARK(BM_ApplyInsertRemove)->Arg(10)->Arg(40)->Arg(90);

// One full local search from the trivial route start -> destination.
void BM_LocalSearchFromScratch(benchmark::State& state) {
  const Fixture& f = fixture();
  const NeighbourLists all(f.mission, 0);
  const NeighbourLists reorder(f.mission, 16);
  LocalSearch ls(f.table, all, reorder, LocalSearchParams{});
  const std::vector<NodeIndex> nodes{f.mission.start(), f.mission.destination()};
  for (auto _ : state) {
    SearchRoute r;
    r.assign(f.table, nodes, {});
    ls.mark_all(r);
    ls.optimise(r);
    benchmark::DoNotOptimize(r.weight());
  }
}
BENCHMARK(BM_LocalSearchFromScratch)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
