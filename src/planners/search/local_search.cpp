#include "auvplan/planners/search/local_search.hpp"

#include <algorithm>
#include <cmath>

#include "auvplan/planners/search/moves.hpp"

namespace auvplan::search {
namespace {

constexpr double kNoSlack = -kInfinity;  // mode choice: the quickest combination
// Path insertions of two (three) waypoints cost legs x degree^2 (^3) evaluations: searched
// when the mean degree is at most these (a complete graph of 100 waypoints would cost
// 44 x 99^2 per call).
constexpr double kPathDegree2 = 24.0;
constexpr double kPathDegree3 = 7.0;
// Longest run the repair drops at once when no single waypoint can go.
constexpr int kBypassRun = 4;

}  // namespace

LocalSearch::LocalSearch(const LegTable& table, const NeighbourLists& neighbours,
                         const NeighbourLists& reorder, LocalSearchParams params)
    : t_(table),
      nb_(neighbours),
      rb_(reorder),
      params_(params),
      fits_(table.size()),
      by_weight_(table.size()),
      by_time_(table.size()),
      factor_(table.size(), 1.0),
      seen_(table.size(), 0),
      next_at_scan_(table.size(), -1),
      next_scan_(table.size(), 0),
      tabu_(table.size(), 0),
      pinned_(table.size(), 0),
      dirty_(table.size(), 1) {
  // Unit scores: every waypoint that has a weight has the same one, and no leg has any.
  double score = 0.0;
  equal_scores_ = true;
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(t_.size()) && equal_scores_; ++i) {
    const double w = t_.node_weight(i);
    if (w <= 0.0) continue;
    if (score == 0.0) score = w;
    equal_scores_ = std::abs(w - score) <= kWeightEps;
  }
  const std::size_t cells = t_.size() * t_.size();
  for (std::size_t c = 0; c < cells && equal_scores_; ++c) {
    equal_scores_ = !(t_.task_weights()[c] > 0.0 && t_.task_times()[c] < kInfinity);
  }
  if (!nb_.full() || t_.size() == 0) return;
  std::size_t arcs = 0;
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(t_.size()); ++i) arcs += nb_.of(i).size();
  const double degree = static_cast<double>(arcs) / static_cast<double>(t_.size());
  path_insertions_ = degree <= kPathDegree3 ? 3 : degree <= kPathDegree2 ? 2 : 0;
  if (path_insertions_ > 0) free_mark_.assign(t_.size(), 0);
}

int LocalSearch::positions(const SearchRoute& r, NodeIndex v, int out[2]) const {
  const int q = r.position(v);
  if (q < 0) return 0;
  out[0] = q;
  if (q == 0 && t_.closed_tour()) {
    out[1] = r.legs();
    return 2;
  }
  return 1;
}

template <typename F>
void LocalSearch::for_each_insert_leg(const SearchRoute& r, NodeIndex k, F&& f) const {
  const int m = r.legs();
  if (nb_.full()) {
    for (int p = 0; p < m; ++p) f(p);
    return;
  }
  int qs[2];
  for (const NodeIndex j : nb_.of(k)) {
    const int count = positions(r, j, qs);
    for (int c = 0; c < count; ++c) {
      const int q = qs[c];
      if (q >= 1) f(q - 1);
      if (q <= m - 1) f(q);
    }
  }
}

void LocalSearch::optimise(SearchRoute& r) {
  // Trading weight for time can end below a feasible input; never return worse than it.
  const bool fits = r.time() <= t_.budget();
  if (fits) input_ = r;
  rate_ = r.time() > 0.0 ? params_.exchange_rate * r.weight() / r.time() : 0.0;
  // With an exchange rate, reordering moves may trade weight for time, so the rounds are
  // capped.
  for (int round = 0; round < 64 && !time_up(); ++round) {
    shorten(r);
    if (time_up()) break;
    if (add_scan(r, true)) continue;
    if (time_up()) break;
    // add() found nothing: its last scan, on this very route, left exchange()'s insertions.
    if (exchange_from(r, spend_ready_)) continue;
    break;
  }
  if (fits && (input_.weight() > r.weight() + kWeightEps || r.time() > t_.budget())) r = input_;
}

void LocalSearch::mark_all(const SearchRoute& r) {
  for (int p = 0; p <= r.legs(); ++p) mark(r.node(p));
}

void LocalSearch::mark_at(const SearchRoute& r, int p) {
  for (int q = std::max(0, p - 1); q <= std::min(r.legs(), p + 1); ++q) mark(r.node(q));
}

bool LocalSearch::shorten(SearchRoute& r) {
  // Don't-look bits: only waypoints next to a change are searched from; a waypoint whose
  // moves all fail is skipped until a later change touches it.
  bool any = false;
  for (;;) {
    bool improved = false;
    for (int p = 0; p <= r.legs(); ++p) {
      const NodeIndex u = r.node(p);
      if (dirty_[static_cast<std::size_t>(u)] == 0) continue;
      if (moves_from(r, p)) {
        improved = true;
        if ((++moves_ & 31U) == 0 && time_up()) return true;
      } else {
        dirty_[static_cast<std::size_t>(u)] = 0;
      }
    }
    if (!improved) break;
    any = true;
  }
  return any;
}

bool LocalSearch::moves_from(SearchRoute& r, int p) {
  return removal_at(r, p) || two_opt_at(r, p) || swap_at(r, p) || or_opt_at(r, p);
}

bool LocalSearch::removal_at(SearchRoute& r, int p) {
  if (p < 1 || p >= r.legs()) return false;
  const double slack = t_.budget() - r.time();
  if (!pinned(r.node(p))) {
    const Delta d = remove_delta(t_, r, p, slack);
    if (improves(d, slack)) {
      const NodeIndex a = r.node(p - 1);
      const NodeIndex b = r.node(p + 1);
      r.remove(p, d.modes[0]);
      mark(a);
      mark(b);
      return true;
    }
  }
  if (!params_.run_moves) return false;
  // Two consecutive waypoints whose outer neighbours share a heavier edge.
  for (const int q : {p, p - 1}) {
    if (q < 1 || q + 2 > r.legs() || pinned(r.node(q)) || pinned(r.node(q + 1))) continue;
    const Delta d = run_delta(t_, r, q, 2, nullptr, 0, slack);
    if (!improves(d, slack)) continue;
    const NodeIndex a = r.node(q - 1);
    const NodeIndex b = r.node(q + 2);
    r.replace_run(q, 2, {}, d.modes.data());
    mark(a);
    mark(b);
    return true;
  }
  return false;
}

bool LocalSearch::two_opt_at(SearchRoute& r, int p) {
  auto attempt = [&](int i, int j) {
    if (i < 0 || j < i + 2 || j > r.legs() - 1) return false;
    const double slack = t_.budget() - r.time();
    const Delta d = two_opt_delta(t_, r, i, j, slack);
    if (!reorders(d, slack)) return false;
    mark(r.node(i));
    mark(r.node(i + 1));
    mark(r.node(j));
    mark(r.node(j + 1));
    r.reverse(i, j, d.modes[0], d.modes[1]);
    return true;
  };
  // The legs leaving and entering position p.
  for (const int i : {p, p - 1}) {
    if (i < 0 || i >= r.legs()) continue;
    if (rb_.full()) {
      for (int j = i + 2; j < r.legs(); ++j) {
        if (attempt(i, j)) return true;
      }
      for (int j = 0; j + 2 <= i; ++j) {
        if (attempt(j, i)) return true;
      }
      continue;
    }
    int qs[2];
    for (const NodeIndex c : rb_.of(r.node(i))) {
      const int count = positions(r, c, qs);
      for (int q = 0; q < count; ++q) {
        const int j = qs[q];
        if (j > i + 1 ? attempt(i, j) : (j < i - 1 && attempt(j, i))) return true;
      }
    }
    for (const NodeIndex c : rb_.of(r.node(i + 1))) {
      const int count = positions(r, c, qs);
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

bool LocalSearch::swap_at(SearchRoute& r, int p) {
  if (p < 1 || p >= r.legs()) return false;
  auto attempt = [&](int x, int y) {
    if (x > y) std::swap(x, y);
    if (x < 1 || y > r.legs() - 1 || x == y) return false;
    const double slack = t_.budget() - r.time();
    const Delta d = swap_delta(t_, r, x, y, slack);
    if (!reorders(d, slack)) return false;
    r.swap(x, y, d.modes.data());
    mark_at(r, x);
    mark_at(r, y);
    return true;
  };
  if (rb_.full()) {
    for (int q = 1; q < r.legs(); ++q) {
      if (q != p && attempt(p, q)) return true;
    }
    return false;
  }
  int qs[2];
  for (const NodeIndex c : rb_.of(r.node(p))) {
    const int count = positions(r, c, qs);
    for (int k = 0; k < count; ++k) {
      if (attempt(p, qs[k] - 1) || attempt(p, qs[k] + 1)) return true;
    }
  }
  return false;
}

bool LocalSearch::or_opt_at(SearchRoute& r, int p) {
  // Without transit every leg does its task: the segment's removal (the legs into and out
  // of it, the closing leg, and for the reversed segment its reverse time) is the same for
  // every target leg, so it is summed once per segment and orientation (`cut`), and each
  // target adds its three scalar legs; with transit or_opt_delta chooses the modes.
  const bool scalar = !t_.allow_transit();
  const auto n = t_.size();
  const double* tt = t_.task_times();
  const double* tw = t_.task_weights();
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
    const double slack = t_.budget() - r.time();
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
      d = or_opt_delta(t_, r, i, e, to, reversed, slack);
    }
    if (!reorders(d, slack)) return false;
    mark(r.node(i - 1));
    mark(r.node(e + 1));
    mark(r.node(to));
    mark(r.node(to + 1));
    mark(r.node(i));
    mark(r.node(e));
    r.move_segment(i, e, to, reversed, d.modes.data());
    return true;
  };
  int qs[2];
  // Segments starting or ending at p.
  for (int len = 1; len <= params_.or_opt_max; ++len) {
    for (const int i : {p, p - len + 1}) {
      const int e = i + len - 1;
      if (i < 1 || e > r.legs() - 1) continue;
      if (rb_.full()) {
        for (int to = 0; to < r.legs(); ++to) {
          if (attempt(i, e, to, false) || (len > 1 && attempt(i, e, to, true))) return true;
        }
        if (len == 1) break;
        continue;
      }
      for (const NodeIndex c : rb_.of(r.node(i))) {
        const int count = positions(r, c, qs);
        for (int q = 0; q < count; ++q) {
          if (attempt(i, e, qs[q], false) || (len > 1 && attempt(i, e, qs[q] - 1, true))) {
            return true;
          }
        }
      }
      for (const NodeIndex c : rb_.of(r.node(e))) {
        const int count = positions(r, c, qs);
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

bool LocalSearch::add(SearchRoute& r) { return add_scan(r, false); }

void LocalSearch::collect_free(const SearchRoute& r) {
  free_.clear();
  const auto n = static_cast<NodeIndex>(t_.size());
  for (NodeIndex k = 0; k < n; ++k) {
    if (!r.visited(k) && !tabu(k) && t_.reachable(k)) free_.push_back(k);
  }
}

bool LocalSearch::add_scan(SearchRoute& r, bool record) {
  spend_ready_ = false;
  collect_free(r);
  if (t_.allow_transit()) return add_with_modes(r);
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
  bool any = false;
  double slack = t_.budget() - r.time();
  const std::uint32_t id = ++scan_id_;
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
  for (const NodeIndex k : free_) {
    const auto ki = static_cast<std::size_t>(k);
    bool rescan = seen_[ki] + 1 != id || !leg_exists(fits_[ki]) || !leg_exists(by_weight_[ki]) ||
                  !leg_exists(by_time_[ki]);
    // With candidate lists a full scan costs about two legs per neighbour: with more new
    // legs than that (a long 2-opt reversal), scan instead.
    if (!rescan && !nb_.full()) rescan = new_legs_.size() > 2 * nb_.of(k).size();
    if (!rescan) {
      const double quickest_old = by_time_[ki].a >= 0 ? by_time_[ki].dt : kInfinity;
      for (const int p : new_legs_) consider_insertion(r, k, p, slack);
      const InsertBest& c = fits_[ki];
      // A leg that did not fit the last slack may fit this larger one.
      rescan = (c.a >= 0 && c.dt > slack) || (slack > last_slack_ && quickest_old <= slack);
    }
    factor_[ki] = noise_rng_ != nullptr ? 1.0 + noise_ * noise_rng_->uniform() : 1.0;
    if (rescan) scan_insertions(r, k, slack);
    seen_[ki] = id;
  }
  for (;;) {
    double best_ratio = -1.0;
    std::size_t best_i = free_.size();
    for (std::size_t i = 0; i < free_.size(); ++i) {
      const auto ki = static_cast<std::size_t>(free_[i]);
      const InsertBest& c = fits_[ki];
      if (c.a >= 0 && c.ratio * factor_[ki] > best_ratio) {
        best_ratio = c.ratio * factor_[ki];
        best_i = i;
      }
    }
    if (best_i == free_.size()) break;
    const NodeIndex k_in = free_[best_i];
    const NodeIndex a_in = fits_[static_cast<std::size_t>(k_in)].a;
    const int p = r.position(a_in);
    r.insert(p, k_in, kTask, kTask);
    free_.erase(free_.begin() + static_cast<std::ptrdiff_t>(best_i));
    mark_at(r, p + 1);
    any = true;
    if (time_up()) {
      scan_id_ += 2;  // left half-updated
      return any;
    }
    slack = t_.budget() - r.time();
    for (const NodeIndex k : free_) {
      const auto ki = static_cast<std::size_t>(k);
      const InsertBest& c = fits_[ki];
      const bool stale = (c.a >= 0 && (c.a == a_in || c.dt > slack)) || by_weight_[ki].a == a_in ||
                         by_time_[ki].a == a_in;
      if (stale) {
        scan_insertions(r, k, slack);
      } else {
        consider_insertion(r, k, p, slack);
        consider_insertion(r, k, p + 1, slack);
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
  if (record) {
    spend_ops_.clear();
    for (const NodeIndex k : free_) {
      const auto ki = static_cast<std::size_t>(k);
      const InsertBest& w = by_weight_[ki];
      const InsertBest& t = by_time_[ki];
      if (w.a >= 0) spend_ops_.push_back({Op::Insert, r.position(w.a), k, w.dt, w.dw, {0, 0}});
      if (t.a >= 0 && t.a != w.a) {
        spend_ops_.push_back({Op::Insert, r.position(t.a), k, t.dt, t.dw, {0, 0}});
      }
    }
    spend_ready_ = true;
  }
  return any;
}

void LocalSearch::scan_insertions(const SearchRoute& r, NodeIndex k, double slack) {
  // insert_delta's sums in its order, without the modes; the bests in locals until the end.
  const auto n = t_.size();
  const auto ki = static_cast<std::size_t>(k);
  const double* in_t = t_.task_times() + ki;
  const double* in_w = t_.task_weights() + ki;
  const double* out_t = t_.task_times() + ki * n;
  const double* out_w = t_.task_weights() + ki * n;
  const double nt = t_.node_time(k);
  const double nw = t_.node_weight(k);
  InsertBest fit;
  InsertBest by_weight;
  InsertBest by_time;
  for_each_insert_leg(r, k, [&](int p) {
    const NodeIndex a = r.node(p);
    const NodeIndex b = r.node(p + 1);
    const auto ai = static_cast<std::size_t>(a) * n;
    const auto bi = static_cast<std::size_t>(b);
    note_insertion(fit, by_weight, by_time, nt - r.leg_time(p) + in_t[ai] + out_t[bi],
                   nw - r.leg_weight(p) + in_w[ai] + out_w[bi], a, b, slack);
  });
  fits_[ki] = fit;
  by_weight_[ki] = by_weight;
  by_time_[ki] = by_time;
}

void LocalSearch::consider_insertion(const SearchRoute& r, NodeIndex k, int p, double slack) {
  const auto n = t_.size();
  const auto ki = static_cast<std::size_t>(k);
  const NodeIndex a = r.node(p);
  const NodeIndex b = r.node(p + 1);
  const auto ai = static_cast<std::size_t>(a) * n;
  const auto bi = static_cast<std::size_t>(b);
  note_insertion(
      fits_[ki], by_weight_[ki], by_time_[ki],
      t_.node_time(k) - r.leg_time(p) + t_.task_times()[ai + ki] + t_.task_times()[ki * n + bi],
      t_.node_weight(k) - r.leg_weight(p) + t_.task_weights()[ai + ki] +
          t_.task_weights()[ki * n + bi],
      a, b, slack);
}

void LocalSearch::note_insertion(InsertBest& fit, InsertBest& by_weight, InsertBest& by_time,
                                 double dt, double dw, NodeIndex a, NodeIndex b, double slack) {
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

bool LocalSearch::add_with_modes(SearchRoute& r) {
  bool any = false;
  for (;;) {
    const double slack = t_.budget() - r.time();
    double best_ratio = -1.0;
    NodeIndex best_k = -1;
    int best_p = -1;
    std::size_t best_i = 0;
    Delta best;
    for (std::size_t i = 0; i < free_.size(); ++i) {
      const NodeIndex k = free_[i];
      const double factor = noise_rng_ != nullptr ? 1.0 + noise_ * noise_rng_->uniform() : 1.0;
      for_each_insert_leg(r, k, [&](int p) {
        const Delta d = insert_delta(t_, r, k, p, slack);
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
    r.insert(best_p, best_k, best.modes[0], best.modes[1]);
    free_.erase(free_.begin() + static_cast<std::ptrdiff_t>(best_i));
    mark_at(r, best_p + 1);
    any = true;
    if (time_up()) break;
  }
  return any;
}

void LocalSearch::note_spend(Op& by_weight, Op& by_time, double dt, double dw, int p, NodeIndex k,
                             std::uint8_t m1, std::uint8_t m2) {
  if (by_weight.p < 0 || dw > by_weight.dw + kWeightEps ||
      (dw >= by_weight.dw - kWeightEps && dt < by_weight.dt)) {
    by_weight = {Op::Insert, p, k, dt, dw, {m1, m2}};
  }
  if (by_time.p < 0 || dt < by_time.dt) by_time = {Op::Insert, p, k, dt, dw, {m1, m2}};
}

void LocalSearch::push_spend(const Op& by_weight, const Op& by_time) {
  if (by_weight.p >= 0) spend_ops_.push_back(by_weight);
  if (by_time.p >= 0 && by_time.p != by_weight.p) spend_ops_.push_back(by_time);
}

void LocalSearch::add_path_spends(const SearchRoute& r) {
  // free_ holds the unvisited, non-tabu waypoints.
  for (const NodeIndex k : free_) free_mark_[static_cast<std::size_t>(k)] = 1;
  auto is_free = [&](NodeIndex v) { return free_mark_[static_cast<std::size_t>(v)] != 0; };
  auto offer = [&](int p, const NodeIndex* ks, int count) {
    const Delta d = run_delta(t_, r, p + 1, 0, ks, count, kInfinity);
    if (!d.ok || d.dw <= kWeightEps) return;
    spend_ops_.push_back({Op::InsertPath,
                          p,
                          ks[0],
                          d.dt,
                          d.dw,
                          {d.modes[0], d.modes[1], d.modes[2], d.modes[3]},
                          ks[1],
                          count == 3 ? ks[2] : -1});
  };
  for (int p = 0; p < r.legs(); ++p) {
    const NodeIndex a = r.node(p);
    const NodeIndex b = r.node(p + 1);
    for (const NodeIndex k1 : nb_.of(a)) {
      if (!is_free(k1) || !t_.usable(a, k1)) continue;
      for (const NodeIndex k2 : nb_.of(k1)) {
        if (k2 == b || !is_free(k2) || !t_.usable(k1, k2)) continue;
        NodeIndex ks[3] = {k1, k2, -1};
        if (t_.usable(k2, b)) offer(p, ks, 2);
        if (path_insertions_ < 3) continue;
        for (const NodeIndex k3 : nb_.of(k2)) {
          if (k3 == b || k3 == k1 || !is_free(k3) || !t_.usable(k2, k3) || !t_.usable(k3, b)) {
            continue;
          }
          ks[2] = k3;
          offer(p, ks, 3);
        }
      }
    }
  }
  for (const NodeIndex k : free_) free_mark_[static_cast<std::size_t>(k)] = 0;
}

bool LocalSearch::conflict(const Op& spend, const Op& free) {
  // A removal at q touches legs q-1 and q; a leg toggle touches its own leg.
  if (free.kind == Op::Remove) return free.p == spend.p || free.p == spend.p + 1;
  // Two removed at q, q+1: legs q-1 .. q+1.
  if (free.kind == Op::RemoveRun) return spend.p >= free.p - 1 && spend.p <= free.p + 1;
  return free.p == spend.p;
}

void LocalSearch::apply_pair(SearchRoute& r, const Op& spend, const Op* free) {
  // The waypoints next to every changed leg are marked for the next shorten().
  mark(r.node(spend.p));
  mark(r.node(spend.p + 1));
  if (spend.kind == Op::Insert || spend.kind == Op::InsertPath) mark(spend.k);
  if (spend.kind == Op::InsertPath) mark(spend.k2);
  if (spend.kind == Op::InsertPath && spend.k3 >= 0) mark(spend.k3);
  if (free != nullptr) {
    if (free->kind == Op::Toggle) {
      mark(r.node(free->p));
      mark(r.node(free->p + 1));
    } else {
      mark(r.node(free->p - 1));
      mark(r.node(free->p + (free->kind == Op::RemoveRun ? 2 : 1)));
    }
  }
  auto apply_spend = [&] {
    if (spend.kind == Op::Insert) {
      r.insert(spend.p, spend.k, spend.modes[0], spend.modes[1]);
    } else if (spend.kind == Op::InsertPath) {
      const NodeIndex ks[3] = {spend.k, spend.k2, spend.k3};
      r.replace_run(spend.p + 1, 0, {ks, spend.k3 >= 0 ? 3U : 2U}, spend.modes);
    } else {
      r.set_mode(spend.p, spend.modes[0]);
    }
  };
  if (free == nullptr) {
    apply_spend();
    return;
  }
  // Change the later part of the route first so that the earlier index stays valid.
  const bool free_first = free->p > spend.p;
  auto apply_free = [&] {
    if (free->kind == Op::Remove) {
      r.remove(free->p, free->modes[0]);
    } else if (free->kind == Op::RemoveRun) {
      r.replace_run(free->p, 2, {}, free->modes);
    } else {
      r.set_mode(free->p, free->modes[0]);
    }
  };
  if (free_first) {
    apply_free();
    apply_spend();
  } else {
    apply_spend();
    apply_free();
  }
}

bool LocalSearch::exchange(SearchRoute& r) { return exchange_from(r, false); }

bool LocalSearch::exchange_from(SearchRoute& r, bool have_spend) {
  const int m = r.legs();
  const double slack = t_.budget() - r.time();

  free_ops_.clear();
  for (int p = 1; p < m; ++p) {
    if (pinned(r.node(p))) continue;
    for (const double s : {kInfinity, kNoSlack}) {
      const Delta d = remove_delta(t_, r, p, s);
      if (d.ok && d.dt < -kTimeEps)
        free_ops_.push_back({Op::Remove, p, -1, d.dt, d.dw, {d.modes[0], 0}});
      if (!t_.allow_transit()) break;
    }
    if (!params_.run_moves || p + 2 > m || pinned(r.node(p + 1))) continue;
    for (const double s : {kInfinity, kNoSlack}) {
      const Delta d = run_delta(t_, r, p, 2, nullptr, 0, s);
      if (d.ok && d.dt < -kTimeEps)
        free_ops_.push_back({Op::RemoveRun, p, -1, d.dt, d.dw, {d.modes[0], 0}});
      if (!t_.allow_transit()) break;
    }
  }
  if (t_.allow_transit()) {
    for (int p = 0; p < m; ++p) {
      if (r.mode(p) != kTask) continue;
      const Delta d = toggle_delta(t_, r, p);
      if (d.ok && d.dt < -kTimeEps)
        free_ops_.push_back({Op::Toggle, p, -1, d.dt, d.dw, {d.modes[0], 0}});
    }
  }
  std::sort(free_ops_.begin(), free_ops_.end(), [](const Op& a, const Op& b) {
    return a.dw > b.dw || (a.dw == b.dw && (a.p < b.p || (a.p == b.p && a.dt < b.dt)));
  });

  if (!have_spend) {
    // The best insertion of every free waypoint, by weight and by time.
    collect_free(r);
    spend_ops_.clear();
    for (const NodeIndex k : free_) {
      Op by_weight{Op::Insert, -1, k, kInfinity, 0.0, {0, 0}};
      Op by_time = by_weight;
      for_each_insert_leg(r, k, [&](int p) {
        const Delta d = insert_delta(t_, r, k, p, kInfinity);
        if (!d.ok || d.dw <= kWeightEps) return;
        note_spend(by_weight, by_time, d.dt, d.dw, p, k, d.modes[0], d.modes[1]);
      });
      push_spend(by_weight, by_time);
    }
  }
  spend_ready_ = false;
  if (path_insertions_ > 0) add_path_spends(r);
  if (t_.allow_transit()) {
    for (int p = 0; p < m; ++p) {
      if (r.mode(p) != kTransit) continue;
      const Delta d = toggle_delta(t_, r, p);
      if (d.ok && d.dw > kWeightEps)
        spend_ops_.push_back({Op::Toggle, p, -1, d.dt, d.dw, {d.modes[0], 0}});
    }
  }

  double best_gain = kWeightEps;
  const Op* best_spend = nullptr;
  const Op* best_free = nullptr;
  bool direct = false;
  for (const Op& s : spend_ops_) {
    if (s.dw <= best_gain) continue;
    if (s.dt <= slack) {
      best_gain = s.dw;
      best_spend = &s;
      best_free = nullptr;
      direct = true;
      continue;
    }
    const double need = s.dt - slack;
    for (const Op& f : free_ops_) {
      if (s.dw + f.dw <= best_gain) break;
      if (f.dt > -need || conflict(s, f)) continue;
      best_gain = s.dw + f.dw;
      best_spend = &s;
      best_free = &f;
      break;
    }
  }

  // A waypoint (or, with run moves, two consecutive ones) replaced in place by one.
  // Without a weight gain anywhere, a replacement of equal weight that saves time (unit
  // scores: a nearer waypoint for a farther one) frees time for the next insertion.
  int rp_p = -1;
  int rp_len = 1;
  NodeIndex rp_ks[3] = {-1, -1, -1};
  int rp_count = 1;
  Delta rp;
  double best_saving = -kTimeEps;
  auto consider_replace = [&](int p, int len, const NodeIndex* ks, int count, const Delta& d) {
    const bool gain = d.dw > best_gain;
    const bool saving = best_gain <= kWeightEps && d.dw >= -kWeightEps && d.dw <= kWeightEps &&
                        d.dt < best_saving && (rp_p < 0 || rp.dw <= kWeightEps);
    if (gain || saving) {
      if (gain) best_gain = d.dw;
      if (!gain) best_saving = d.dt;
      rp_p = p;
      rp_len = len;
      std::copy(ks, ks + count, rp_ks);
      rp_count = count;
      rp = d;
    }
  };
  auto try_replace = [&](int p, int len, NodeIndex k) {
    if (r.visited(k) || tabu(k)) return;
    const Delta d = run_delta(t_, r, p, len, &k, 1, slack);
    if (!d.ok || d.dt > slack) return;
    consider_replace(p, len, &k, 1, d);
  };
  const int longest = params_.run_moves ? 2 : 1;
  for (int p = 1; p < m; ++p) {
    if (pinned(r.node(p))) continue;
    for (int len = 1; len <= longest; ++len) {
      if (len == 2 && (p + 2 > m || pinned(r.node(p + 1)))) break;
      if (!run_replaceable(t_, r, p, len, 1)) continue;
      if (!nb_.full()) {
        for (const NodeIndex k : nb_.of(r.node(p - 1))) try_replace(p, len, k);
        for (const NodeIndex k : nb_.of(r.node(p + len))) try_replace(p, len, k);
        continue;
      }
      // free_ holds the unvisited, non-tabu waypoints in increasing order.
      if (t_.allow_transit()) {
        for (const NodeIndex k : free_) try_replace(p, len, k);
        continue;
      }
      // Every leg does its task: run_delta's sums in its order; a Delta only for the
      // candidates that fit.
      const auto n = t_.size();
      const double* tt = t_.task_times();
      const double* tw = t_.task_weights();
      const auto a = static_cast<std::size_t>(r.node(p - 1)) * n;
      const auto b = static_cast<std::size_t>(r.node(p + len));
      const RunOut out = run_out(t_, r, p, len);
      const double out_t = out.dt;
      const double out_w = out.dw;
      for (const NodeIndex k : free_) {
        const auto kn = static_cast<std::size_t>(k) * n;
        const double dt =
            out_t + t_.node_time(k) + tt[a + static_cast<std::size_t>(k)] + tt[kn + b];
        if (!(dt < kInfinity) || dt > slack) continue;
        Delta d;
        d.ok = true;
        d.dt = dt;
        d.dw = out_w + t_.node_weight(k) + tw[a + static_cast<std::size_t>(k)] + tw[kn + b];
        consider_replace(p, len, &k, 1, d);
      }
    }
  }
  if (path_insertions_ > 0) {
    // Sparse graphs: one or two waypoints replaced by a path of two or three free ones.
    for (const NodeIndex k : free_) free_mark_[static_cast<std::size_t>(k)] = 1;
    auto is_free = [&](NodeIndex v) { return free_mark_[static_cast<std::size_t>(v)] != 0; };
    auto offer = [&](int p, int len, const NodeIndex* ks, int count) {
      const Delta d = run_delta(t_, r, p, len, ks, count, slack);
      if (d.ok && d.dt <= slack) consider_replace(p, len, ks, count, d);
    };
    for (int p = 1; p < m; ++p) {
      if (pinned(r.node(p))) continue;
      for (int len = 1; len <= 2; ++len) {
        if (len == 2 && (p + 2 > m || pinned(r.node(p + 1)))) break;
        const NodeIndex a = r.node(p - 1);
        const NodeIndex b = r.node(p + len);
        for (const NodeIndex k1 : nb_.of(a)) {
          if (!is_free(k1) || !t_.usable(a, k1)) continue;
          for (const NodeIndex k2 : nb_.of(k1)) {
            if (k2 == b || !is_free(k2) || !t_.usable(k1, k2)) continue;
            NodeIndex ks[3] = {k1, k2, -1};
            if (t_.usable(k2, b)) offer(p, len, ks, 2);
            if (path_insertions_ < 3) continue;
            for (const NodeIndex k3 : nb_.of(k2)) {
              if (k3 == b || k3 == k1 || !is_free(k3) || !t_.usable(k2, k3) || !t_.usable(k3, b)) {
                continue;
              }
              ks[2] = k3;
              offer(p, len, ks, 3);
            }
          }
        }
      }
    }
    for (const NodeIndex k : free_) free_mark_[static_cast<std::size_t>(k)] = 0;
  }
  // Nothing gains weight: an insertion paid for by a removal elsewhere that keeps the
  // weight and saves more time than the best replacement in place (unit scores: one
  // waypoint for another nearer the route), so that the next insertion may fit.
  if (equal_scores_ && best_spend == nullptr && (rp_p < 0 || rp.dw <= kWeightEps)) {
    double most_saved = rp_p >= 0 ? rp.dt : -kTimeEps;
    for (const Op& sp : spend_ops_) {
      // free_ops_ run by falling weight: the removals that balance sp are one window.
      auto f = std::partition_point(free_ops_.begin(), free_ops_.end(),
                                    [&](const Op& o) { return sp.dw + o.dw > kWeightEps; });
      for (; f != free_ops_.end() && sp.dw + f->dw >= -kWeightEps; ++f) {
        if (sp.dt + f->dt >= most_saved || conflict(sp, *f)) continue;
        most_saved = sp.dt + f->dt;
        best_spend = &sp;
        best_free = &*f;
      }
    }
    if (best_spend != nullptr) rp_p = -1;
  }
  if (rp_p >= 0 && (rp.dw > kWeightEps || best_spend == nullptr)) {
    r.replace_run(rp_p, rp_len, {rp_ks, static_cast<std::size_t>(rp_count)}, rp.modes.data());
    mark_at(r, rp_p);
  } else if (best_spend != nullptr) {
    apply_pair(r, *best_spend, direct ? nullptr : best_free);
  } else {
    return false;
  }
  if (r.time() > t_.budget()) repair(r);
  return true;
}

bool LocalSearch::repair(SearchRoute& r) {
  while (r.time() > t_.budget()) {
    const int m = r.legs();
    double best_key = kInfinity;
    int best_p = -1;
    int best_len = 1;
    bool best_toggle = false;
    std::uint8_t best_mode = kTask;
    // Keeps the change losing the least weight per time saved (both negative: key >= 0).
    auto consider = [&](const Delta& d, int p, int len, bool toggle) {
      if (!d.ok || d.dt >= -kTimeEps) return;
      const double key = d.dw / d.dt;
      if (key < best_key) {
        best_key = key;
        best_p = p;
        best_len = len;
        best_toggle = toggle;
        best_mode = d.modes[0];
      }
    };
    for (int p = 1; p < m; ++p) {
      if (!pinned(r.node(p))) consider(remove_delta(t_, r, p, kNoSlack), p, 1, false);
    }
    if (t_.allow_transit()) {
      for (int p = 0; p < m; ++p) {
        if (r.mode(p) == kTask) consider(toggle_delta(t_, r, p), p, 1, true);
      }
    }
    if (best_p < 0) {
      // No single waypoint can go (sparse graphs: no edge joins its neighbours): the run
      // from p of at most kBypassRun waypoints whose outer neighbours are joined.
      for (int p = 1; p < m; ++p) {
        const int len = bypass_run(r, p, kBypassRun);
        if (len > 1) consider(run_delta(t_, r, p, len, nullptr, 0, kNoSlack), p, len, false);
      }
    }
    if (best_p < 0) {
      // Only pinned waypoints left to drop: unpin them and try again.
      bool unpinned = false;
      for (int p = 1; p < m; ++p) {
        auto& pin = pinned_[static_cast<std::size_t>(r.node(p))];
        if (pin == stamp_) {
          pin = 0;
          unpinned = true;
        }
      }
      if (unpinned) continue;
      return false;
    }
    if (best_toggle) {
      r.set_mode(best_p, best_mode);
    } else if (best_len > 1) {
      r.replace_run(best_p, best_len, {}, &best_mode);
    } else {
      r.remove(best_p, best_mode);
    }
    mark_at(r, best_p);
  }
  return true;
}

bool LocalSearch::insert_through(SearchRoute& r, NodeIndex k) {
  double best_dt = kInfinity;
  int best_p = -1;
  NodeIndex best_j = -1;
  bool j_first = false;
  for (int p = 0; p < r.legs(); ++p) {
    const NodeIndex a = r.node(p);
    const NodeIndex b = r.node(p + 1);
    for (const NodeIndex j : nb_.of(k)) {
      if (r.visited(j)) continue;
      for (const bool first : {true, false}) {
        const NodeIndex x = first ? j : k;
        const NodeIndex y = first ? k : j;
        if (!t_.usable(a, x) || !t_.usable(x, y) || !t_.usable(y, b)) continue;
        const double dt =
            t_.time(a, x, kTask) + t_.time(x, y, kTask) + t_.time(y, b, kTask) - r.leg_time(p);
        if (dt < best_dt) {
          best_dt = dt;
          best_p = p;
          best_j = j;
          j_first = first;
        }
      }
    }
  }
  if (best_p < 0) return false;
  const NodeIndex x = j_first ? best_j : k;
  const NodeIndex y = j_first ? k : best_j;
  r.insert(best_p, x, t_.default_mode(r.node(best_p), x), t_.default_mode(x, r.node(best_p + 1)));
  r.insert(best_p + 1, y, t_.default_mode(x, y), t_.default_mode(y, r.node(best_p + 2)));
  mark_at(r, best_p + 1);
  mark_at(r, best_p + 2);
  pinned_[static_cast<std::size_t>(k)] = stamp_;
  pinned_[static_cast<std::size_t>(best_j)] = stamp_;
  return true;
}

bool LocalSearch::restart_small(SearchRoute& r, Rng& rng) {
  // A closed tour of three legs cannot lose a waypoint: start afresh from a random triangle
  // through the start that fits, if one is found in a few draws.
  const auto n = static_cast<std::uint64_t>(t_.size());
  const NodeIndex s = t_.start();
  for (int attempt = 0; attempt < 16; ++attempt) {
    const auto a = static_cast<NodeIndex>(rng.below(n));
    const auto b = static_cast<NodeIndex>(rng.below(n));
    if (a == s || b == s || a == b) continue;
    if (!t_.usable(s, a) || !t_.usable(a, b) || !t_.usable(b, s)) continue;
    const NodeIndex nodes[4] = {s, a, b, s};
    scratch_route_.assign(t_, nodes, {});
    if (!repair(scratch_route_)) continue;
    r = scratch_route_;
    mark_all(r);
    return true;
  }
  return false;
}

int LocalSearch::bypass_run(const SearchRoute& r, int p, int longest) const {
  const NodeIndex before = r.node(p - 1);
  for (int len = 2; len <= longest && p + len <= r.legs(); ++len) {
    if (pinned(r.node(p + len - 1))) return 0;
    if (!run_replaceable(t_, r, p, len, 0)) return 0;
    if (t_.usable(before, r.node(p + len))) return pinned(r.node(p)) ? 0 : len;
  }
  return 0;
}

bool LocalSearch::force_random(SearchRoute& r, Rng& rng) {
  // A random unvisited waypoint at its quickest position, even over time; the repair then
  // makes room around it (it is pinned until release_tabu()).
  const auto n = static_cast<std::uint64_t>(t_.size());
  for (int attempt = 0; attempt < 8; ++attempt) {
    const auto k = static_cast<NodeIndex>(rng.below(n));
    if (r.visited(k) || !t_.reachable(k)) continue;
    int best_p = -1;
    Delta best;
    for (int p = 0; p < r.legs(); ++p) {
      const Delta d = insert_delta(t_, r, k, p, kInfinity);
      if (d.ok && (best_p < 0 || d.dt < best.dt)) {
        best = d;
        best_p = p;
      }
    }
    if (best_p >= 0) {
      r.insert(best_p, k, best.modes[0], best.modes[1]);
      mark_at(r, best_p + 1);
      pinned_[static_cast<std::size_t>(k)] = stamp_;
      return true;
    }
    // No leg has both ends next to k (sparse graphs): reach it through one more unvisited
    // waypoint j, as a -> j -> k -> b or a -> k -> j -> b.
    if (insert_through(r, k)) return true;
  }
  return false;
}

void LocalSearch::perturb(SearchRoute& r, Rng& rng) {
  if (t_.closed_tour() && r.legs() <= 3 && restart_small(r, rng)) return;
  const int interior = r.legs() - 1;
  const auto most = static_cast<std::uint64_t>(
      std::clamp(std::floor(params_.perturb_fraction * static_cast<double>(interior)), 1.0,
                 static_cast<double>(std::max(1, params_.perturb_max))));
  // Nothing to remove from a bare start -> destination: only an insertion can perturb it.
  const std::uint64_t kinds = params_.spatial_ruin ? 6 : 5;
  const std::uint64_t kind = interior <= 0 ? 4 : rng.below(kinds);
  if (kind == 4) {
    if (force_random(r, rng)) return;
    if (interior <= 0) return;
  }
  if (kind == 3 && r.legs() >= 8) {
    // Double bridge on three distinct cut positions in 1..legs().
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
    if (t_.usable(r.node(p1 - 1), r.node(p2)) && t_.usable(r.node(p3 - 1), r.node(p1)) &&
        t_.usable(r.node(p2 - 1), r.node(p3))) {
      r.double_bridge(p1, p2, p3);
      // The joins now sit at p1-1, p1-1+(p3-p2) and p1-1+(p3-p1).
      for (const int q : {p1 - 1, p1 - 1 + (p3 - p2), p1 - 1 + (p3 - p1)}) {
        mark(r.node(q));
        mark(r.node(q + 1));
      }
      return;
    }
  }
  const std::uint64_t count = 1 + rng.below(most);
  if (kind == 5) {
    // Spatial ruin: a random visited waypoint and its nearest visited neighbours, so that
    // the (tabu) region is left and the route has to cover another one.
    const NodeIndex c =
        r.node(1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(interior))));
    std::uint64_t removed = 0;
    auto drop = [&](NodeIndex v) {
      const int q = r.position(v);
      if (q < 1 || q >= r.legs() || pinned(v)) return;
      const Delta d = remove_delta(t_, r, q, kInfinity);
      if (!d.ok) return;
      tabu_[static_cast<std::size_t>(v)] = stamp_;
      r.remove(q, d.modes[0]);
      mark_at(r, q);
      ++removed;
    };
    drop(c);
    for (const NodeIndex v : nb_.of(c)) {
      if (removed >= count) break;
      drop(v);
    }
    return;
  }
  if (kind <= 1) {
    // A run of consecutive waypoints.
    int p = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(interior)));
    for (std::uint64_t c = 0; c < count && p < r.legs();) {
      const Delta d = remove_delta(t_, r, p, kInfinity);
      if (d.ok) {
        tabu_[static_cast<std::size_t>(r.node(p))] = stamp_;
        r.remove(p, d.modes[0]);
        mark_at(r, p);
        ++c;
        continue;
      }
      // No edge joins p's neighbours (sparse graphs): the shortest longer run from p whose
      // outer neighbours are joined goes instead.
      const int len = bypass_run(r, p, static_cast<int>(count - c));
      if (len > 0) {
        for (int q = p; q < p + len; ++q) tabu_[static_cast<std::size_t>(r.node(q))] = stamp_;
        const std::uint8_t mode = t_.default_mode(r.node(p - 1), r.node(p + len));
        r.replace_run(p, len, {}, &mode);
        mark_at(r, p);
        c += static_cast<std::uint64_t>(len);
      } else {
        ++p;
        ++c;
      }
    }
    return;
  }
  for (std::uint64_t c = 0; c < count && r.legs() > 1; ++c) {
    const int p = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(r.legs() - 1)));
    const Delta d = remove_delta(t_, r, p, kInfinity);
    if (d.ok) {
      tabu_[static_cast<std::size_t>(r.node(p))] = stamp_;
      r.remove(p, d.modes[0]);
      mark_at(r, p);
    }
  }
}

}  // namespace auvplan::search
