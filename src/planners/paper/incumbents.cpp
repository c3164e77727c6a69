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

RunLoop::RunLoop(const StopCondition& stop, std::int64_t own_iterations, std::int64_t own_stall,
                 bool verbose, const char* planner)
    : started_(std::chrono::steady_clock::now()),
      stop_(stop),
      max_iterations_(stop.max_iterations() >= 0 ? stop.max_iterations()
                      : own_iterations > 0       ? own_iterations
                                                 : -1),
      stall_(own_stall),
      verbose_(verbose),
      planner_(planner) {
  if (max_iterations_ < 0 && stall_ <= 0 && stop.stall_limit() < 0 && !stop.has_time_limit()) {
    throw InputError("", fmt::format("--param iterations (planner {})", planner),
                     "iterations=0 runs until another limit stops it: give --time-limit, "
                     "--iterations or stall=N");
  }
}

bool RunLoop::done() const {
  if (max_iterations_ >= 0 && iteration_ >= max_iterations_) return true;
  if (stall_ > 0 && since_improvement_ >= stall_) return true;
  return stop_.should_stop(iteration_, since_improvement_);
}

void RunLoop::end_iteration(bool improved, const Incumbents& incumbents, SolveResult& result) {
  ++iteration_;
  since_improvement_ = improved ? 0 : since_improvement_ + 1;
  result.convergence.push_back(incumbents.best_cost());
  if (!verbose_) return;
  const double now = seconds();
  if (now < next_report_) return;
  next_report_ = now + 1.0;
  fmt::print(stderr, "{}: {:.1f} s, iteration {}, best cost {:.6f}, best feasible {:.6f}\n",
             planner_, now, iteration_, incumbents.best_cost(), incumbents.best_feasible_cost());
}

void RunLoop::finish(const Mission& mission, const Incumbents& incumbents,
                     SolveResult& result) const {
  result.iterations = iteration_;
  incumbents.fill(mission, result);
  result.seconds = seconds();
}

double RunLoop::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

}  // namespace auvplan::paper
