#include "planners/search/operators/removal.hpp"

namespace auvplan::search {

bool Removal::improve_at(SearchState& s, SearchRoute& r, int p) {
  if (p < 1 || p >= r.legs() || s.pinned(r.node(p))) return false;
  const double slack = s.t.budget() - r.time();
  const Delta d = evaluate(s.t, r, p, slack);
  if (!improves(d, slack)) return false;
  const NodeIndex a = r.node(p - 1);
  const NodeIndex b = r.node(p + 1);
  apply(r, p, d);
  s.mark(a);
  s.mark(b);
  return true;
}

}  // namespace auvplan::search
