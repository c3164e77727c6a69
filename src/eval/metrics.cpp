#include "auvplan/eval/metrics.hpp"

#include "auvplan/eval/validator.hpp"

namespace auvplan {

RouteMetrics evaluate(const Mission& mission, const Route& route, const CostParams& params) {
  RouteMetrics m;
  const auto n = static_cast<NodeIndex>(mission.size());
  auto valid_index = [n](NodeIndex i) { return i >= 0 && i < n; };
  for (std::size_t k = 0; k < route.nodes.size(); ++k) {
    const NodeIndex i = route.nodes[k];
    if (!valid_index(i)) {
      m.travel_time = kInfinity;
      continue;
    }
    // A closed tour's final return to the start collects nothing twice.
    const bool closing = k + 1 == route.nodes.size() && k > 0 && i == route.nodes.front();
    if (!closing && mission.waypoint(i).task) {
      const auto& t = *mission.waypoint(i).task;
      m.travel_time += t.duration;
      m.weight += mission.node_weight(i);
      m.priority_sum += t.priority;
      m.risk_sum += t.risk;
      ++m.tasks;
    }
    if (k == 0) continue;
    const NodeIndex h = route.nodes[k - 1];
    if (!valid_index(h)) continue;
    const EdgeIndex e = mission.edge_index(h, i);
    if (e == kNoEdge) {
      m.travel_time = kInfinity;
      m.distance = kInfinity;
      continue;
    }
    const Edge& edge = mission.edge(e);
    m.distance += edge.distance;
    if (route.is_transit(k - 1) || !edge.has_task) {
      m.travel_time += mission.transit_time(h, i);
    } else {
      m.travel_time += mission.leg_time(h, i);
      m.weight += edge.weight;
      m.priority_sum += edge.task.priority;
      m.risk_sum += edge.task.risk;
      ++m.tasks;
    }
  }
  m.violation = violation(m.travel_time, mission.time_available());
  m.cost = total_cost(m.risk_sum, m.priority_sum, m.travel_time, mission.time_available(), params);
  m.feasible = validate(mission, route).ok();
  return m;
}

}  // namespace auvplan
