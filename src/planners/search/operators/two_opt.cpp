#include "planners/search/operators/two_opt.hpp"

namespace auvplan::search {

bool TwoOpt::improve_at(SearchState& s, SearchRoute& r, int p) {
  auto attempt = [&](int i, int j) {
    if (i < 0 || j < i + 2 || j > r.legs() - 1) return false;
    const double slack = s.t.budget() - r.time();
    const Delta d = evaluate(s.t, r, i, j, slack);
    if (!s.reorders(d, slack)) return false;
    s.mark(r.node(i));
    s.mark(r.node(i + 1));
    s.mark(r.node(j));
    s.mark(r.node(j + 1));
    apply(r, i, j, d);
    return true;
  };
  for (const int i : {p, p - 1}) {
    if (i < 0 || i >= r.legs()) continue;
    if (s.rb.full()) {
      for (int j = i + 2; j < r.legs(); ++j) {
        if (attempt(i, j)) return true;
      }
      for (int j = 0; j + 2 <= i; ++j) {
        if (attempt(j, i)) return true;
      }
      continue;
    }
    int qs[2];
    for (const NodeIndex c : s.rb.of(r.node(i))) {
      const int count = s.positions(r, c, qs);
      for (int q = 0; q < count; ++q) {
        const int j = qs[q];
        if (j > i + 1 ? attempt(i, j) : (j < i - 1 && attempt(j, i))) return true;
      }
    }
    for (const NodeIndex c : s.rb.of(r.node(i + 1))) {
      const int count = s.positions(r, c, qs);
      for (int q = 0; q < count; ++q) {
        const int k = qs[q];
        if (k - 1 > i + 1 ? attempt(i, k - 1) : (k >= 1 && k < i && attempt(k - 1, i))) {
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace auvplan::search
