#include "planners/search/operators/double_bridge.hpp"

#include <algorithm>

namespace auvplan::search {

bool DoubleBridge::run(SearchState& s, SearchRoute& r, Rng& rng) {
  int cut[3];
  for (int c = 0; c < 3;) {
    const int v = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(r.legs())));
    bool fresh = true;
    for (int d = 0; d < c; ++d) fresh = fresh && cut[d] != v;
    if (fresh) cut[c++] = v;
  }
  std::sort(cut, cut + 3);
  const int p1 = cut[0];
  const int p2 = cut[1];
  const int p3 = cut[2];
  if (!feasible(s.t, r, p1, p2, p3)) return false;
  apply(r, p1, p2, p3);
  // The joins now sit at p1-1, p1-1+(p3-p2) and p1-1+(p3-p1).
  for (const int q : {p1 - 1, p1 - 1 + (p3 - p2), p1 - 1 + (p3 - p1)}) {
    s.mark(r.node(q));
    s.mark(r.node(q + 1));
  }
  return true;
}

}  // namespace auvplan::search
