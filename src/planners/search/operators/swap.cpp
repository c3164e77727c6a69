#include "planners/search/operators/swap.hpp"

#include <utility>

namespace auvplan::search {

bool Swap::improve_at(SearchState& s, SearchRoute& r, int p) {
  if (p < 1 || p >= r.legs()) return false;
  auto attempt = [&](int x, int y) {
    if (x > y) std::swap(x, y);
    if (x < 1 || y > r.legs() - 1 || x == y) return false;
    const double slack = s.t.budget() - r.time();
    const Delta d = evaluate(s.t, r, x, y, slack);
    if (!s.reorders(d, slack)) return false;
    apply(r, x, y, d);
    s.mark_at(r, x);
    s.mark_at(r, y);
    return true;
  };
  if (s.rb.full()) {
    for (int q = 1; q < r.legs(); ++q) {
      if (q != p && attempt(p, q)) return true;
    }
    return false;
  }
  int qs[2];
  for (const NodeIndex c : s.rb.of(r.node(p))) {
    const int count = s.positions(r, c, qs);
    for (int k = 0; k < count; ++k) {
      if (attempt(p, qs[k] - 1) || attempt(p, qs[k] + 1)) return true;
    }
  }
  return false;
}

}  // namespace auvplan::search
