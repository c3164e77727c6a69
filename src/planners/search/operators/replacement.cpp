#include "planners/search/operators/replacement.hpp"

#include <algorithm>

namespace auvplan::search {

void Replacement::consider(Best& best, double& best_gain, int p, int len, const NodeIndex* ks,
                           int count, const Delta& d) {
  const bool gain = d.dw > best_gain;
  const bool saving = best_gain <= kWeightEps && d.dw >= -kWeightEps && d.dw <= kWeightEps &&
                      d.dt < best.best_saving && (best.p < 0 || best.d.dw <= kWeightEps);
  if (!gain && !saving) return;
  if (gain) best_gain = d.dw;
  if (!gain) best.best_saving = d.dt;
  best.p = p;
  best.len = len;
  std::copy(ks, ks + count, best.ks);
  best.count = count;
  best.d = d;
}

void Replacement::search(SearchState& s, const SearchRoute& r, double slack, double& best_gain,
                         Best& best) {
  const LegTable& t = s.t;
  const int m = r.legs();
  auto try_replace = [&](int p, int len, NodeIndex k) {
    if (r.visited(k) || s.tabu(k)) return;
    const Delta d = evaluate(t, r, p, len, &k, 1, slack);
    if (!d.ok || d.dt > slack) return;
    consider(best, best_gain, p, len, &k, 1, d);
  };
  const int longest = s.params.run_moves ? 2 : 1;
  for (int p = 1; p < m; ++p) {
    if (s.pinned(r.node(p))) continue;
    for (int len = 1; len <= longest; ++len) {
      if (len == 2 && (p + 2 > m || s.pinned(r.node(p + 1)))) break;
      if (!run_replaceable(t, r, p, len, 1)) continue;
      if (!s.nb.full()) {
        for (const NodeIndex k : s.nb.of(r.node(p - 1))) try_replace(p, len, k);
        for (const NodeIndex k : s.nb.of(r.node(p + len))) try_replace(p, len, k);
        continue;
      }
      if (t.allow_transit()) {
        for (const NodeIndex k : s.free) try_replace(p, len, k);
        continue;
      }
      // Every leg does its task: run_delta's sums in its order; a Delta only for the
      // candidates that fit.
      const auto n = t.size();
      const double* tt = t.task_times();
      const double* tw = t.task_weights();
      const auto a = static_cast<std::size_t>(r.node(p - 1)) * n;
      const auto b = static_cast<std::size_t>(r.node(p + len));
      const RunOut out = run_out(t, r, p, len);
      const double out_t = out.dt;
      const double out_w = out.dw;
      for (const NodeIndex k : s.free) {
        const auto kn = static_cast<std::size_t>(k) * n;
        const double dt = out_t + t.node_time(k) + tt[a + static_cast<std::size_t>(k)] + tt[kn + b];
        if (!(dt < kInfinity) || dt > slack) continue;
        Delta d;
        d.ok = true;
        d.dt = dt;
        d.dw = out_w + t.node_weight(k) + tw[a + static_cast<std::size_t>(k)] + tw[kn + b];
        consider(best, best_gain, p, len, &k, 1, d);
      }
    }
  }
  if (s.path_insertions > 0) search_paths(s, r, slack, best_gain, best);
}

void Replacement::search_paths(SearchState& s, const SearchRoute& r, double slack,
                               double& best_gain, Best& best) {
  const LegTable& t = s.t;
  const int m = r.legs();
  for (const NodeIndex k : s.free) s.free_mark[static_cast<std::size_t>(k)] = 1;
  auto is_free = [&](NodeIndex v) { return s.free_mark[static_cast<std::size_t>(v)] != 0; };
  auto offer = [&](int p, int len, const NodeIndex* ks, int count) {
    const Delta d = evaluate(t, r, p, len, ks, count, slack);
    if (d.ok && d.dt <= slack) consider(best, best_gain, p, len, ks, count, d);
  };
  for (int p = 1; p < m; ++p) {
    if (s.pinned(r.node(p))) continue;
    for (int len = 1; len <= 2; ++len) {
      if (len == 2 && (p + 2 > m || s.pinned(r.node(p + 1)))) break;
      const NodeIndex a = r.node(p - 1);
      const NodeIndex b = r.node(p + len);
      for (const NodeIndex k1 : s.nb.of(a)) {
        if (!is_free(k1) || !t.usable(a, k1)) continue;
        for (const NodeIndex k2 : s.nb.of(k1)) {
          if (k2 == b || !is_free(k2) || !t.usable(k1, k2)) continue;
          NodeIndex ks[3] = {k1, k2, -1};
          if (t.usable(k2, b)) offer(p, len, ks, 2);
          if (s.path_insertions < 3) continue;
          for (const NodeIndex k3 : s.nb.of(k2)) {
            if (k3 == b || k3 == k1 || !is_free(k3) || !t.usable(k2, k3) || !t.usable(k3, b)) {
              continue;
            }
            ks[2] = k3;
            offer(p, len, ks, 3);
          }
        }
      }
    }
  }
  for (const NodeIndex k : s.free) s.free_mark[static_cast<std::size_t>(k)] = 0;
}

}  // namespace auvplan::search
