#pragma once
// The default planner, "auto": an iterated local search (ILS) over routes with native edge
// and waypoint profits. One search per thread, each with its own random stream; the best
// route wins, ties going to the lowest thread index. See docs/planner-auto.md.

#include <cstdint>

#include "auvplan/planners/planner.hpp"
#include "auvplan/planners/search/local_search.hpp"

namespace auvplan::search {

/// The planner's parameters (--param key=value), with their defaults and bounds.
struct AutoParams {
  int neighbours = 0;        ///< "neighbours": candidate list length, 0 = automatic
  LocalSearchParams search;  ///< "or_opt" [0, 8] = 3, "perturb" (0, 1] = 0.3
  double noise = 0.2;        ///< "noise": randomisation of the ratio insertion after a perturbation
  double accept = 0.002;     ///< "accept": keep a worse route within this share of the current
  std::int64_t restart = 150;  ///< "restart": back to the best after this many idle iterations
  std::int64_t stall = 4000;   ///< "stall": idle iterations per thread that end a default run
  double default_time = 1.0;   ///< "default_time": seconds cap of a run given no limit

  static AutoParams parse(const PlannerParams& params);
};

class AutoPlanner final : public Planner {
 public:
  explicit AutoPlanner(AutoParams params) : params_(params) {}
  std::string_view name() const noexcept override { return "auto"; }
  SolveResult solve(const Mission& mission, const StopCondition& stop,
                    const SolveOptions& options) override;

 private:
  AutoParams params_;
};

}  // namespace auvplan::search
