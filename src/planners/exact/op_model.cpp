#include "op_model.hpp"

#include <algorithm>
#include <cmath>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/quickest_times.hpp"

namespace auvplan::exact {
namespace {

constexpr double kSymmetryTolerance = 1e-9;

bool same_time(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) return std::isinf(a) && std::isinf(b);
  return std::abs(a - b) <= kSymmetryTolerance * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

// How a leg over an edge is priced in the model.
struct LegMode {
  double travel_time = 0.0;  ///< time of the travel column
  double travel_weight = 0.0;
  bool task_column = false;       ///< a separate task-done column carries the task
  std::uint8_t transit_flag = 0;  ///< route flag when no task column decides it
};

LegMode leg_mode(const Mission& m, const Edge& e, NodeIndex i, NodeIndex j) {
  LegMode mode;
  if (!m.allow_transit()) {
    mode.travel_time = m.leg_time(i, j);
    mode.travel_weight = e.weight;
    return mode;
  }
  mode.travel_time = m.transit_time(i, j);
  if (!e.has_task) return mode;
  if (e.weight > 0.0 && e.task.duration > 0.0) {
    mode.task_column = true;
  } else if (e.weight > 0.0) {
    mode.travel_weight = e.weight;  // a free task: always done
  } else {
    mode.transit_flag = 1;  // a task worth nothing is never worth its time
  }
  return mode;
}

}  // namespace

OpModel::OpModel(const Mission& mission) : mission_(&mission) {
  const Mission& m = mission;
  const std::size_t n = m.size();
  start_ = m.start();
  dest_ = m.destination();
  closed_ = m.closed_tour();
  const double budget = m.time_available() * (1.0 + kTimeTolerance);

  for (const Edge& e : m.edges()) {
    if (!same_time(m.transit_time(e.a, e.b), m.transit_time(e.b, e.a))) {
      directed_ = true;
      break;
    }
  }

  // Reachability (model/quickest_times.hpp): quickest start -> i and i -> destination.
  const QuickestTimes quickest = quickest_times(m);
  const std::vector<double>& fwd = quickest.from_start;
  const std::vector<NodeIndex>& pred = quickest.before;
  back_ = quickest.to_destination;
  toward_dest_ = quickest.after;
  const auto at = [](const std::vector<double>& v, NodeIndex i) {
    return v[static_cast<std::size_t>(i)];
  };

  if (!closed_) {
    infeasible_ = !(at(fwd, dest_) <= budget);
    if (!infeasible_) {
      for (NodeIndex v = dest_; v != -1; v = pred[static_cast<std::size_t>(v)]) {
        shortest_.nodes.push_back(v);
      }
      std::reverse(shortest_.nodes.begin(), shortest_.nodes.end());
      if (m.allow_transit()) {
        for (std::size_t k = 0; k + 1 < shortest_.nodes.size(); ++k) {
          const Edge& e = m.edge(m.edge_index(shortest_.nodes[k], shortest_.nodes[k + 1]));
          shortest_.transit.push_back(e.has_task && !(e.weight > 0.0 && e.task.duration == 0.0));
        }
      }
    }
  } else {
    infeasible_ = !(m.node_time(start_) <= budget);
  }

  node_col_.assign(n, -1);
  pairs_at_.assign(n, {});
  if (infeasible_) return;

  auto node_ok = [&](NodeIndex i) { return quickest.may_visit(m, i, budget); };
  auto arc_ok = [&](NodeIndex i, NodeIndex j, double time) {
    return quickest.may_travel(m, i, j, time, budget);
  };

  for (NodeIndex i = 0; i < static_cast<NodeIndex>(n); ++i) {
    if (!node_ok(i)) continue;
    node_col_[static_cast<std::size_t>(i)] = static_cast<int>(cols_.size());
    Column c;
    c.kind = ColumnKind::Node;
    c.tail = c.head = i;
    c.time = m.node_time(i);
    c.weight = m.node_weight(i);
    if (i == start_ || i == dest_) c.lb = 1.0;
    cols_.push_back(c);
  }

  for (EdgeIndex ei = 0; ei < static_cast<EdgeIndex>(m.edges().size()); ++ei) {
    const Edge& e = m.edge(ei);
    if (node_col(e.a) < 0 || node_col(e.b) < 0) continue;
    const LegMode ab = leg_mode(m, e, e.a, e.b);
    const LegMode ba = leg_mode(m, e, e.b, e.a);
    const bool ok_ab = arc_ok(e.a, e.b, ab.travel_time);
    const bool ok_ba = arc_ok(e.b, e.a, ba.travel_time);
    if (!ok_ab && !ok_ba) continue;
    Pair p;
    p.a = e.a;
    p.b = e.b;
    p.edge = ei;
    const int pi = static_cast<int>(pairs_.size());
    auto add_travel = [&](NodeIndex t, NodeIndex h, const LegMode& mode) {
      Column c;
      c.kind = ColumnKind::Travel;
      c.tail = t;
      c.head = h;
      c.pair = pi;
      c.time = mode.travel_time;
      c.weight = mode.travel_weight;
      cols_.push_back(c);
      return static_cast<int>(cols_.size()) - 1;
    };
    if (!directed_) {
      p.travel[0] = add_travel(e.a, e.b, ab);
    } else {
      if (ok_ab) p.travel[0] = add_travel(e.a, e.b, ab);
      if (ok_ba) p.travel[1] = add_travel(e.b, e.a, ba);
    }
    if (ab.task_column) {
      Column c;
      c.kind = ColumnKind::Task;
      c.tail = e.a;
      c.head = e.b;
      c.pair = pi;
      c.time = e.task.duration;
      c.weight = e.weight;
      p.task = static_cast<int>(cols_.size());
      cols_.push_back(c);
    }
    pairs_.push_back(p);
    pairs_at_[static_cast<std::size_t>(e.a)].push_back(pi);
    pairs_at_[static_cast<std::size_t>(e.b)].push_back(pi);
  }

  // Degree rows: sum of travel columns at i = 2 y_i (1 at a path's ends, 2 at a tour's start).
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(n); ++i) {
    const int yi = node_col(i);
    if (yi < 0) continue;
    SparseRow row;
    for (const int pi : pairs_at_[static_cast<std::size_t>(i)]) {
      for (const int c : pairs_[static_cast<std::size_t>(pi)].travel) {
        if (c >= 0) {
          row.idx.push_back(c);
          row.val.push_back(1.0);
        }
      }
    }
    if (i == start_ || i == dest_) {
      row.lo = row.hi = closed_ ? 2.0 : 1.0;
    } else {
      row.idx.push_back(yi);
      row.val.push_back(-2.0);
    }
    rows_.push_back(std::move(row));
    if (directed_ && (closed_ || (i != start_ && i != dest_))) {
      SparseRow flow;
      for (const int pi : pairs_at_[static_cast<std::size_t>(i)]) {
        for (const int c : pairs_[static_cast<std::size_t>(pi)].travel) {
          if (c < 0) continue;
          flow.idx.push_back(c);
          flow.val.push_back(cols_[static_cast<std::size_t>(c)].tail == i ? 1.0 : -1.0);
        }
      }
      rows_.push_back(std::move(flow));
    }
  }
  SparseRow budget_row;
  for (int c = 0; c < static_cast<int>(cols_.size()); ++c) {
    if (cols_[static_cast<std::size_t>(c)].time != 0.0) {
      budget_row.idx.push_back(c);
      budget_row.val.push_back(cols_[static_cast<std::size_t>(c)].time);
    }
  }
  budget_row.lo = -kInfinity;
  budget_row.hi = m.time_available();
  rows_.push_back(std::move(budget_row));
}

int OpModel::pair_of(NodeIndex i, NodeIndex j) const {
  for (const int pi : pairs_at_[static_cast<std::size_t>(i)]) {
    const Pair& p = pairs_[static_cast<std::size_t>(pi)];
    if ((p.a == i && p.b == j) || (p.a == j && p.b == i)) return pi;
  }
  return -1;
}

double OpModel::weight_of(const double* x) const {
  double w = 0.0;
  for (std::size_t c = 0; c < cols_.size(); ++c) w += cols_[c].weight * x[c];
  return w;
}

Route OpModel::extract_route(const double* x) const {
  const std::size_t n = nodes();
  auto on = [&](int c) { return c >= 0 && x[c] > 0.5; };
  Route route;
  std::vector<std::uint8_t> pair_used(pairs_.size(), 0);
  std::vector<std::uint8_t> visited(n, 0);
  std::size_t used_total = 0;
  for (const Pair& p : pairs_) {
    for (const int c : p.travel) used_total += on(c) ? 1 : 0;
  }
  NodeIndex cur = start_;
  route.nodes.push_back(cur);
  visited[static_cast<std::size_t>(cur)] = 1;
  while (true) {
    int next_pair = -1;
    NodeIndex next = -1;
    for (const int pi : pairs_at_[static_cast<std::size_t>(cur)]) {
      if (pair_used[static_cast<std::size_t>(pi)] != 0) continue;
      const Pair& p = pairs_[static_cast<std::size_t>(pi)];
      const NodeIndex other = p.a == cur ? p.b : p.a;
      const int forward_col = directed_ ? p.travel[p.a == cur ? 0 : 1] : p.travel[0];
      if (on(forward_col)) {
        next_pair = pi;
        next = other;
        break;
      }
    }
    if (next_pair < 0) return {};
    pair_used[static_cast<std::size_t>(next_pair)] = 1;
    const Pair& p = pairs_[static_cast<std::size_t>(next_pair)];
    if (mission_->allow_transit()) {
      std::uint8_t flag = 0;
      if (p.task >= 0) {
        flag = on(p.task) ? 0 : 1;
      } else {
        flag = leg_mode(*mission_, mission_->edge(p.edge), cur, next).transit_flag;
      }
      route.transit.push_back(flag);
    }
    route.nodes.push_back(next);
    if (next == dest_) break;
    if (visited[static_cast<std::size_t>(next)] != 0) return {};
    visited[static_cast<std::size_t>(next)] = 1;
    cur = next;
  }
  if (route.legs() != used_total || route.legs() < (closed_ ? 3U : 1U)) return {};
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(n); ++i) {
    if (on(node_col(i)) != (visited[static_cast<std::size_t>(i)] != 0 || i == dest_)) return {};
  }
  for (const Pair& p : pairs_) {
    if (on(p.task) && pair_used[static_cast<std::size_t>(&p - pairs_.data())] == 0) return {};
  }
  return route;
}

std::vector<double> OpModel::encode(const Route& route) const {
  std::vector<double> x(cols_.size(), 0.0);
  if (route.nodes.size() < 2 || route.nodes.front() != start_ || route.nodes.back() != dest_) {
    return {};
  }
  for (const NodeIndex v : route.nodes) {
    if (v < 0 || static_cast<std::size_t>(v) >= nodes() || node_col(v) < 0) return {};
    x[static_cast<std::size_t>(node_col(v))] = 1.0;
  }
  for (std::size_t k = 0; k < route.legs(); ++k) {
    const NodeIndex u = route.nodes[k];
    const NodeIndex v = route.nodes[k + 1];
    const int pi = pair_of(u, v);
    if (pi < 0) return {};
    const Pair& p = pairs_[static_cast<std::size_t>(pi)];
    const int c = directed_ ? p.travel[p.a == u ? 0 : 1] : p.travel[0];
    if (c < 0 || x[static_cast<std::size_t>(c)] != 0.0) return {};
    x[static_cast<std::size_t>(c)] = 1.0;
    if (p.task >= 0 && !route.is_transit(k)) x[static_cast<std::size_t>(p.task)] = 1.0;
  }
  return x;
}

}  // namespace auvplan::exact
