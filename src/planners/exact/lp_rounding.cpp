#include "lp_rounding.hpp"

#include <utility>

#include "greedy.hpp"

namespace auvplan::exact {

LpRounding::LpRounding(const OpModel& om, std::vector<std::uint8_t> usable)
    : om_(&om), usable_(std::move(usable)) {
  if (!usable_.empty()) quickest_ = quickest_times(om.mission(), &usable_);
}

double LpRounding::time_to_destination(NodeIndex v) const {
  return usable_.empty() ? om_->time_to_destination(v)
                         : quickest_.to_destination[static_cast<std::size_t>(v)];
}

NodeIndex LpRounding::toward_destination(NodeIndex v) const {
  return usable_.empty() ? om_->toward_destination(v)
                         : quickest_.after[static_cast<std::size_t>(v)];
}

Route LpRounding::round(const double* x) {
  const OpModel& om = *om_;
  const Mission& m = om.mission();
  const auto n = static_cast<NodeIndex>(om.nodes());
  const NodeIndex s = om.start();
  const NodeIndex d = om.destination();
  const double budget = m.time_available();
  visited_.assign(static_cast<std::size_t>(n), 0);
  Route seed;
  seed.nodes.push_back(s);
  visited_[static_cast<std::size_t>(s)] = 1;
  double time = m.node_time(s);
  NodeIndex cur = s;
  while (true) {
    NodeIndex next = -1;
    double best = 0.05;
    double leg_best = 0.0;
    for (const int pi : om.pairs_at(cur)) {
      const Pair& p = om.pairs()[static_cast<std::size_t>(pi)];
      const NodeIndex v = p.a == cur ? p.b : p.a;
      if (v == d || visited_[static_cast<std::size_t>(v)] != 0) continue;
      const int c = om.directed() ? p.travel[p.a == cur ? 0 : 1] : p.travel[0];
      if (c < 0 || x[c] <= best) continue;
      const double leg = om.columns()[static_cast<std::size_t>(c)].time +
                         (p.task >= 0 ? m.edge(p.edge).task.duration : 0.0);
      if (time + leg + m.node_time(v) + time_to_destination(v) > budget) continue;
      best = x[c];
      next = v;
      leg_best = leg;
    }
    if (next < 0) break;
    time += leg_best + m.node_time(next);
    visited_[static_cast<std::size_t>(next)] = 1;
    seed.nodes.push_back(next);
    cur = next;
  }
  // Close by the quickest way; give up when it crosses the walk.
  for (NodeIndex v = toward_destination(cur); v >= 0; v = toward_destination(v)) {
    if (v != d && visited_[static_cast<std::size_t>(v)] != 0) return {};
    seed.nodes.push_back(v);
    if (v == d) break;
    visited_[static_cast<std::size_t>(v)] = 1;
  }
  if (seed.nodes.back() != d) return {};
  if (om.closed() && seed.nodes.size() < 4) seed.nodes.clear();
  bias_.assign(static_cast<std::size_t>(n), 0.2);
  for (NodeIndex i = 0; i < n; ++i) {
    const int c = om.node_col(i);
    if (c >= 0) bias_[static_cast<std::size_t>(i)] += x[c];
  }
  return greedy_route(m, seed, &bias_, usable_.empty() ? nullptr : &usable_);
}

}  // namespace auvplan::exact
