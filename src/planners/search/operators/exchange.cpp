#include "planners/search/operators/exchange.hpp"

#include <algorithm>

#include "planners/search/operators/repair.hpp"
#include "planners/search/operators/replacement.hpp"

namespace auvplan::search {
namespace {

/// Keeps the best insertion of k by weight (ties: less time) and by time.
void note_spend(ExchangeOp& by_weight, ExchangeOp& by_time, double dt, double dw, int p,
                NodeIndex k, std::uint8_t m1, std::uint8_t m2) {
  if (by_weight.p < 0 || dw > by_weight.dw + kWeightEps ||
      (dw >= by_weight.dw - kWeightEps && dt < by_weight.dt)) {
    by_weight = {ExchangeOp::Insert, p, k, dt, dw, {m1, m2}};
  }
  if (by_time.p < 0 || dt < by_time.dt) by_time = {ExchangeOp::Insert, p, k, dt, dw, {m1, m2}};
}

void push_spend(ExchangeOps& ops, const ExchangeOp& by_weight, const ExchangeOp& by_time) {
  if (by_weight.p >= 0) ops.spend.push_back(by_weight);
  if (by_time.p >= 0 && by_time.p != by_weight.p) ops.spend.push_back(by_time);
}

/// The best pair: the spend move of most weight that fits directly or with the free move
/// that pays for it (the first fitting one, free moves running by falling weight).
struct Pair {
  const ExchangeOp* spend = nullptr;
  const ExchangeOp* free = nullptr;
  bool direct = false;
};

Pair best_pair(const ExchangeOps& ops, double slack, double& best_gain) {
  Pair best;
  for (const ExchangeOp& s : ops.spend) {
    if (s.dw <= best_gain) continue;
    if (s.dt <= slack) {
      best_gain = s.dw;
      best = {&s, nullptr, true};
      continue;
    }
    const double need = s.dt - slack;
    for (const ExchangeOp& f : ops.free) {
      if (s.dw + f.dw <= best_gain) break;
      if (f.dt > -need || Exchange::conflict(s, f)) continue;
      best_gain = s.dw + f.dw;
      // `direct` is not reset: a direct insertion found earlier makes a better pair found
      // later apply its insertion alone (the repair then pays for it). Kept so that the
      // search's routes stay what they were; changing it is a measured change of its own.
      best.spend = &s;
      best.free = &f;
      break;
    }
  }
  return best;
}

/// Unit scores, nothing gaining weight: an insertion paid for by a removal elsewhere that
/// keeps the weight and saves more time than `most_saved`, so that the next insertion may
/// fit. The removals that balance a spend move are one window of the sorted free moves.
bool equal_weight_pair(const ExchangeOps& ops, double most_saved, Pair& best) {
  for (const ExchangeOp& sp : ops.spend) {
    auto f = std::partition_point(ops.free.begin(), ops.free.end(),
                                  [&](const ExchangeOp& o) { return sp.dw + o.dw > kWeightEps; });
    for (; f != ops.free.end() && sp.dw + f->dw >= -kWeightEps; ++f) {
      if (sp.dt + f->dt >= most_saved || Exchange::conflict(sp, *f)) continue;
      most_saved = sp.dt + f->dt;
      best.spend = &sp;
      best.free = &*f;
    }
  }
  return best.spend != nullptr;
}

}  // namespace

void Exchange::collect_free_moves(const SearchState& s, const SearchRoute& r, ExchangeOps& ops) {
  const LegTable& t = s.t;
  const int m = r.legs();
  ops.free.clear();
  for (int p = 1; p < m; ++p) {
    if (s.pinned(r.node(p))) continue;
    for (const double slack : {kInfinity, kNoSlack}) {
      const Delta d = remove_delta(t, r, p, slack);
      if (d.ok && d.dt < -kTimeEps)
        ops.free.push_back({ExchangeOp::Remove, p, -1, d.dt, d.dw, {d.modes[0], 0}});
      if (!t.allow_transit()) break;
    }
    if (!s.params.run_moves || p + 2 > m || s.pinned(r.node(p + 1))) continue;
    for (const double slack : {kInfinity, kNoSlack}) {
      const Delta d = run_delta(t, r, p, 2, nullptr, 0, slack);
      if (d.ok && d.dt < -kTimeEps)
        ops.free.push_back({ExchangeOp::RemoveRun, p, -1, d.dt, d.dw, {d.modes[0], 0}});
      if (!t.allow_transit()) break;
    }
  }
  if (t.allow_transit()) {
    for (int p = 0; p < m; ++p) {
      if (r.mode(p) != kTask) continue;
      const Delta d = toggle_delta(t, r, p);
      if (d.ok && d.dt < -kTimeEps)
        ops.free.push_back({ExchangeOp::Toggle, p, -1, d.dt, d.dw, {d.modes[0], 0}});
    }
  }
  std::sort(ops.free.begin(), ops.free.end(), [](const ExchangeOp& a, const ExchangeOp& b) {
    return a.dw > b.dw || (a.dw == b.dw && (a.p < b.p || (a.p == b.p && a.dt < b.dt)));
  });
}

void Exchange::collect_spend_moves(SearchState& s, const SearchRoute& r, ExchangeOps& ops,
                                   bool have_spend) {
  const LegTable& t = s.t;
  if (!have_spend) {
    s.collect_free(r);
    ops.spend.clear();
    for (const NodeIndex k : s.free) {
      ExchangeOp by_weight{ExchangeOp::Insert, -1, k, kInfinity, 0.0, {0, 0}};
      ExchangeOp by_time = by_weight;
      s.for_each_insert_leg(r, k, [&](int p) {
        const Delta d = insert_delta(t, r, k, p, kInfinity);
        if (!d.ok || d.dw <= kWeightEps) return;
        note_spend(by_weight, by_time, d.dt, d.dw, p, k, d.modes[0], d.modes[1]);
      });
      push_spend(ops, by_weight, by_time);
    }
  }
  ops.spend_ready = false;
  if (s.path_insertions > 0) add_path_spends(s, r, ops);
  if (t.allow_transit()) {
    for (int p = 0; p < r.legs(); ++p) {
      if (r.mode(p) != kTransit) continue;
      const Delta d = toggle_delta(t, r, p);
      if (d.ok && d.dw > kWeightEps)
        ops.spend.push_back({ExchangeOp::Toggle, p, -1, d.dt, d.dw, {d.modes[0], 0}});
    }
  }
}

void Exchange::add_path_spends(SearchState& s, const SearchRoute& r, ExchangeOps& ops) {
  const LegTable& t = s.t;
  for (const NodeIndex k : s.free) s.free_mark[static_cast<std::size_t>(k)] = 1;
  auto is_free = [&](NodeIndex v) { return s.free_mark[static_cast<std::size_t>(v)] != 0; };
  auto offer = [&](int p, const NodeIndex* ks, int count) {
    const Delta d = run_delta(t, r, p + 1, 0, ks, count, kInfinity);
    if (!d.ok || d.dw <= kWeightEps) return;
    ops.spend.push_back({ExchangeOp::InsertPath,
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
    for (const NodeIndex k1 : s.nb.of(a)) {
      if (!is_free(k1) || !t.usable(a, k1)) continue;
      for (const NodeIndex k2 : s.nb.of(k1)) {
        if (k2 == b || !is_free(k2) || !t.usable(k1, k2)) continue;
        NodeIndex ks[3] = {k1, k2, -1};
        if (t.usable(k2, b)) offer(p, ks, 2);
        if (s.path_insertions < 3) continue;
        for (const NodeIndex k3 : s.nb.of(k2)) {
          if (k3 == b || k3 == k1 || !is_free(k3) || !t.usable(k2, k3) || !t.usable(k3, b)) {
            continue;
          }
          ks[2] = k3;
          offer(p, ks, 3);
        }
      }
    }
  }
  for (const NodeIndex k : s.free) s.free_mark[static_cast<std::size_t>(k)] = 0;
}

bool Exchange::conflict(const ExchangeOp& spend, const ExchangeOp& free) {
  // A removal at q touches legs q-1 and q; a leg toggle touches its own leg.
  if (free.kind == ExchangeOp::Remove) return free.p == spend.p || free.p == spend.p + 1;
  // Two removed at q, q+1: legs q-1 .. q+1.
  if (free.kind == ExchangeOp::RemoveRun) return spend.p >= free.p - 1 && spend.p <= free.p + 1;
  return free.p == spend.p;
}

void Exchange::apply(SearchState& s, SearchRoute& r, const ExchangeOp& spend,
                     const ExchangeOp* free) {
  // The waypoints next to every changed leg are marked for the next shorten().
  s.mark(r.node(spend.p));
  s.mark(r.node(spend.p + 1));
  if (spend.kind == ExchangeOp::Insert || spend.kind == ExchangeOp::InsertPath) s.mark(spend.k);
  if (spend.kind == ExchangeOp::InsertPath) s.mark(spend.k2);
  if (spend.kind == ExchangeOp::InsertPath && spend.k3 >= 0) s.mark(spend.k3);
  if (free != nullptr) {
    if (free->kind == ExchangeOp::Toggle) {
      s.mark(r.node(free->p));
      s.mark(r.node(free->p + 1));
    } else {
      s.mark(r.node(free->p - 1));
      s.mark(r.node(free->p + (free->kind == ExchangeOp::RemoveRun ? 2 : 1)));
    }
  }
  auto apply_spend = [&] {
    if (spend.kind == ExchangeOp::Insert) {
      r.insert(spend.p, spend.k, spend.modes[0], spend.modes[1]);
    } else if (spend.kind == ExchangeOp::InsertPath) {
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
    if (free->kind == ExchangeOp::Remove) {
      r.remove(free->p, free->modes[0]);
    } else if (free->kind == ExchangeOp::RemoveRun) {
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

bool Exchange::run(SearchState& s, SearchRoute& r, ExchangeOps& ops, bool have_spend) {
  const double slack = s.t.budget() - r.time();
  collect_free_moves(s, r, ops);
  collect_spend_moves(s, r, ops, have_spend);
  double best_gain = kWeightEps;
  Pair pair = best_pair(ops, slack, best_gain);
  Replacement::Best rp;
  Replacement::search(s, r, slack, best_gain, rp);
  if (s.equal_scores && pair.spend == nullptr && (rp.p < 0 || rp.d.dw <= kWeightEps)) {
    if (equal_weight_pair(ops, rp.p >= 0 ? rp.d.dt : -kTimeEps, pair)) rp.p = -1;
  }
  if (rp.p >= 0 && (rp.d.dw > kWeightEps || pair.spend == nullptr)) {
    Replacement::apply(r, rp);
    s.mark_at(r, rp.p);
  } else if (pair.spend != nullptr) {
    apply(s, r, *pair.spend, pair.direct ? nullptr : pair.free);
  } else {
    return false;
  }
  if (r.time() > s.t.budget()) Repair::run(s, r);
  return true;
}

}  // namespace auvplan::search
