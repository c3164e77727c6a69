#pragma once
// What both paper planners keep while they search and how they turn it into a SolveResult:
// the best route by cost (the paper's rule) and, separately, the best feasible one.

#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "auvplan/planners/paper/route_evaluator.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan::paper {

class Incumbents {
 public:
  /// Offers an evaluated candidate; true when it lowers the best cost seen. Copies the
  /// route only on an improvement.
  bool offer(std::span<const NodeIndex> nodes, const CandidateScore& s);

  double best_cost() const noexcept { return best_cost_; }
  double best_feasible_cost() const noexcept { return best_feasible_cost_; }
  bool has_feasible() const noexcept { return !best_feasible_.empty(); }

  /// Fills route, best_cost_route, found_feasible and status; checks the feasible route
  /// with the independent validator (a disagreement is an InternalError: a planner bug).
  void fill(const Mission& mission, SolveResult& result) const;

 private:
  double best_cost_ = kInfinity;
  double best_feasible_cost_ = kInfinity;
  std::vector<NodeIndex> best_;
  std::vector<NodeIndex> best_feasible_;
};

/// The iteration loop both planners share: its budget (the StopCondition's iteration limit
/// when it sets one, else the planner's own default; a stall limit of 0 is off), the run
/// timer (set-up included), the convergence curve and the progress lines on stderr.
class RunLoop {
 public:
  /// Throws InputError when nothing would ever stop the run.
  RunLoop(const StopCondition& stop, std::int64_t own_iterations, std::int64_t own_stall,
          bool verbose, const char* planner);

  bool done() const;
  /// Closes an iteration: counts it, tracks the stall, appends the best cost to the
  /// convergence curve and prints progress (at most one line a second).
  void end_iteration(bool improved, const Incumbents& incumbents, SolveResult& result);
  /// Fills the result from the incumbents (see Incumbents::fill) with iterations and time.
  void finish(const Mission& mission, const Incumbents& incumbents, SolveResult& result) const;

 private:
  double seconds() const;

  std::chrono::steady_clock::time_point started_;
  const StopCondition& stop_;
  std::int64_t max_iterations_ = -1;  ///< -1: unbounded (time or stall must stop the run)
  std::int64_t stall_ = 0;
  bool verbose_;
  const char* planner_;
  std::int64_t iteration_ = 0;
  std::int64_t since_improvement_ = 0;
  double next_report_ = 1.0;
};

}  // namespace auvplan::paper
