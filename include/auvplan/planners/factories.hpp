#pragma once
// Factories of the built-in planners (one per family), used by the registry.

#include <memory>

#include "auvplan/planners/planner.hpp"

namespace auvplan {

std::unique_ptr<Planner> make_ga_planner(const PlannerParams& params);     // planners/paper
std::unique_ptr<Planner> make_pso_planner(const PlannerParams& params);    // planners/paper
std::unique_ptr<Planner> make_auto_planner(const PlannerParams& params);   // planners/search
std::unique_ptr<Planner> make_exact_planner(const PlannerParams& params);  // planners/exact

}  // namespace auvplan
