#include <cmath>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/replan/replan.hpp"

namespace auvplan {

using nlohmann::json;

json replan_result_to_json(const ReplanResult& r, std::uint64_t seed) {
  const Mission& updated = *r.state.updated;
  const Mission& residual = *r.state.residual;
  json doc = route_to_json(updated, r.route, evaluate(updated, r.route));
  json rest = json::array();
  for (const NodeIndex i : r.residual_route.nodes) rest.push_back(waypoint_id_json(residual, i));
  auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  doc["replan"] = {
      {"current", waypoint_id_json(updated, r.state.current)},
      {"elapsed_at_current", r.state.elapsed_at_current},
      {"time_left", r.state.time_left},
      {"finished", r.state.finished},
      {"residual_route", std::move(rest)},
      {"feasible", r.feasible},
      {"collected_weight", r.collected_weight},
      {"planned_weight", r.planned_weight},
      {"total_weight", r.collected_weight + r.planned_weight},
      {"planned_finish", finite(r.planned_finish)},
      {"planner", r.solve.planner},
      {"status", to_string(r.solve.status)},
      {"seed", seed},
      {"seconds", r.seconds},
  };
  if (!r.feasible) doc["replan"]["problem"] = r.residual_report.summary();
  return doc;
}

}  // namespace auvplan
