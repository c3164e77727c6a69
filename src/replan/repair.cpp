// The built-in repair of a previous route on a residual mission: keep what still can be
// done, bridge what cannot, trim to the time left, then fill the slack greedily. It is the
// warm start the planners get, and on its own (planner "repair") a sub-millisecond re-plan.

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>
#include <vector>

#include "auvplan/replan/replan.hpp"

namespace auvplan {
namespace {

constexpr double kEps = 1e-9;

class Repair {
 public:
  explicit Repair(const Mission& m)
      : m_(m),
        n_(static_cast<NodeIndex>(m.size())),
        leg_(m.leg_time_matrix().data().data()),
        w_(m.edge_weight_matrix().data().data()),
        budget_(m.time_available() * (1.0 + kTimeTolerance)),
        in_(m.size(), 0) {}

  Route run(const std::optional<Route>& suffix, const StopCondition& stop) {
    const NodeIndex s = m_.start();
    const NodeIndex d = m_.destination();
    r_.assign(1, s);
    std::fill(in_.begin(), in_.end(), 0);
    in_[idx(s)] = 1;
    if (suffix) {
      for (std::size_t k = 1; k < suffix->nodes.size(); ++k) {
        const NodeIndex v = suffix->nodes[k];
        if (v < 0 || v >= n_ || v == d || in_[idx(v)] || m_.neighbours(v).empty()) continue;
        const NodeIndex u = r_.back();
        if (has(u, v)) {
          push(v);
        } else {
          append_path(shortest_path(u, v));
        }
      }
    }
    if (!close_to_destination()) return fastest_route();
    trim();
    if (time() > budget_) return fastest_route();
    improve(stop);
    return Route{r_, {}};
  }

 private:
  static std::size_t idx(NodeIndex i) { return static_cast<std::size_t>(i); }
  double leg(NodeIndex a, NodeIndex b) const { return leg_[idx(a) * idx(n_) + idx(b)]; }
  double w(NodeIndex a, NodeIndex b) const { return w_[idx(a) * idx(n_) + idx(b)]; }
  bool has(NodeIndex a, NodeIndex b) const { return a != b && std::isfinite(leg(a, b)); }
  double nt(NodeIndex v) const { return m_.node_time(v); }
  double nw(NodeIndex v) const { return m_.node_weight(v); }
  bool usable(NodeIndex v) const { return !in_[idx(v)] && !m_.neighbours(v).empty(); }

  void push(NodeIndex v) {
    r_.push_back(v);
    in_[idx(v)] = 1;
  }
  void append_path(const std::vector<NodeIndex>& p) {
    for (std::size_t k = 1; k < p.size(); ++k) push(p[k]);
  }

  double time() const {
    double t = nt(r_.front());
    for (std::size_t k = 1; k < r_.size(); ++k) {
      t += leg(r_[k - 1], r_[k]);
      if (!(k + 1 == r_.size() && r_[k] == r_.front())) t += nt(r_[k]);
    }
    return t;
  }

  // Fastest path from u to v through waypoints not yet on the route (v may be on it only
  // when it is the closing destination); {} when there is none.
  std::vector<NodeIndex> shortest_path(NodeIndex u, NodeIndex v) const {
    std::vector<double> dist(idx(n_), kInfinity);
    std::vector<NodeIndex> from(idx(n_), -1);
    using Item = std::pair<double, NodeIndex>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    dist[idx(u)] = 0.0;
    heap.push({0.0, u});
    const NodeIndex d = m_.destination();
    while (!heap.empty()) {
      const auto [du, x] = heap.top();
      heap.pop();
      if (du > dist[idx(x)]) continue;
      if (x == v) break;
      if (x != u && x == d) continue;  // the destination ends a route, never passes it
      for (const NodeIndex y : m_.neighbours(x)) {
        if (y != v && in_[idx(y)]) continue;
        const double dy = du + leg(x, y) + (y == v ? 0.0 : nt(y));
        if (dy < dist[idx(y)]) {
          dist[idx(y)] = dy;
          from[idx(y)] = x;
          heap.push({dy, y});
        }
      }
    }
    if (u == v || !std::isfinite(dist[idx(v)])) return {};
    std::vector<NodeIndex> p;
    for (NodeIndex x = v; x != -1; x = from[idx(x)]) p.push_back(x);
    std::reverse(p.begin(), p.end());
    return p;
  }

  bool close_tour_from_start() {
    // s -> x -> y -> s, the cheapest triangle: the smallest closed tour there is.
    const NodeIndex s = r_.front();
    double best = kInfinity;
    NodeIndex bx = -1;
    NodeIndex by = -1;
    for (const NodeIndex x : m_.neighbours(s)) {
      for (const NodeIndex y : m_.neighbours(x)) {
        if (y == s || !has(y, s)) continue;
        const double t = leg(s, x) + nt(x) + leg(x, y) + nt(y) + leg(y, s);
        if (t < best) {
          best = t;
          bx = x;
          by = y;
        }
      }
    }
    if (bx < 0) return false;
    push(bx);
    push(by);
    r_.push_back(s);
    return true;
  }

  bool close_to_destination() {
    const NodeIndex d = m_.destination();
    const bool closed = d == r_.front();
    while (true) {
      if (closed && r_.size() <= 2) {
        // A closed tour needs two waypoints besides its start, else an edge repeats.
        for (std::size_t k = 1; k < r_.size(); ++k) in_[idx(r_[k])] = 0;
        r_.resize(1);
        return close_tour_from_start();
      }
      const NodeIndex u = r_.back();
      if (u == d && !closed) return true;
      if (has(u, d)) {
        r_.push_back(d);
        in_[idx(d)] = 1;
        return true;
      }
      const auto p = shortest_path(u, d);
      if (!p.empty()) {
        append_path(p);
        return true;
      }
      if (r_.size() == 1) return false;
      in_[idx(r_.back())] = 0;
      r_.pop_back();
    }
  }

  // Drops the waypoint that saves the most time per weight lost until the route fits.
  void trim() {
    double t = time();
    while (t > budget_ && r_.size() > 2) {
      std::size_t best_k = 0;
      double best_ratio = -1.0;
      double best_saved = 0.0;
      const bool closed = r_.front() == r_.back();
      for (std::size_t k = 1; k + 1 < r_.size(); ++k) {
        if (closed && r_.size() <= 4) break;
        const NodeIndex a = r_[k - 1];
        const NodeIndex v = r_[k];
        const NodeIndex b = r_[k + 1];
        if (!has(a, b)) continue;
        const double saved = leg(a, v) + nt(v) + leg(v, b) - leg(a, b);
        if (saved <= 0.0) continue;
        const double lost = std::max(w(a, v) + w(v, b) + nw(v) - w(a, b), 1e-12);
        const double ratio = saved / lost;
        if (ratio > best_ratio) {
          best_ratio = ratio;
          best_k = k;
          best_saved = saved;
        }
      }
      if (best_k == 0) return;
      in_[idx(r_[best_k])] = 0;
      r_.erase(r_.begin() + static_cast<std::ptrdiff_t>(best_k));
      t -= best_saved;
    }
  }

  Route fastest_route() {
    r_.assign(1, m_.start());
    std::fill(in_.begin(), in_.end(), 0);
    in_[idx(m_.start())] = 1;
    close_to_destination();
    return Route{r_, {}};
  }

  bool best_insertion(double& t) {
    double best_score = 0.0;
    std::size_t best_k = 0;
    NodeIndex best_v = -1;
    double best_dt = 0.0;
    for (NodeIndex v = 0; v < n_; ++v) {
      if (!usable(v)) continue;
      for (std::size_t k = 0; k + 1 < r_.size(); ++k) {
        const NodeIndex a = r_[k];
        const NodeIndex b = r_[k + 1];
        if (!has(a, v) || !has(v, b)) continue;
        const double dt = leg(a, v) + nt(v) + leg(v, b) - leg(a, b);
        if (t + dt > budget_) continue;
        const double dw = w(a, v) + w(v, b) + nw(v) - w(a, b);
        if (dw <= kEps) continue;
        const double score = dt <= kEps ? 1e300 * dw : dw / dt;
        if (score > best_score) {
          best_score = score;
          best_k = k;
          best_v = v;
          best_dt = dt;
        }
      }
    }
    if (best_v < 0) return false;
    r_.insert(r_.begin() + static_cast<std::ptrdiff_t>(best_k + 1), best_v);
    in_[idx(best_v)] = 1;
    t += best_dt;
    return true;
  }

  bool best_swap(double& t) {
    double best_dw = kEps;
    std::size_t best_k = 0;
    NodeIndex best_u = -1;
    double best_dt = 0.0;
    for (std::size_t k = 1; k + 1 < r_.size(); ++k) {
      const NodeIndex a = r_[k - 1];
      const NodeIndex v = r_[k];
      const NodeIndex b = r_[k + 1];
      const double t_old = leg(a, v) + nt(v) + leg(v, b);
      const double w_old = w(a, v) + w(v, b) + nw(v);
      for (NodeIndex u = 0; u < n_; ++u) {
        if (!usable(u) || !has(a, u) || !has(u, b)) continue;
        const double dt = leg(a, u) + nt(u) + leg(u, b) - t_old;
        if (t + dt > budget_) continue;
        const double dw = w(a, u) + w(u, b) + nw(u) - w_old;
        if (dw > best_dw) {
          best_dw = dw;
          best_k = k;
          best_u = u;
          best_dt = dt;
        }
      }
    }
    if (best_u < 0) return false;
    in_[idx(r_[best_k])] = 0;
    r_[best_k] = best_u;
    in_[idx(best_u)] = 1;
    t += best_dt;
    return true;
  }

  // Prefix sums of the leg times forwards and backwards (a reversed segment's time).
  void sums() {
    const std::size_t L = r_.size();
    fwd_.assign(L, 0.0);
    bwd_.assign(L, 0.0);
    for (std::size_t k = 1; k < L; ++k) {
      fwd_[k] = fwd_[k - 1] + leg(r_[k - 1], r_[k]);
      bwd_[k] = bwd_[k - 1] + leg(r_[k], r_[k - 1]);
    }
  }

  // A reordering or removal is taken when it gains weight and fits, or frees time without
  // losing weight (the time is then filled by insertions).
  // Time and weight changes of removing the waypoint at position k (its neighbours joined).
  std::pair<double, double> removal(std::size_t k) const {
    const NodeIndex a = r_[k - 1];
    const NodeIndex v = r_[k];
    const NodeIndex b = r_[k + 1];
    return {leg(a, b) - leg(a, v) - nt(v) - leg(v, b), w(a, b) - w(a, v) - w(v, b) - nw(v)};
  }

  bool worth(double t, double dt, double dw) const {
    return (dw > kEps && t + dt <= budget_) || (dt < -1e-7 && dw >= -kEps);
  }

  // First 2-opt move worth taking (directed times: the reversed part from bwd_).
  bool two_opt(double& t) {
    const std::size_t L = r_.size();
    if (L < 5) return false;
    sums();
    for (std::size_t i = 1; i + 2 < L; ++i) {
      const NodeIndex a = r_[i - 1];
      const NodeIndex b = r_[i];
      for (std::size_t j = i + 1; j + 1 < L; ++j) {
        const NodeIndex c = r_[j];
        const NodeIndex d = r_[j + 1];
        if (!has(a, c) || !has(b, d)) continue;
        const double t_old = leg(a, b) + (fwd_[j] - fwd_[i]) + leg(c, d);
        const double t_new = leg(a, c) + (bwd_[j] - bwd_[i]) + leg(b, d);
        const double dw = w(a, c) + w(b, d) - w(a, b) - w(c, d);
        if (worth(t, t_new - t_old, dw)) {
          std::reverse(r_.begin() + static_cast<std::ptrdiff_t>(i),
                       r_.begin() + static_cast<std::ptrdiff_t>(j + 1));
          t += t_new - t_old;
          return true;
        }
      }
    }
    return false;
  }

  // First Or-opt move worth taking: a segment of 1..3 waypoints moved between two others,
  // either way round.
  bool or_opt(double& t) {
    const std::size_t L = r_.size();
    if (L < 4) return false;
    sums();
    for (std::size_t len = 1; len <= 3; ++len) {
      for (std::size_t i = 1; i + len < L; ++i) {
        const std::size_t e = i + len - 1;  // segment r_[i..e], e + 1 < L
        const NodeIndex a = r_[i - 1];
        const NodeIndex f = r_[i];
        const NodeIndex l = r_[e];
        const NodeIndex b = r_[e + 1];
        if (!has(a, b)) continue;
        const double inner = fwd_[e] - fwd_[i];
        const double inner_rev = bwd_[e] - bwd_[i];
        const double out_t = leg(a, f) + leg(l, b) - leg(a, b);
        const double out_w = w(a, f) + w(l, b) - w(a, b);
        for (std::size_t p = 0; p + 1 < L; ++p) {
          if (p + 1 >= i && p <= e) continue;  // a leg touching the segment
          const NodeIndex x = r_[p];
          const NodeIndex y = r_[p + 1];
          for (const bool rev : {false, true}) {
            if (rev && len == 1) break;
            const NodeIndex first = rev ? l : f;
            const NodeIndex last = rev ? f : l;
            if (!has(x, first) || !has(last, y)) continue;
            const double dt =
                leg(x, first) + leg(last, y) - leg(x, y) - out_t + (rev ? inner_rev - inner : 0.0);
            const double dw = w(x, first) + w(last, y) - w(x, y) - out_w;
            if (!worth(t, dt, dw)) continue;
            std::vector<NodeIndex> seg(r_.begin() + static_cast<std::ptrdiff_t>(i),
                                       r_.begin() + static_cast<std::ptrdiff_t>(e + 1));
            if (rev) std::reverse(seg.begin(), seg.end());
            std::vector<NodeIndex> out;
            out.reserve(L);
            for (std::size_t q = 0; q < L; ++q) {
              if (q >= i && q <= e) continue;
              out.push_back(r_[q]);
              if (q == p) out.insert(out.end(), seg.begin(), seg.end());
            }
            r_ = std::move(out);
            t += dt;
            return true;
          }
        }
      }
    }
    return false;
  }

  // A waypoint whose removal loses no weight but saves time (edge profits: w(a, b) can be
  // worth as much as w(a, v) + w(v, b)).
  bool free_removal(double& t) {
    const bool closed = r_.front() == r_.back();
    if (r_.size() <= (closed ? 4U : 2U)) return false;
    for (std::size_t k = 1; k + 1 < r_.size(); ++k) {
      if (!has(r_[k - 1], r_[k + 1])) continue;
      const auto [dt, dw] = removal(k);
      if (!worth(t, dt, dw)) continue;
      in_[idx(r_[k])] = 0;
      r_.erase(r_.begin() + static_cast<std::ptrdiff_t>(k));
      t += dt;
      return true;
    }
    return false;
  }

  // The best pair of a removal and an insertion elsewhere that gains weight and fits:
  // insertions sorted by weight gained, so that for each removal the first one that fits
  // (and does not touch it) is its best partner.
  bool exchange(double& t) {
    const std::size_t L = r_.size();
    const bool closed = r_.front() == r_.back();
    if (L <= (closed ? 4U : 2U)) return false;
    ins_.clear();
    for (NodeIndex v = 0; v < n_; ++v) {
      if (!usable(v)) continue;
      for (std::size_t p = 0; p + 1 < L; ++p) {
        const NodeIndex a = r_[p];
        const NodeIndex b = r_[p + 1];
        if (!has(a, v) || !has(v, b)) continue;
        const double dw = w(a, v) + w(v, b) + nw(v) - w(a, b);
        if (dw <= kEps) continue;
        ins_.push_back({dw, leg(a, v) + nt(v) + leg(v, b) - leg(a, b), p, v});
      }
    }
    if (ins_.empty()) return false;
    std::sort(ins_.begin(), ins_.end(), [](const Ins& x, const Ins& y) {
      if (x.dw != y.dw) return x.dw > y.dw;
      if (x.v != y.v) return x.v < y.v;
      return x.p < y.p;
    });
    double best = kEps;
    std::size_t best_k = 0;
    std::size_t best_p = 0;
    NodeIndex best_v = -1;
    double best_dt = 0.0;
    for (std::size_t k = 1; k + 1 < L; ++k) {
      if (!has(r_[k - 1], r_[k + 1])) continue;
      const auto [rt, rw] = removal(k);
      for (const Ins& x : ins_) {
        if (x.dw + rw <= best) break;
        if (x.p == k - 1 || x.p == k) continue;  // its leg is gone with u
        if (t + rt + x.dt > budget_) continue;
        best = x.dw + rw;
        best_k = k;
        best_p = x.p;
        best_v = x.v;
        best_dt = rt + x.dt;
        break;
      }
    }
    if (best_v < 0) return false;
    in_[idx(r_[best_k])] = 0;
    in_[idx(best_v)] = 1;
    r_.insert(r_.begin() + static_cast<std::ptrdiff_t>(best_p + 1), best_v);
    r_.erase(r_.begin() + static_cast<std::ptrdiff_t>(best_p + 1 < best_k ? best_k + 1 : best_k));
    t += best_dt;
    return true;
  }

  // Fill by ratio; then reorder, drop, replace, exchange (each followed by filling again)
  // until none of them improves or the time is up.
  void improve(const StopCondition& stop) {
    double t = time();
    // The slack is filled whatever the clock says (a few microseconds: a route that fits
    // but leaves time unused is the worst warm start there is).
    while (best_insertion(t)) {
    }
    for (std::int64_t it = 0; !stop.time_is_up() && it < 100000; ++it) {
      if (best_insertion(t) || free_removal(t) || two_opt(t) || or_opt(t) || best_swap(t) ||
          exchange(t))
        continue;
      break;
    }
  }

  const Mission& m_;
  NodeIndex n_;
  const double* leg_;
  const double* w_;
  double budget_;
  std::vector<char> in_;
  std::vector<NodeIndex> r_;
  std::vector<double> fwd_;
  std::vector<double> bwd_;
  struct Ins {
    double dw;
    double dt;
    std::size_t p;  // between r_[p] and r_[p + 1]
    NodeIndex v;
  };
  std::vector<Ins> ins_;
};

}  // namespace

Route repair_route(const Mission& residual, const std::optional<Route>& previous_suffix,
                   const StopCondition& stop) {
  return Repair(residual).run(previous_suffix, stop);
}

std::optional<Route> route_suffix(const Route& route, NodeIndex from) {
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    if (route.nodes[k] != from) continue;
    Route out;
    out.nodes.assign(route.nodes.begin() + static_cast<std::ptrdiff_t>(k), route.nodes.end());
    if (!route.transit.empty()) {
      out.transit.assign(route.transit.begin() + static_cast<std::ptrdiff_t>(k),
                         route.transit.end());
    }
    return out;
  }
  return std::nullopt;
}

}  // namespace auvplan
