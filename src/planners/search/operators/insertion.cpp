#include "planners/search/operators/insertion.hpp"

namespace auvplan::search {

RatioInsertion::RatioInsertion(std::size_t n)
    : fits_(n),
      by_weight_(n),
      by_time_(n),
      factor_(n, 1.0),
      seen_(n, 0),
      next_at_scan_(n, -1),
      next_scan_(n, 0) {}

bool RatioInsertion::run(SearchState& s, SearchRoute& r, ExchangeOps& ops, bool record) {
  ops.spend_ready = false;
  s.collect_free(r);
  if (s.t.allow_transit()) return run_with_modes(s, r);
  // Every leg does its task. Each free waypoint keeps its best insertion that fits (by
  // ratio) and its best by weight and by time over all legs, each into a leg named by its
  // two ends, from one call to the next, whatever happened to the route in between: the
  // legs made since the last call (those whose start node was then followed by another
  // node) are compared with the bests, and a waypoint is scanned again only when one of
  // its bests lost its leg, its best fit no longer fits, the slack grew enough for a leg
  // of the last call to fit now, or it was not free in the last call. Within a call an
  // insertion of K into A -> B destroys that leg and makes A -> K and K -> B alike.
  // Ratios are kept without the noise factor, which is drawn anew for each call (a
  // factor per waypoint does not change which of its legs is best).
  const LegTable& t = s.t;
  std::vector<NodeIndex>& free = s.free;
  bool any = false;
  double slack = t.budget() - r.time();
  const std::uint32_t id = ++scan_id_;
  update_bests(s, r, id, slack);
  for (;;) {
    double best_ratio = -1.0;
    std::size_t best_i = free.size();
    for (std::size_t i = 0; i < free.size(); ++i) {
      const auto ki = static_cast<std::size_t>(free[i]);
      const InsertBest& c = fits_[ki];
      if (c.a >= 0 && c.ratio * factor_[ki] > best_ratio) {
        best_ratio = c.ratio * factor_[ki];
        best_i = i;
      }
    }
    if (best_i == free.size()) break;
    const NodeIndex k_in = free[best_i];
    const NodeIndex a_in = fits_[static_cast<std::size_t>(k_in)].a;
    const int p = r.position(a_in);
    r.insert(p, k_in, kTask, kTask);
    free.erase(free.begin() + static_cast<std::ptrdiff_t>(best_i));
    s.mark_at(r, p + 1);
    any = true;
    if (s.time_up()) {
      scan_id_ += 2;  // left half-updated
      return any;
    }
    slack = t.budget() - r.time();
    for (const NodeIndex k : free) {
      const auto ki = static_cast<std::size_t>(k);
      const InsertBest& c = fits_[ki];
      const bool stale = (c.a >= 0 && (c.a == a_in || c.dt > slack)) || by_weight_[ki].a == a_in ||
                         by_time_[ki].a == a_in;
      if (stale) {
        scan(s, r, k, slack);
      } else {
        consider(s, r, k, p, slack);
        consider(s, r, k, p + 1, slack);
      }
    }
  }
  // The route as this scan leaves it: the next call compares only the legs made since.
  last_slack_ = slack;
  for (int p = 0; p < r.legs(); ++p) {
    const auto a = static_cast<std::size_t>(r.node(p));
    next_at_scan_[a] = r.node(p + 1);
    next_scan_[a] = id;
  }
  if (record) record_spends(s, r, ops);
  return any;
}

void RatioInsertion::update_bests(SearchState& s, const SearchRoute& r, std::uint32_t id,
                                  double slack) {
  new_legs_.clear();
  for (int p = 0; p < r.legs(); ++p) {
    const auto a = static_cast<std::size_t>(r.node(p));
    if (next_at_scan_[a] != r.node(p + 1) || next_scan_[a] + 1 != id) new_legs_.push_back(p);
  }
  auto leg_exists = [&](const InsertBest& e) {
    if (e.a < 0) return true;
    const int q = r.position(e.a);
    return q >= 0 && q < r.legs() && r.node(q + 1) == e.b;
  };
  for (const NodeIndex k : s.free) {
    const auto ki = static_cast<std::size_t>(k);
    bool rescan = seen_[ki] + 1 != id || !leg_exists(fits_[ki]) || !leg_exists(by_weight_[ki]) ||
                  !leg_exists(by_time_[ki]);
    // With candidate lists a full scan costs about two legs per neighbour: with more new
    // legs than that (a long 2-opt reversal), scan instead.
    if (!rescan && !s.nb.full()) rescan = new_legs_.size() > 2 * s.nb.of(k).size();
    if (!rescan) {
      const double quickest_old = by_time_[ki].a >= 0 ? by_time_[ki].dt : kInfinity;
      for (const int p : new_legs_) consider(s, r, k, p, slack);
      const InsertBest& c = fits_[ki];
      // A leg that did not fit the last slack may fit this larger one.
      rescan = (c.a >= 0 && c.dt > slack) || (slack > last_slack_ && quickest_old <= slack);
    }
    factor_[ki] = s.noise_rng != nullptr ? 1.0 + s.noise * s.noise_rng->uniform() : 1.0;
    if (rescan) scan(s, r, k, slack);
    seen_[ki] = id;
  }
}

void RatioInsertion::record_spends(const SearchState& s, const SearchRoute& r,
                                   ExchangeOps& ops) const {
  ops.spend.clear();
  for (const NodeIndex k : s.free) {
    const auto ki = static_cast<std::size_t>(k);
    const InsertBest& w = by_weight_[ki];
    const InsertBest& t = by_time_[ki];
    if (w.a >= 0) ops.spend.push_back({ExchangeOp::Insert, r.position(w.a), k, w.dt, w.dw, {0, 0}});
    if (t.a >= 0 && t.a != w.a) {
      ops.spend.push_back({ExchangeOp::Insert, r.position(t.a), k, t.dt, t.dw, {0, 0}});
    }
  }
  ops.spend_ready = true;
}

void RatioInsertion::scan(const SearchState& s, const SearchRoute& r, NodeIndex k, double slack) {
  // insert_delta's sums in its order, without the modes; the bests in locals until the end.
  const LegTable& t = s.t;
  const auto n = t.size();
  const auto ki = static_cast<std::size_t>(k);
  const double* in_t = t.task_times() + ki;
  const double* in_w = t.task_weights() + ki;
  const double* out_t = t.task_times() + ki * n;
  const double* out_w = t.task_weights() + ki * n;
  const double nt = t.node_time(k);
  const double nw = t.node_weight(k);
  InsertBest fit;
  InsertBest by_weight;
  InsertBest by_time;
  s.for_each_insert_leg(r, k, [&](int p) {
    const NodeIndex a = r.node(p);
    const NodeIndex b = r.node(p + 1);
    const auto ai = static_cast<std::size_t>(a) * n;
    const auto bi = static_cast<std::size_t>(b);
    note(fit, by_weight, by_time, nt - r.leg_time(p) + in_t[ai] + out_t[bi],
         nw - r.leg_weight(p) + in_w[ai] + out_w[bi], a, b, slack);
  });
  fits_[ki] = fit;
  by_weight_[ki] = by_weight;
  by_time_[ki] = by_time;
}

void RatioInsertion::consider(const SearchState& s, const SearchRoute& r, NodeIndex k, int p,
                              double slack) {
  const LegTable& t = s.t;
  const auto n = t.size();
  const auto ki = static_cast<std::size_t>(k);
  const NodeIndex a = r.node(p);
  const NodeIndex b = r.node(p + 1);
  const auto ai = static_cast<std::size_t>(a) * n;
  const auto bi = static_cast<std::size_t>(b);
  note(fits_[ki], by_weight_[ki], by_time_[ki],
       t.node_time(k) - r.leg_time(p) + t.task_times()[ai + ki] + t.task_times()[ki * n + bi],
       t.node_weight(k) - r.leg_weight(p) + t.task_weights()[ai + ki] +
           t.task_weights()[ki * n + bi],
       a, b, slack);
}

void RatioInsertion::note(InsertBest& fit, InsertBest& by_weight, InsertBest& by_time, double dt,
                          double dw, NodeIndex a, NodeIndex b, double slack) {
  if (!(dt < kInfinity) || dw <= kWeightEps) return;
  if (by_weight.a < 0 || dw > by_weight.dw + kWeightEps ||
      (dw >= by_weight.dw - kWeightEps && dt < by_weight.dt)) {
    by_weight = {0.0, dt, dw, a, b};
  }
  if (by_time.a < 0 || dt < by_time.dt) by_time = {0.0, dt, dw, a, b};
  if (dt > slack) return;
  // Weight per added time; an insertion that saves time ranks above all others.
  const double ratio = dt > 1e-12 ? dw / dt : 1e300 * (1.0 + dw);
  if (fit.a < 0 || ratio > fit.ratio) fit = {ratio, dt, dw, a, b};
}

bool RatioInsertion::run_with_modes(SearchState& s, SearchRoute& r) {
  std::vector<NodeIndex>& free = s.free;
  bool any = false;
  for (;;) {
    const double slack = s.t.budget() - r.time();
    double best_ratio = -1.0;
    NodeIndex best_k = -1;
    int best_p = -1;
    std::size_t best_i = 0;
    Delta best;
    for (std::size_t i = 0; i < free.size(); ++i) {
      const NodeIndex k = free[i];
      const double factor = s.noise_rng != nullptr ? 1.0 + s.noise * s.noise_rng->uniform() : 1.0;
      s.for_each_insert_leg(r, k, [&](int p) {
        const Delta d = evaluate(s.t, r, k, p, slack);
        if (!d.ok || d.dw <= kWeightEps || d.dt > slack) return;
        // Weight per added time; an insertion that saves time ranks above all others.
        const double ratio = factor * (d.dt > 1e-12 ? d.dw / d.dt : 1e300 * (1.0 + d.dw));
        if (ratio > best_ratio) {
          best_ratio = ratio;
          best_k = k;
          best_p = p;
          best_i = i;
          best = d;
        }
      });
    }
    if (best_k < 0) break;
    apply(r, best_k, best_p, best);
    free.erase(free.begin() + static_cast<std::ptrdiff_t>(best_i));
    s.mark_at(r, best_p + 1);
    any = true;
    if (s.time_up()) break;
  }
  return any;
}

}  // namespace auvplan::search
