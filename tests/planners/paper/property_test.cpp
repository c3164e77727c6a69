// Property: whatever the mission and the seed, a route GA or PSO calls feasible passes the
// independent validator, and every returned route starts and ends right.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <string>

#include "auvplan/eval/validator.hpp"
#include "auvplan/planners/registry.hpp"
#include "planners/paper/test_missions.hpp"

namespace auvplan {
namespace {

void check_planner(const std::string& name) {
  testing::RandomMissionOptions o;
  o.nodes = *rc::gen::inRange(2, 16);
  o.edges = *rc::gen::inRange(1, o.nodes * (o.nodes - 1) / 2 + 1);
  o.closed = *rc::gen::arbitrary<bool>();
  o.node_tasks = *rc::gen::arbitrary<bool>();
  o.transit_share = *rc::gen::element(0.0, 0.3);
  o.time_available = *rc::gen::element(2000.0, 8000.0, 25200.0);
  const auto mission_seed = *rc::gen::inRange<std::uint64_t>(1, 1000000);
  const Mission m(testing::random_spec(mission_seed, o));

  auto planner = make_planner(name, {{"iterations", "15"}});
  SolveOptions options;
  options.seed = *rc::gen::inRange<std::uint64_t>(0, 1000000);
  const SolveResult r = planner->solve(m, StopCondition{}, options);
  RC_ASSERT(r.route.nodes.size() >= 2U);
  RC_ASSERT(r.route.nodes.front() == m.start());
  RC_ASSERT(r.route.nodes.back() == m.destination());
  RC_ASSERT(r.best_cost_route.has_value());
  RC_ASSERT(r.convergence.size() == static_cast<std::size_t>(r.iterations) + 1);
  if (r.found_feasible) {
    RC_ASSERT(validate(m, r.route).ok());
    RC_ASSERT(r.status == SolveStatus::Feasible);
  } else {
    RC_ASSERT(r.status == SolveStatus::NoFeasible);
    RC_ASSERT(r.route == *r.best_cost_route);
  }
}

RC_GTEST_PROP(PaperPlannersProperty, GaRoutesPassTheValidator, ()) { check_planner("ga"); }
RC_GTEST_PROP(PaperPlannersProperty, PsoRoutesPassTheValidator, ()) { check_planner("pso"); }

}  // namespace
}  // namespace auvplan
