#include "planners/search/operators/ruin.hpp"

namespace auvplan::search {

void Ruin::spatial(SearchState& s, SearchRoute& r, Rng& rng, std::uint64_t count) {
  const int interior = r.legs() - 1;
  const NodeIndex c = r.node(1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(interior))));
  std::uint64_t removed = 0;
  auto drop = [&](NodeIndex v) {
    const int q = r.position(v);
    if (q < 1 || q >= r.legs() || s.pinned(v)) return;
    const Delta d = remove_delta(s.t, r, q, kInfinity);
    if (!d.ok) return;
    s.make_tabu(v);
    r.remove(q, d.modes[0]);
    s.mark_at(r, q);
    ++removed;
  };
  drop(c);
  for (const NodeIndex v : s.nb.of(c)) {
    if (removed >= count) break;
    drop(v);
  }
}

void Ruin::segment(SearchState& s, SearchRoute& r, Rng& rng, std::uint64_t count) {
  const int interior = r.legs() - 1;
  int p = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(interior)));
  for (std::uint64_t c = 0; c < count && p < r.legs();) {
    const Delta d = remove_delta(s.t, r, p, kInfinity);
    if (d.ok) {
      s.make_tabu(r.node(p));
      r.remove(p, d.modes[0]);
      s.mark_at(r, p);
      ++c;
      continue;
    }
    // No edge joins p's neighbours (sparse graphs): the shortest longer run from p whose
    // outer neighbours are joined goes instead.
    const int len = s.bypass_run(r, p, static_cast<int>(count - c));
    if (len > 0) {
      for (int q = p; q < p + len; ++q) s.make_tabu(r.node(q));
      const std::uint8_t mode = s.t.default_mode(r.node(p - 1), r.node(p + len));
      r.replace_run(p, len, {}, &mode);
      s.mark_at(r, p);
      c += static_cast<std::uint64_t>(len);
    } else {
      ++p;
      ++c;
    }
  }
}

void Ruin::random(SearchState& s, SearchRoute& r, Rng& rng, std::uint64_t count) {
  for (std::uint64_t c = 0; c < count && r.legs() > 1; ++c) {
    const int p = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(r.legs() - 1)));
    const Delta d = remove_delta(s.t, r, p, kInfinity);
    if (d.ok) {
      s.make_tabu(r.node(p));
      r.remove(p, d.modes[0]);
      s.mark_at(r, p);
    }
  }
}

}  // namespace auvplan::search
