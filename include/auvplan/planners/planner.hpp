#pragma once
// The one interface every planner implements: solve(mission, stop, options) -> result.

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "auvplan/eval/cost.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"
#include "auvplan/planners/stop_condition.hpp"

namespace auvplan {

enum class SolveStatus {
  Optimal,     ///< proven optimal (exact planner)
  Feasible,    ///< a feasible route, optimality not proven
  Infeasible,  ///< proven: no route fits the time available
  NoFeasible,  ///< finished without seeing a feasible route (nothing proven)
  Timeout,     ///< stopped by its limit before finding a feasible route or a proof
};
const char* to_string(SolveStatus s) noexcept;

struct SolveOptions {
  std::uint64_t seed = 1;
  int threads = 1;
  CostParams cost;                  ///< for planners that optimise the paper's cost
  std::optional<Route> warm_start;  ///< a route to start from (re-planning, exact)
  bool verbose = false;             ///< progress lines on stderr
};

struct SolveResult {
  std::string planner;
  SolveStatus status = SolveStatus::NoFeasible;
  /// The best feasible route seen (highest weight; planners optimising the paper's cost:
  /// lowest cost among feasible). When none was feasible: the best-cost route, if any.
  Route route;
  bool found_feasible = false;
  /// The paper's rule: the lowest-cost route seen, feasible or not (GA/PSO; else = route).
  std::optional<Route> best_cost_route;
  /// Upper bound on the weight (exact planner), +infinity when unknown.
  double bound = std::numeric_limits<double>::infinity();
  std::vector<double> convergence;  ///< best cost (or -weight) per iteration
  std::int64_t iterations = 0;
  double seconds = 0.0;
};

/// Planner parameters as given by the user ("key=value"); each planner parses them into
/// its own typed struct with bounds and rejects unknown keys with an InputError.
using PlannerParams = std::map<std::string, std::string>;

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const noexcept = 0;
  virtual SolveResult solve(const Mission& mission, const StopCondition& stop,
                            const SolveOptions& options) = 0;
};

}  // namespace auvplan
