#pragma once
// Factories of the built-in planners (one per family), used by the registry.

#include <memory>

#include "auvplan/planners/planner.hpp"

namespace auvplan {

std::unique_ptr<Planner> make_ga_planner(const PlannerParams& params);   // planners/paper
std::unique_ptr<Planner> make_pso_planner(const PlannerParams& params);  // planners/paper
/// The iterated local search alone (planners/search): the exact planner's warm start.
std::unique_ptr<Planner> make_auto_planner(const PlannerParams& params);
/// "auto": tour merging over that search (planners/merge), the registry's default.
std::unique_ptr<Planner> make_merging_planner(const PlannerParams& params);
std::unique_ptr<Planner> make_exact_planner(const PlannerParams& params);  // planners/exact

}  // namespace auvplan
