#include "auvplan/replan/replan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/planners/registry.hpp"

namespace auvplan {
namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Weight the executed legs collected, in the mission they were flown in.
double prefix_weight(const Mission& original, const Mission& updated, const Route& prefix) {
  double w = 0.0;
  for (std::size_t k = 0; k < prefix.nodes.size(); ++k) {
    const NodeIndex v = prefix.nodes[k];
    const bool closing = k > 0 && v == prefix.nodes.front();
    if (!closing) w += original.node_weight(v);
    if (k == 0 || prefix.is_transit(k - 1)) continue;
    const NodeIndex u = prefix.nodes[k - 1];
    w += original.has_edge(u, v) ? original.edge_weight(u, v) : updated.edge_weight(u, v);
  }
  return w;
}

Route stitch(const Route& prefix, const Route& rest) {
  Route out = prefix;
  const bool flags = !prefix.transit.empty() || !rest.transit.empty();
  if (flags) out.transit.resize(prefix.legs(), 0);
  for (std::size_t k = 1; k < rest.nodes.size(); ++k) {
    out.nodes.push_back(rest.nodes[k]);
    if (flags) out.transit.push_back(rest.is_transit(k - 1) ? 1 : 0);
  }
  return out;
}

}  // namespace

void check_replan_planner(const std::string& name, const PlannerParams& params) {
  if (name != "repair") {
    (void)make_planner(name, params);
  } else if (!params.empty()) {
    throw PlannerOptionError(name, params.begin()->first, "unknown parameter; known: none");
  }
}

ReplanResult replan(const Mission& mission, const MissionState& state,
                    const std::optional<Route>& previous, const StopCondition& stop,
                    const ReplanOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto lap = [t = t0]() mutable {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  };
  ReplanResult out;
  out.state = resolve_state(mission, state, previous);
  out.phases = out.state.phases;
  lap();
  const ResolvedState& rs = out.state;
  const Mission& residual = *rs.residual;
  out.collected_weight = prefix_weight(mission, *rs.updated, rs.prefix);

  if (rs.finished) {
    out.residual_route = Route{{rs.current}, {}};
    out.route = rs.prefix;
    out.feasible = true;
    out.solve.planner = options.planner;
    out.solve.status = SolveStatus::Optimal;
    out.solve.found_feasible = true;
    out.solve.route = out.residual_route;
    out.planned_finish = rs.elapsed_at_current;
    out.route_report = validate(*rs.updated, out.route);
    out.phases.finish = lap();
    out.seconds = seconds_since(t0);
    return out;
  }

  const std::optional<Route> suffix = previous ? route_suffix(*previous, rs.current) : std::nullopt;
  const Route repaired = repair_route(residual, suffix, stop);
  const ValidationReport repaired_report = validate(residual, repaired);
  out.phases.repair = lap();
  Route best = repaired;
  if (options.planner == "repair") {
    check_replan_planner(options.planner, options.params);  // no parameters to ignore
    out.solve.planner = "repair";
    out.solve.route = repaired;
    out.solve.found_feasible = repaired_report.ok();
    out.solve.status = repaired_report.ok() ? SolveStatus::Feasible : SolveStatus::NoFeasible;
    out.solve.iterations = 1;
  } else {
    auto planner = make_planner(options.planner, options.params);
    SolveOptions so = options.solve;
    so.warm_start = repaired;
    // The call's own limit covers everything: the planner gets what the resolution and the
    // repair left, less a reserve for the validation and stitching after it.
    StopCondition planner_stop = stop;
    if (stop.has_time_limit()) {
      const double reserve = std::min(0.05 * stop.time_limit(), 0.25e-3);
      planner_stop.with_time_limit(std::max(0.0, stop.time_limit() - reserve));
    }
    if (planner_stop.time_is_up()) {
      // No time left for a planner: the repair is the answer.
      out.solve.planner = options.planner;
      out.solve.route = repaired;
      out.solve.found_feasible = false;
      out.solve.status = SolveStatus::Timeout;
    } else {
      if (stop.has_time_limit()) out.phases.planner_limit = planner_stop.remaining();
      const double cpu0 = thread_cpu_seconds();
      out.solve = planner->solve(residual, planner_stop, so);
      out.phases.planner_cpu = thread_cpu_seconds() - cpu0;
    }
    if (out.solve.found_feasible) {
      const ValidationReport r = validate(residual, out.solve.route);
      if (!r.ok()) {
        throw InternalError(
            fmt::format("planner {} returned a residual route the validator rejects: {}",
                        out.solve.planner, r.summary()));
      }
      if (!repaired_report.ok() || r.weight > repaired_report.weight + 1e-12)
        best = out.solve.route;
    }
  }
  out.phases.planner = lap();
  out.residual_route = best;
  out.residual_report = validate(residual, best);
  out.feasible = out.residual_report.ok();
  out.planned_weight = out.residual_report.weight;
  out.planned_finish = rs.elapsed_at_current + out.residual_report.travel_time;
  out.route = stitch(rs.prefix, best);
  out.route_report = validate(*rs.updated, out.route);
  if (out.feasible) {
    for (const auto& v : out.route_report.violations) {
      if (v.criterion != Criterion::OverTime) {
        throw InternalError("stitched route breaks the mission's criteria: " + v.message);
      }
    }
  }
  out.phases.finish = lap();
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace auvplan
