#pragma once
// Planners by name: the one place the CLI, the service and the benchmarks create them.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "auvplan/planners/params.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan {

struct PlannerInfo {
  std::string name;
  std::string description;
};

/// Every registered planner, in a stable order.
std::vector<PlannerInfo> planner_catalogue();

/// The declared parameters of planner `name`, in declaration order; InputError for an
/// unknown name.
std::vector<ParamSpec> planner_params(std::string_view name);

/// Creates planner `name` with `params`; InputError for an unknown name or parameter.
std::unique_ptr<Planner> make_planner(std::string_view name, const PlannerParams& params = {});

}  // namespace auvplan
