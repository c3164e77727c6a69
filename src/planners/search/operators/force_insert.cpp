#include "planners/search/operators/force_insert.hpp"

namespace auvplan::search {

bool ForceInsert::insert_through(SearchState& s, SearchRoute& r, NodeIndex k) {
  const LegTable& t = s.t;
  double best_dt = kInfinity;
  int best_p = -1;
  NodeIndex best_j = -1;
  bool j_first = false;
  for (int p = 0; p < r.legs(); ++p) {
    const NodeIndex a = r.node(p);
    const NodeIndex b = r.node(p + 1);
    for (const NodeIndex j : s.nb.of(k)) {
      if (r.visited(j)) continue;
      for (const bool first : {true, false}) {
        const NodeIndex x = first ? j : k;
        const NodeIndex y = first ? k : j;
        if (!t.usable(a, x) || !t.usable(x, y) || !t.usable(y, b)) continue;
        const double dt =
            t.time(a, x, kTask) + t.time(x, y, kTask) + t.time(y, b, kTask) - r.leg_time(p);
        if (dt < best_dt) {
          best_dt = dt;
          best_p = p;
          best_j = j;
          j_first = first;
        }
      }
    }
  }
  if (best_p < 0) return false;
  const NodeIndex x = j_first ? best_j : k;
  const NodeIndex y = j_first ? k : best_j;
  r.insert(best_p, x, t.default_mode(r.node(best_p), x), t.default_mode(x, r.node(best_p + 1)));
  r.insert(best_p + 1, y, t.default_mode(x, y), t.default_mode(y, r.node(best_p + 2)));
  s.mark_at(r, best_p + 1);
  s.mark_at(r, best_p + 2);
  s.pin(k);
  s.pin(best_j);
  return true;
}

bool ForceInsert::run(SearchState& s, SearchRoute& r, Rng& rng) {
  const auto n = static_cast<std::uint64_t>(s.t.size());
  for (int attempt = 0; attempt < 8; ++attempt) {
    const auto k = static_cast<NodeIndex>(rng.below(n));
    if (r.visited(k) || !s.t.reachable(k)) continue;
    int best_p = -1;
    Delta best;
    for (int p = 0; p < r.legs(); ++p) {
      const Delta d = insert_delta(s.t, r, k, p, kInfinity);
      if (d.ok && (best_p < 0 || d.dt < best.dt)) {
        best = d;
        best_p = p;
      }
    }
    if (best_p >= 0) {
      r.insert(best_p, k, best.modes[0], best.modes[1]);
      s.mark_at(r, best_p + 1);
      s.pin(k);
      return true;
    }
    // No leg has both ends next to k (sparse graphs): reach it through one more unvisited
    // waypoint j, as a -> j -> k -> b or a -> k -> j -> b.
    if (insert_through(s, r, k)) return true;
  }
  return false;
}

}  // namespace auvplan::search
