#include "auvplan/planners/planner.hpp"

namespace auvplan {

const char* to_string(SolveStatus s) noexcept {
  switch (s) {
    case SolveStatus::Optimal:
      return "optimal";
    case SolveStatus::Feasible:
      return "feasible";
    case SolveStatus::Infeasible:
      return "infeasible";
    case SolveStatus::NoFeasible:
      return "no-feasible-route";
    case SolveStatus::Timeout:
      return "timeout";
  }
  return "?";
}

}  // namespace auvplan
