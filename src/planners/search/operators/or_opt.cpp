#include "planners/search/operators/or_opt.hpp"

namespace auvplan::search {

bool OrOpt::improve_at(SearchState& s, SearchRoute& r, int p) {
  // Without transit every leg does its task: the segment's removal (the legs into and out
  // of it, the closing leg, and for the reversed segment its reverse time) is the same for
  // every target leg, so it is summed once per segment and orientation (`cut`), and each
  // target adds its three scalar legs; with transit evaluate() chooses the modes.
  const LegTable& t = s.t;
  const bool scalar = !t.allow_transit();
  const auto n = t.size();
  const double* tt = t.task_times();
  const double* tw = t.task_weights();
  struct Cut {
    int i = -1;
    int e = -1;
    double dt[2] = {0.0, 0.0};  ///< forwards, reversed (+infinity: cannot be reversed)
    double dw = 0.0;
  } cut;
  auto prepare = [&](int i, int e) {
    cut.i = i;
    cut.e = e;
    const auto a = static_cast<std::size_t>(r.node(i - 1));
    const auto b = static_cast<std::size_t>(r.node(e + 1));
    const double out = tt[a * n + b] - r.leg_time(i - 1) - r.leg_time(e);
    cut.dt[0] = out;
    const double back = r.reverse_time(i, e);
    cut.dt[1] = back == kInfinity ? kInfinity : out + back - r.forward_time(i, e);
    cut.dw = tw[a * n + b] - r.leg_weight(i - 1) - r.leg_weight(e);
  };
  auto attempt = [&](int i, int e, int to, bool reversed) {
    const int m = r.legs();
    if (i < 1 || e > m - 1 || e < i || to < 0 || to > m - 1 || (to >= i - 1 && to <= e)) {
      return false;
    }
    const double slack = t.budget() - r.time();
    Delta d;
    if (scalar) {
      if (cut.i != i || cut.e != e) prepare(i, e);
      const double base = cut.dt[reversed ? 1 : 0];
      if (base == kInfinity) return false;
      const auto first = static_cast<std::size_t>(reversed ? r.node(e) : r.node(i));
      const auto last = static_cast<std::size_t>(reversed ? r.node(i) : r.node(e));
      const auto x = static_cast<std::size_t>(r.node(to)) * n;
      const auto y = static_cast<std::size_t>(r.node(to + 1));
      d.dt = base - r.leg_time(to) + tt[x + first] + tt[last * n + y];
      if (!(d.dt < kInfinity)) return false;
      d.dw = cut.dw - r.leg_weight(to) + tw[x + first] + tw[last * n + y];
      d.ok = true;
    } else {
      d = evaluate(t, r, i, e, to, reversed, slack);
    }
    if (!s.reorders(d, slack)) return false;
    s.mark(r.node(i - 1));
    s.mark(r.node(e + 1));
    s.mark(r.node(to));
    s.mark(r.node(to + 1));
    s.mark(r.node(i));
    s.mark(r.node(e));
    apply(r, i, e, to, reversed, d);
    return true;
  };
  int qs[2];
  for (int len = 1; len <= s.params.or_opt_max; ++len) {
    for (const int i : {p, p - len + 1}) {
      const int e = i + len - 1;
      if (i < 1 || e > r.legs() - 1) continue;
      if (s.rb.full()) {
        for (int to = 0; to < r.legs(); ++to) {
          if (attempt(i, e, to, false) || (len > 1 && attempt(i, e, to, true))) return true;
        }
        if (len == 1) break;
        continue;
      }
      for (const NodeIndex c : s.rb.of(r.node(i))) {
        const int count = s.positions(r, c, qs);
        for (int q = 0; q < count; ++q) {
          if (attempt(i, e, qs[q], false) || (len > 1 && attempt(i, e, qs[q] - 1, true))) {
            return true;
          }
        }
      }
      for (const NodeIndex c : s.rb.of(r.node(e))) {
        const int count = s.positions(r, c, qs);
        for (int q = 0; q < count; ++q) {
          if (attempt(i, e, qs[q] - 1, false) || (len > 1 && attempt(i, e, qs[q], true))) {
            return true;
          }
        }
      }
      if (len == 1) break;
    }
  }
  return false;
}

}  // namespace auvplan::search
