#include "planners/search/operators/run_removal.hpp"

namespace auvplan::search {

bool RunRemoval::improve_at(SearchState& s, SearchRoute& r, int p) {
  if (p < 1 || p >= r.legs()) return false;
  const double slack = s.t.budget() - r.time();
  for (const int q : {p, p - 1}) {
    if (q < 1 || q + 2 > r.legs() || s.pinned(r.node(q)) || s.pinned(r.node(q + 1))) continue;
    const Delta d = evaluate(s.t, r, q, slack);
    if (!improves(d, slack)) continue;
    const NodeIndex a = r.node(q - 1);
    const NodeIndex b = r.node(q + 2);
    apply(r, q, d);
    s.mark(a);
    s.mark(b);
    return true;
  }
  return false;
}

}  // namespace auvplan::search
