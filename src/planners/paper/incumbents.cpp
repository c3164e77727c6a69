#include "planners/paper/incumbents.hpp"

#include <fmt/format.h>

#include <cstdio>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan::paper {

bool Incumbents::offer(std::span<const NodeIndex> nodes, const CandidateScore& s) {
  if (s.feasible && s.cost < best_feasible_cost_) {
    best_feasible_cost_ = s.cost;
    best_feasible_.assign(nodes.begin(), nodes.end());
  }
  if (s.cost < best_cost_ || best_.empty()) {
    const bool improved = s.cost < best_cost_;
    best_cost_ = s.cost;
    best_.assign(nodes.begin(), nodes.end());
    return improved;
  }
  return false;
}

void Incumbents::fill(const Mission& mission, SolveResult& result) const {
  result.found_feasible = has_feasible();
  result.route = Route{has_feasible() ? best_feasible_ : best_, {}};
  result.best_cost_route = Route{best_, {}};
  result.status = has_feasible() ? SolveStatus::Feasible : SolveStatus::NoFeasible;
  if (has_feasible()) {
    const ValidationReport report = validate(mission, result.route);
    if (!report.ok()) {
      throw InternalError(
          fmt::format("{}: the fast evaluator accepted a route the validator "
                      "rejects: {}",
                      result.planner, report.summary()));
    }
  }
}

IterationBudget IterationBudget::make(const StopCondition& stop, std::int64_t own_iterations,
                                      std::int64_t own_stall, const std::string& planner) {
  IterationBudget b;
  b.max_iterations = stop.max_iterations() >= 0 ? stop.max_iterations()
                     : own_iterations > 0       ? own_iterations
                                                : -1;
  b.stall = own_stall;
  if (b.max_iterations < 0 && b.stall <= 0 && stop.stall_limit() < 0 && !stop.has_time_limit()) {
    throw InputError("", fmt::format("--param iterations (planner {})", planner),
                     "iterations=0 runs until another limit stops it: give --time-limit, "
                     "--iterations or stall=N");
  }
  return b;
}

void Progress::report(std::int64_t iteration, const Incumbents& incumbents, const RunTimer& timer) {
  if (!enabled_) return;
  const double now = timer.seconds();
  if (now < next_) return;
  next_ = now + 1.0;
  fmt::print(stderr, "{}: {:.1f} s, iteration {}, best cost {:.6f}, best feasible {:.6f}\n",
             planner_, now, iteration, incumbents.best_cost(), incumbents.best_feasible_cost());
}

}  // namespace auvplan::paper
