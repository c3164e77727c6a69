#pragma once
// O(1) evaluation of every local-search move on a SearchRoute: the change in total time
// (dt) and in collected weight (dw) computed from the legs the move removes and adds, the
// reversed-segment prefix sums for moves that reverse a part of the route (directed
// times), and the best modes for the new legs when transit is allowed. Weights are native
// on edges: inserting k between a and b changes the weight by
// w(a,k) + w(k,b) - w(a,b) + node_weight(k).

#include <array>
#include <cstdint>

#include "planners/search/leg_table.hpp"
#include "planners/search/search_route.hpp"

namespace auvplan::search {

/// The change a move makes. ok == false: the move is not possible (a missing edge).
struct Delta {
  double dt = kInfinity;
  double dw = 0.0;
  std::array<std::uint8_t, 4> modes{};  ///< modes of the new legs, in the move's order
  bool ok = false;
};

/// Weights closer than this are equal (ties are then broken by time).
inline constexpr double kWeightEps = 1e-9;
/// Time differences below this are not an improvement.
inline constexpr double kTimeEps = 1e-7;

/// Lexicographic improvement: fits in `slack` and gains weight, or keeps it and saves time.
inline bool improves(const Delta& d, double slack) noexcept {
  return d.ok && d.dt <= slack && (d.dw > kWeightEps || (d.dw >= -kWeightEps && d.dt < -kTimeEps));
}

/// Completes a move whose other changes are (base_dt, base_dw) with `count` <= 4 new legs
/// a[i] -> b[i]: for legs with a choice, the combination of modes of highest weight that
/// fits in `slack` (then the quickest); if none fits, the quickest combination.
inline Delta with_new_legs(const LegTable& t, double base_dt, double base_dw, const NodeIndex* a,
                           const NodeIndex* b, int count, double slack) noexcept {
  Delta d;
  if (!t.allow_transit()) {
    // Every leg in task mode: a missing edge has infinite time and never fits.
    double dt = base_dt;
    double dw = base_dw;
    for (int i = 0; i < count; ++i) {
      dt += t.time(a[i], b[i], kTask);
      dw += t.weight(a[i], b[i], kTask);
    }
    d.ok = dt < kInfinity;
    d.dt = dt;
    d.dw = dw;
    return d;
  }
  int choice[4];
  int nchoice = 0;
  double dt = base_dt;
  double dw = base_dw;
  for (int i = 0; i < count; ++i) {
    if (!t.usable(a[i], b[i])) return d;
    if (t.has_choice(a[i], b[i])) {
      choice[nchoice++] = i;
      continue;
    }
    const std::uint8_t m = t.default_mode(a[i], b[i]);
    d.modes[static_cast<std::size_t>(i)] = m;
    dt += t.time(a[i], b[i], m);
    dw += t.weight(a[i], b[i], m);
  }
  d.ok = true;
  if (nchoice == 0) {
    d.dt = dt;
    d.dw = dw;
    return d;
  }
  bool best_fits = false;
  double best_dt = kInfinity;
  double best_dw = 0.0;
  unsigned best_mask = 0;
  for (unsigned mask = 0; mask < (1U << nchoice); ++mask) {
    double mt = dt;
    double mw = dw;
    for (int c = 0; c < nchoice; ++c) {
      const int i = choice[c];
      const auto m = static_cast<std::uint8_t>((mask >> c) & 1U);
      mt += t.time(a[i], b[i], m);
      mw += t.weight(a[i], b[i], m);
    }
    const bool fits = mt <= slack;
    bool better = false;
    if (fits != best_fits) {
      better = fits;
    } else if (fits) {
      better = mw > best_dw + kWeightEps || (mw >= best_dw - kWeightEps && mt < best_dt);
    } else {
      better = mt < best_dt;
    }
    if (better) {
      best_fits = fits;
      best_dt = mt;
      best_dw = mw;
      best_mask = mask;
    }
  }
  for (int c = 0; c < nchoice; ++c) {
    d.modes[static_cast<std::size_t>(choice[c])] = static_cast<std::uint8_t>((best_mask >> c) & 1U);
  }
  d.dt = best_dt;
  d.dw = best_dw;
  return d;
}

/// Insert unvisited k between positions p and p+1.
inline Delta insert_delta(const LegTable& t, const SearchRoute& r, NodeIndex k, int p,
                          double slack) noexcept {
  const NodeIndex a[2] = {r.node(p), k};
  const NodeIndex b[2] = {k, r.node(p + 1)};
  return with_new_legs(t, t.node_time(k) - r.leg_time(p), t.node_weight(k) - r.leg_weight(p), a, b,
                       2, slack);
}

/// Whether the node at position p may be removed at all (a closed tour keeps 3 legs).
inline bool removable(const LegTable& t, const SearchRoute& r, int p) noexcept {
  return p >= 1 && p <= r.legs() - 1 && (!t.closed_tour() || r.legs() >= 4);
}

/// Remove the node at position p (1 <= p < legs()).
inline Delta remove_delta(const LegTable& t, const SearchRoute& r, int p, double slack) noexcept {
  if (!removable(t, r, p)) return {};
  const NodeIndex u = r.node(p);
  const NodeIndex a[1] = {r.node(p - 1)};
  const NodeIndex b[1] = {r.node(p + 1)};
  return with_new_legs(t, -t.node_time(u) - r.leg_time(p - 1) - r.leg_time(p),
                       -t.node_weight(u) - r.leg_weight(p - 1) - r.leg_weight(p), a, b, 1, slack);
}

/// Unvisited k takes the place of the node at position p.
inline Delta replace_delta(const LegTable& t, const SearchRoute& r, int p, NodeIndex k,
                           double slack) noexcept {
  const NodeIndex u = r.node(p);
  const NodeIndex a[2] = {r.node(p - 1), k};
  const NodeIndex b[2] = {k, r.node(p + 1)};
  return with_new_legs(t, t.node_time(k) - t.node_time(u) - r.leg_time(p - 1) - r.leg_time(p),
                       t.node_weight(k) - t.node_weight(u) - r.leg_weight(p - 1) - r.leg_weight(p),
                       a, b, 2, slack);
}

/// Whether the `len` nodes at positions p..p+len-1 may give way to `count` others: all
/// interior (len 0: p-1 and p are consecutive positions), a closed tour keeps 3 legs.
inline bool run_replaceable(const LegTable& t, const SearchRoute& r, int p, int len,
                            int count) noexcept {
  return p >= 1 && p + len <= r.legs() + (len == 0 ? 1 : 0) &&
         (!t.closed_tour() || r.legs() - len + count >= 3);
}

/// Replace the `len` (any) nodes at positions p..p+len-1 by the `count` (0..3) unvisited
/// nodes ks, in order: legs p-1 .. p+len-1 give way to node(p-1) -> ks... -> node(p+len).
/// What taking out the `len` nodes at positions p..p+len-1 and their len + 1 legs
/// (p-1 .. p+len-1) changes, before any new leg: dt and dw (both <= 0).
struct RunOut {
  double dt = 0.0;
  double dw = 0.0;
};
inline RunOut run_out(const LegTable& t, const SearchRoute& r, int p, int len) noexcept {
  RunOut out{-r.forward_time(p - 1, p + len), 0.0};
  for (int q = p - 1; q < p + len; ++q) out.dw -= r.leg_weight(q);
  for (int q = p; q < p + len; ++q) {
    out.dt -= t.node_time(r.node(q));
    out.dw -= t.node_weight(r.node(q));
  }
  return out;
}

inline Delta run_delta(const LegTable& t, const SearchRoute& r, int p, int len, const NodeIndex* ks,
                       int count, double slack) noexcept {
  if (!run_replaceable(t, r, p, len, count)) return {};
  const RunOut out = run_out(t, r, p, len);
  double base_dt = out.dt;
  double base_dw = out.dw;
  NodeIndex a[4];
  NodeIndex b[4];
  NodeIndex prev = r.node(p - 1);
  for (int c = 0; c < count; ++c) {
    base_dt += t.node_time(ks[c]);
    base_dw += t.node_weight(ks[c]);
    a[c] = prev;
    b[c] = ks[c];
    prev = ks[c];
  }
  a[count] = prev;
  b[count] = r.node(p + len);
  return with_new_legs(t, base_dt, base_dw, a, b, count + 1, slack);
}

/// 2-opt: reverse positions i+1..j (0 <= i, i+2 <= j <= legs()-1). The reversed legs keep
/// their weights; their time is read from the reverse prefix sums.
inline Delta two_opt_delta(const LegTable& t, const SearchRoute& r, int i, int j,
                           double slack) noexcept {
  const double back = r.reverse_time(i + 1, j);
  if (back == kInfinity) return {};
  const NodeIndex a[2] = {r.node(i), r.node(i + 1)};
  const NodeIndex b[2] = {r.node(j), r.node(j + 1)};
  return with_new_legs(t, back - r.forward_time(i + 1, j) - r.leg_time(i) - r.leg_time(j),
                       -r.leg_weight(i) - r.leg_weight(j), a, b, 2, slack);
}

/// Or-opt: move positions i..e (1 <= i <= e <= legs()-1) between p and p+1, where p < i-1
/// or e < p <= legs()-1, optionally reversed.
inline Delta or_opt_delta(const LegTable& t, const SearchRoute& r, int i, int e, int p,
                          bool reversed, double slack) noexcept {
  double base = -r.leg_time(i - 1) - r.leg_time(e) - r.leg_time(p);
  if (reversed) {
    const double back = r.reverse_time(i, e);
    if (back == kInfinity) return {};
    base += back - r.forward_time(i, e);
  }
  const NodeIndex first = reversed ? r.node(e) : r.node(i);
  const NodeIndex last = reversed ? r.node(i) : r.node(e);
  const NodeIndex a[3] = {r.node(i - 1), r.node(p), last};
  const NodeIndex b[3] = {r.node(e + 1), first, r.node(p + 1)};
  return with_new_legs(t, base, -r.leg_weight(i - 1) - r.leg_weight(e) - r.leg_weight(p), a, b, 3,
                       slack);
}

/// Exchange the waypoints at positions p < q (both interior).
inline Delta swap_delta(const LegTable& t, const SearchRoute& r, int p, int q,
                        double slack) noexcept {
  const NodeIndex u = r.node(p);
  const NodeIndex v = r.node(q);
  if (q == p + 1) {
    const NodeIndex a[3] = {r.node(p - 1), v, u};
    const NodeIndex b[3] = {v, u, r.node(q + 1)};
    return with_new_legs(t, -r.leg_time(p - 1) - r.leg_time(p) - r.leg_time(q),
                         -r.leg_weight(p - 1) - r.leg_weight(p) - r.leg_weight(q), a, b, 3, slack);
  }
  const NodeIndex a[4] = {r.node(p - 1), v, r.node(q - 1), u};
  const NodeIndex b[4] = {v, r.node(p + 1), u, r.node(q + 1)};
  return with_new_legs(
      t, -r.leg_time(p - 1) - r.leg_time(p) - r.leg_time(q - 1) - r.leg_time(q),
      -r.leg_weight(p - 1) - r.leg_weight(p) - r.leg_weight(q - 1) - r.leg_weight(q), a, b, 4,
      slack);
}

/// Switch leg p between doing its task and transit (only legs with a choice).
inline Delta toggle_delta(const LegTable& t, const SearchRoute& r, int p) noexcept {
  const NodeIndex a = r.node(p);
  const NodeIndex b = r.node(p + 1);
  if (!t.has_choice(a, b)) return {};
  Delta d;
  const auto m = static_cast<std::uint8_t>(r.mode(p) == kTask ? kTransit : kTask);
  d.modes[0] = m;
  d.dt = t.time(a, b, m) - r.leg_time(p);
  d.dw = t.weight(a, b, m) - r.leg_weight(p);
  d.ok = true;
  return d;
}

}  // namespace auvplan::search
