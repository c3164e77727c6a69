// Every available planner, on random small missions and several seeds: whenever it says it
// found a feasible route, the independent validator agrees and the weights match.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "auvplan/eval/metrics.hpp"
#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/planners/registry.hpp"
#include "property/random_missions.hpp"

namespace auvplan {
namespace {

using testing::random_mission_spec;

// Planners still being written answer make_planner with "not available in this build".
std::unique_ptr<Planner> try_make(const std::string& name) {
  try {
    return make_planner(name);
  } catch (const InputError&) {
    return nullptr;
  }
}

RC_GTEST_PROP(PlannerProperties, FeasibleMeansValidated, (std::uint64_t mission_seed)) {
  const Mission m(random_mission_spec(mission_seed));
  bool any_feasible = false;
  bool proven_infeasible = false;
  for (const auto& info : planner_catalogue()) {
    for (std::uint64_t seed : {1ULL, 7ULL}) {
      auto planner = try_make(info.name);
      if (!planner) continue;
      StopCondition stop;
      stop.with_time_limit(0.05).with_max_iterations(40);
      SolveOptions options;
      options.seed = seed;
      const SolveResult result = planner->solve(m, stop, options);
      RC_TAG(info.name, result.found_feasible ? "feasible" : "none");
      proven_infeasible = proven_infeasible || result.status == SolveStatus::Infeasible;
      if (!result.found_feasible) continue;
      any_feasible = true;
      const ValidationReport v = validate(m, result.route);
      RC_ASSERT(v.ok());
      const RouteMetrics x = evaluate(m, result.route);
      RC_ASSERT(x.feasible);
      RC_ASSERT(std::abs(x.weight - v.weight) <= 1e-9 * (1.0 + v.weight));
      RC_ASSERT(std::abs(x.travel_time - v.travel_time) <= 1e-6 * (1.0 + v.travel_time));
      if (result.status == SolveStatus::Optimal) RC_ASSERT(x.weight <= result.bound + 1e-6);
    }
  }
  // A proof of infeasibility and a validated route cannot both exist.
  RC_ASSERT(!(any_feasible && proven_infeasible));
}

TEST(PlannerProperties, CatalogueIsNotEmpty) { EXPECT_FALSE(planner_catalogue().empty()); }

}  // namespace
}  // namespace auvplan
