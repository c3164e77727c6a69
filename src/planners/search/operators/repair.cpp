#include "planners/search/operators/repair.hpp"

namespace auvplan::search {
namespace {

// Longest run the repair drops at once when no single waypoint can go.
constexpr int kBypassRun = 4;

/// The change of least weight lost per time saved (both negative: key >= 0).
struct Drop {
  double key = kInfinity;
  int p = -1;
  int len = 1;
  bool toggle = false;
  std::uint8_t mode = kTask;

  void consider(const Delta& d, int at, int length, bool is_toggle) {
    if (!d.ok || d.dt >= -kTimeEps) return;
    const double k = d.dw / d.dt;
    if (k < key) {
      key = k;
      p = at;
      len = length;
      toggle = is_toggle;
      mode = d.modes[0];
    }
  }
};

Drop cheapest_drop(const SearchState& s, const SearchRoute& r) {
  const LegTable& t = s.t;
  const int m = r.legs();
  Drop best;
  for (int p = 1; p < m; ++p) {
    if (!s.pinned(r.node(p))) best.consider(remove_delta(t, r, p, kNoSlack), p, 1, false);
  }
  if (t.allow_transit()) {
    for (int p = 0; p < m; ++p) {
      if (r.mode(p) == kTask) best.consider(toggle_delta(t, r, p), p, 1, true);
    }
  }
  if (best.p < 0) {
    // No single waypoint can go (sparse graphs: no edge joins its neighbours): the run
    // from p of at most kBypassRun waypoints whose outer neighbours are joined.
    for (int p = 1; p < m; ++p) {
      const int len = s.bypass_run(r, p, kBypassRun);
      if (len > 1) best.consider(run_delta(t, r, p, len, nullptr, 0, kNoSlack), p, len, false);
    }
  }
  return best;
}

}  // namespace

bool Repair::run(SearchState& s, SearchRoute& r) {
  while (r.time() > s.t.budget()) {
    const Drop best = cheapest_drop(s, r);
    if (best.p < 0) {
      // Only pinned waypoints left to drop: unpin them and try again.
      bool unpinned = false;
      for (int p = 1; p < r.legs(); ++p) {
        auto& pin = s.pins[static_cast<std::size_t>(r.node(p))];
        if (pin == s.stamp) {
          pin = 0;
          unpinned = true;
        }
      }
      if (unpinned) continue;
      return false;
    }
    if (best.toggle) {
      r.set_mode(best.p, best.mode);
    } else if (best.len > 1) {
      r.replace_run(best.p, best.len, {}, &best.mode);
    } else {
      r.remove(best.p, best.mode);
    }
    s.mark_at(r, best.p);
  }
  return true;
}

}  // namespace auvplan::search
