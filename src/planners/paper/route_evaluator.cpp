#include "auvplan/planners/paper/route_evaluator.hpp"

#include <algorithm>
#include <cmath>

#include "auvplan/eval/validator.hpp"

namespace auvplan {

RouteEvaluator::RouteEvaluator(const Mission& mission, const CostParams& params)
    : mission_(mission),
      params_(params),
      // Half the validator's tolerance: whatever this calls feasible, validate() accepts,
      // even if the two sum the same times in a different order.
      time_limit_(mission.time_available() * (1.0 + 0.5 * kTimeTolerance)),
      stamp_(mission.size(), 0) {
  edge_priority_.reserve(mission.edges().size());
  edge_risk_.reserve(mission.edges().size());
  for (const Edge& e : mission.edges()) {
    edge_priority_.push_back(e.has_task ? e.task.priority : 0.0);
    edge_risk_.push_back(e.has_task ? e.task.risk : 0.0);
  }
  node_priority_.assign(mission.size(), 0.0);
  node_risk_.assign(mission.size(), 0.0);
  for (std::size_t i = 0; i < mission.size(); ++i) {
    const auto& task = mission.spec().waypoints[i].task;
    if (task) {
      node_priority_[i] = task->priority;
      node_risk_[i] = task->risk;
    }
  }
}

CandidateScore RouteEvaluator::score(std::span<const NodeIndex> nodes) {
  CandidateScore s;
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0U);
    epoch_ = 1;
  }
  const auto n = static_cast<NodeIndex>(mission_.size());
  const NodeIndex start = mission_.start();
  const NodeIndex dest = mission_.destination();
  const Matrix<EdgeIndex>& edge_id = mission_.edge_index_matrix();
  const Matrix<double>& leg = mission_.leg_time_matrix();

  if (nodes.size() < 2) ++s.defects;
  if (nodes.empty()) {
    s.cost = kStructuralPenalty * s.defects + 1e6;
    return s;
  }
  if (nodes.front() != start) ++s.defects;
  if (nodes.back() != dest) ++s.defects;

  double time = 0.0;
  double priority = 0.0;
  double risk = 0.0;
  bool repeated_node = false;
  bool missing_edge = false;
  bool unknown = false;
  const std::size_t count = nodes.size();
  for (std::size_t k = 0; k < count; ++k) {
    const NodeIndex v = nodes[k];
    if (v < 0 || v >= n) {
      unknown = true;
      continue;
    }
    const auto vi = static_cast<std::size_t>(v);
    // A closed tour's return to its start neither repeats it nor does its task twice.
    const bool closing = k + 1 == count && k > 0 && v == nodes.front();
    if (!closing) {
      if (stamp_[vi] == epoch_) repeated_node = true;
      stamp_[vi] = epoch_;
      time += mission_.node_time(v);
      priority += node_priority_[vi];
      risk += node_risk_[vi];
    }
    if (k == 0) continue;
    const NodeIndex u = nodes[k - 1];
    if (u < 0 || u >= n) continue;
    const auto ui = static_cast<std::size_t>(u);
    const EdgeIndex e = edge_id(ui, vi);
    const double t = leg(ui, vi);
    if (e == kNoEdge || !std::isfinite(t)) {
      missing_edge = true;
      continue;
    }
    time += t;
    priority += edge_priority_[static_cast<std::size_t>(e)];
    risk += edge_risk_[static_cast<std::size_t>(e)];
  }
  // Without repeated nodes only the tour [s, a, s] can traverse an edge twice.
  const bool repeated_edge = count == 3 && nodes[0] == nodes[2] && nodes[0] != nodes[1] && !unknown;
  s.defects += static_cast<int>(unknown) + static_cast<int>(repeated_node) +
               static_cast<int>(missing_edge) + static_cast<int>(repeated_edge);
  s.travel_time = time;
  s.cost = total_cost(risk, priority, time, mission_.time_available(), params_) +
           kStructuralPenalty * s.defects;
  s.feasible = s.defects == 0 && time <= time_limit_;
  return s;
}

}  // namespace auvplan
