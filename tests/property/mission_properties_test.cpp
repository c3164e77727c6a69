// Properties of the model and of evaluation on random small missions.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/eval/validator.hpp"
#include "property/random_missions.hpp"

namespace auvplan {
namespace {

using testing::random_mission_spec;
using testing::random_walk;

RC_GTEST_PROP(MissionProperties, MatricesAreConsistent, (std::uint64_t seed)) {
  const Mission m(random_mission_spec(seed));
  const auto n = static_cast<NodeIndex>(m.size());
  for (NodeIndex i = 0; i < n; ++i) {
    std::size_t degree = 0;
    for (NodeIndex j = 0; j < n; ++j) {
      const EdgeIndex e = m.edge_index(i, j);
      RC_ASSERT(e == m.edge_index(j, i));
      RC_ASSERT(m.leg_time(i, j) == m.leg_time(j, i));  // no currents: symmetric
      RC_ASSERT(m.edge_weight(i, j) == m.edge_weight(j, i));
      if (e == kNoEdge) {
        RC_ASSERT(m.leg_time(i, j) == kInfinity);
        RC_ASSERT(m.edge_weight(i, j) == 0.0);
        continue;
      }
      ++degree;
      const Edge& edge = m.edge(e);
      RC_ASSERT(edge.a < edge.b);
      RC_ASSERT((edge.a == std::min(i, j) && edge.b == std::max(i, j)));
      const auto& p = m.waypoint(i);
      const auto& q = m.waypoint(j);
      const double d = std::sqrt((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) +
                                 (p.z - q.z) * (p.z - q.z));
      RC_ASSERT(std::abs(edge.distance - d) <= 1e-9 * (1.0 + d));
      RC_ASSERT(m.transit_time(i, j) == edge.distance / m.speed());
      const double duration = edge.has_task ? edge.task.duration : 0.0;
      RC_ASSERT(m.leg_time(i, j) == m.transit_time(i, j) + duration);
      RC_ASSERT(m.edge_weight(i, j) == (edge.has_task ? edge.task.priority / edge.task.risk : 0.0));
    }
    const auto nb = m.neighbours(i);
    RC_ASSERT(nb.size() == degree);
    for (std::size_t k = 0; k < nb.size(); ++k) {
      RC_ASSERT(m.has_edge(i, nb[k]));
      if (k > 0) RC_ASSERT(nb[k - 1] < nb[k]);
    }
    const auto& w = m.waypoint(i);
    RC_ASSERT(m.node_weight(i) == (w.task ? w.task->priority / w.task->risk : 0.0));
    RC_ASSERT(m.node_time(i) == (w.task ? w.task->duration : 0.0));
  }
}

RC_GTEST_PROP(MissionProperties, EvaluateAndValidateAgree, (std::uint64_t seed)) {
  const Mission m(random_mission_spec(seed));
  for (std::uint64_t k = 0; k < 8; ++k) {
    const Route r = random_walk(m, seed * 31 + k);
    const RouteMetrics x = evaluate(m, r);
    const ValidationReport v = validate(m, r);
    RC_ASSERT(x.feasible == v.ok());
    if (v.violates(Criterion::MissingEdge)) continue;
    RC_ASSERT(std::abs(x.travel_time - v.travel_time) <= 1e-9 * (1.0 + v.travel_time));
    RC_ASSERT(std::abs(x.weight - v.weight) <= 1e-9 * (1.0 + v.weight));
    if (v.ok()) {
      RC_ASSERT(x.travel_time <= m.time_available() * (1.0 + kTimeTolerance));
      RC_ASSERT(x.violation == 0.0);
      RC_ASSERT(r.nodes.front() == m.start());
      RC_ASSERT(r.nodes.back() == m.destination());
    }
  }
}

}  // namespace
}  // namespace auvplan
