#pragma once
// What both paper planners keep while they search and how they turn it into a SolveResult:
// the best route by cost (the paper's rule) and, separately, the best feasible one.

#include <chrono>
#include <cstdint>
#include <span>
#include <string>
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

/// The iteration budget both planners share: the StopCondition's limit when it sets one,
/// else the planner's own default (0: none); a stall limit of 0 is off.
struct IterationBudget {
  std::int64_t max_iterations = -1;  ///< -1: unbounded (time or stall must stop the run)
  std::int64_t stall = 0;

  /// Throws InputError when nothing would ever stop the run.
  static IterationBudget make(const StopCondition& stop, std::int64_t own_iterations,
                              std::int64_t own_stall, const std::string& planner);

  bool done(const StopCondition& stop, std::int64_t iteration,
            std::int64_t since_improvement) const {
    if (max_iterations >= 0 && iteration >= max_iterations) return true;
    if (stall > 0 && since_improvement >= stall) return true;
    return stop.should_stop(iteration, since_improvement);
  }
};

/// Wall-clock seconds since construction (the planner's run time, set-up included).
class RunTimer {
 public:
  RunTimer() : started_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

 private:
  std::chrono::steady_clock::time_point started_;
};

/// Progress lines on stderr (SolveOptions::verbose), at most one a second.
class Progress {
 public:
  Progress(bool enabled, const char* planner) : enabled_(enabled), planner_(planner) {}
  void report(std::int64_t iteration, const Incumbents& incumbents, const RunTimer& timer);

 private:
  bool enabled_;
  const char* planner_;
  double next_ = 1.0;
};

}  // namespace auvplan::paper
