#include "planners/search/local_search.hpp"

#include <algorithm>
#include <cmath>

#include "planners/search/operators/double_bridge.hpp"
#include "planners/search/operators/exchange.hpp"
#include "planners/search/operators/force_insert.hpp"
#include "planners/search/operators/or_opt.hpp"
#include "planners/search/operators/removal.hpp"
#include "planners/search/operators/repair.hpp"
#include "planners/search/operators/ruin.hpp"
#include "planners/search/operators/run_removal.hpp"
#include "planners/search/operators/swap.hpp"
#include "planners/search/operators/two_opt.hpp"

namespace auvplan::search {

LocalSearch::LocalSearch(const LegTable& table, const NeighbourLists& neighbours,
                         const NeighbourLists& reorder, LocalSearchParams params)
    : s_(table, neighbours, reorder, params), insertion_(table.size()) {}

void LocalSearch::optimise(SearchRoute& r) {
  const LegTable& t = s_.t;
  // Trading weight for time can end below a feasible input; never return worse than it.
  const bool fits = r.time() <= t.budget();
  if (fits) input_ = r;
  s_.rate = r.time() > 0.0 ? s_.params.exchange_rate * r.weight() / r.time() : 0.0;
  // With an exchange rate, reordering moves may trade weight for time, so the rounds are
  // capped.
  for (int round = 0; round < 64 && !s_.time_up(); ++round) {
    shorten(r);
    if (s_.time_up()) break;
    if (insertion_.run(s_, r, ops_, true)) continue;
    if (s_.time_up()) break;
    // add() found nothing: its last scan, on this very route, left exchange()'s insertions.
    if (Exchange::run(s_, r, ops_, ops_.spend_ready)) continue;
    break;
  }
  if (fits && (input_.weight() > r.weight() + kWeightEps || r.time() > t.budget())) r = input_;
}

bool LocalSearch::shorten(SearchRoute& r) {
  // Don't-look bits: only waypoints next to a change are searched from; a waypoint whose
  // moves all fail is skipped until a later change touches it.
  bool any = false;
  for (;;) {
    bool improved = false;
    for (int p = 0; p <= r.legs(); ++p) {
      const NodeIndex u = r.node(p);
      if (s_.dirty[static_cast<std::size_t>(u)] == 0) continue;
      if (moves_from(r, p)) {
        improved = true;
        if ((++moves_ & 31U) == 0 && s_.time_up()) return true;
      } else {
        s_.dirty[static_cast<std::size_t>(u)] = 0;
      }
    }
    if (!improved) break;
    any = true;
  }
  return any;
}

bool LocalSearch::moves_from(SearchRoute& r, int p) {
  return Removal::improve_at(s_, r, p) ||
         (s_.params.run_moves && RunRemoval::improve_at(s_, r, p)) ||
         TwoOpt::improve_at(s_, r, p) || Swap::improve_at(s_, r, p) || OrOpt::improve_at(s_, r, p);
}

bool LocalSearch::add(SearchRoute& r) { return insertion_.run(s_, r, ops_, false); }

bool LocalSearch::exchange(SearchRoute& r) { return Exchange::run(s_, r, ops_, false); }

bool LocalSearch::repair(SearchRoute& r) { return Repair::run(s_, r); }

bool LocalSearch::force_random(SearchRoute& r, Rng& rng) { return ForceInsert::run(s_, r, rng); }

bool LocalSearch::restart_small(SearchRoute& r, Rng& rng) {
  // A closed tour of three legs cannot lose a waypoint: start afresh from a random triangle
  // through the start that fits, if one is found in a few draws.
  const LegTable& t = s_.t;
  const auto n = static_cast<std::uint64_t>(t.size());
  const NodeIndex s = t.start();
  for (int attempt = 0; attempt < 16; ++attempt) {
    const auto a = static_cast<NodeIndex>(rng.below(n));
    const auto b = static_cast<NodeIndex>(rng.below(n));
    if (a == s || b == s || a == b) continue;
    if (!t.usable(s, a) || !t.usable(a, b) || !t.usable(b, s)) continue;
    const NodeIndex nodes[4] = {s, a, b, s};
    scratch_route_.assign(t, nodes, {});
    if (!repair(scratch_route_)) continue;
    r = scratch_route_;
    mark_all(r);
    return true;
  }
  return false;
}

void LocalSearch::perturb(SearchRoute& r, Rng& rng) {
  if (s_.t.closed_tour() && r.legs() <= 3 && restart_small(r, rng)) return;
  const int interior = r.legs() - 1;
  const auto most = static_cast<std::uint64_t>(
      std::clamp(std::floor(s_.params.perturb_fraction * static_cast<double>(interior)), 1.0,
                 static_cast<double>(std::max(1, s_.params.perturb_max))));
  // Kinds 0, 1: a run; 2, 3: random drops (3: a double bridge first, when it can be made);
  // 4: a waypoint forced in; 5: a spatial ruin. Nothing to remove from a bare start ->
  // destination: only an insertion can perturb it.
  const std::uint64_t kinds = s_.params.spatial_ruin ? 6 : 5;
  const std::uint64_t kind = interior <= 0 ? 4 : rng.below(kinds);
  if (kind == 4) {
    if (ForceInsert::run(s_, r, rng)) return;
    if (interior <= 0) return;
  }
  if (kind == 3 && r.legs() >= 8 && DoubleBridge::run(s_, r, rng)) return;
  const std::uint64_t count = 1 + rng.below(most);
  if (kind == 5) {
    Ruin::spatial(s_, r, rng, count);
  } else if (kind <= 1) {
    Ruin::segment(s_, r, rng, count);
  } else {
    Ruin::random(s_, r, rng, count);
  }
}

}  // namespace auvplan::search
