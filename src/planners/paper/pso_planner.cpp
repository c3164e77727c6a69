#include "auvplan/planners/paper/pso_planner.hpp"

#include <algorithm>
#include <vector>

#include "auvplan/model/rng.hpp"
#include "auvplan/planners/paper/priority_decoder.hpp"
#include "auvplan/planners/paper/route_evaluator.hpp"
#include "auvplan/planners/params.hpp"
#include "planners/paper/incumbents.hpp"

namespace auvplan {

const ParamTable<PsoParams>& pso_param_table() {
  static const ParamTable<PsoParams> table =
      ParamTable<PsoParams>("pso")
          .integer("particles", &PsoParams::particles, 2, 100000, "swarm size")
          .integer("iterations", &PsoParams::iterations, 0, 1000000000,
                   "iterations when the stop condition sets none (0: none)")
          .real("w", &PsoParams::w, 0.0, 2.0, "inertia weight omega of eq. 8")
          .real("w_damp", &PsoParams::w_damp, 0.5, 1.0,
                "omega is multiplied by this each iteration")
          .real("c1", &PsoParams::c1, 0.0, 4.0, "cognitive acceleration of eq. 8")
          .real("c2", &PsoParams::c2, 0.0, 4.0, "social acceleration of eq. 8")
          .real("position_bound", &PsoParams::position_bound, 1e-9, 1e6,
                "positions clamped to [-b, b] (the paper: 100)", ParamLevel::Advanced)
          .real("init_velocity", &PsoParams::init_velocity, 0.0, 1e6,
                "initial velocities drawn in [-v, v] (the paper: 20)", ParamLevel::Advanced)
          .real("max_velocity", &PsoParams::max_velocity, 0.0, 1e6,
                "a velocity's clamp per dimension (0: none)", ParamLevel::Advanced)
          .integer("stall", &PsoParams::stall, 0, 1000000000,
                   "iterations without a better global best that end the run (0: off)");
  return table;
}

PsoParams parse_pso_params(const PlannerParams& params) { return pso_param_table().parse(params); }

SolveResult PsoPlanner::solve(const Mission& mission, const StopCondition& stop,
                              const SolveOptions& options) {
  paper::RunLoop loop(stop, params_.iterations, params_.stall, options.verbose, "pso");
  const std::size_t n = mission.size();
  const auto count = static_cast<std::size_t>(params_.particles);
  const double bound = params_.position_bound;
  const double vmax = params_.max_velocity;

  Rng rng(options.seed);
  PriorityDecoder decoder(mission);
  RouteEvaluator evaluator(mission, options.cost);
  paper::Incumbents incumbents;
  SolveResult result;
  result.planner = "pso";

  // Particle k's position, velocity and P_best occupy rows k of these flat arrays.
  std::vector<double> position(count * n);
  std::vector<double> velocity(count * n);
  std::vector<double> pbest(count * n);
  std::vector<double> pbest_cost(count, kInfinity);
  std::vector<double> gbest(n);
  double gbest_cost = kInfinity;
  std::vector<NodeIndex> route;
  route.reserve(n + 1);

  auto row = [n](std::vector<double>& v, std::size_t k) {
    return std::span<double>(v.data() + k * n, n);
  };
  // Decodes, scores and offers particle k; updates its P_best and G_best (asynchronously:
  // a better G_best is visible to the particles moved after it in the same iteration).
  auto assess = [&](std::size_t k) {
    const std::span<double> x = row(position, k);
    decoder.decode(x, route);
    const CandidateScore s = evaluator.score(route);
    const bool improved = incumbents.offer(route, s);
    if (s.cost < pbest_cost[k]) {
      pbest_cost[k] = s.cost;
      std::copy(x.begin(), x.end(), row(pbest, k).begin());
    }
    if (s.cost < gbest_cost) {
      gbest_cost = s.cost;
      std::copy(x.begin(), x.end(), gbest.begin());
    }
    return improved;
  };

  // Fig. 6, initialisation: random priority arrays and velocities in [-20, 20].
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t d = 0; d < n; ++d) {
      position[k * n + d] = rng.uniform(-bound, bound);
      velocity[k * n + d] = rng.uniform(-params_.init_velocity, params_.init_velocity);
    }
  }
  if (options.warm_start) {
    const std::vector<double> u = priorities_for_route(mission, *options.warm_start);
    for (std::size_t d = 0; d < n; ++d) position[d] = std::clamp(u[d], -bound, bound);
  }
  for (std::size_t k = 0; k < count; ++k) assess(k);
  result.convergence.push_back(incumbents.best_cost());

  double w = params_.w;
  while (!loop.done()) {
    bool improved = false;
    for (std::size_t k = 0; k < count; ++k) {
      double* x = position.data() + k * n;
      double* v = velocity.data() + k * n;
      const double* p = pbest.data() + k * n;
      for (std::size_t d = 0; d < n; ++d) {
        // eq. 8 with r1, r2 drawn per dimension, then eq. 9 and the clamps.
        const double r1 = rng.uniform();
        const double r2 = rng.uniform();
        double vd =
            w * v[d] + params_.c1 * r1 * (p[d] - x[d]) + params_.c2 * r2 * (gbest[d] - x[d]);
        if (vmax > 0.0) vd = std::clamp(vd, -vmax, vmax);
        double xd = x[d] + vd;
        if (xd > bound || xd < -bound) {
          // Reflecting wall. An absorbing wall parks many dimensions at exactly +-100; the
          // decoder then breaks the ties by index and the swarm collapses onto ascending
          // routes (seen on the demo mission). Reflection keeps the values distinct, as the
          // paper's "no repeated" priority vectors are.
          const double edge = xd > bound ? bound : -bound;
          xd = std::clamp(2.0 * edge - xd, -bound, bound);
          vd = -0.5 * vd;
        }
        v[d] = vd;
        x[d] = xd;
      }
      improved = assess(k) || improved;
    }
    w *= params_.w_damp;
    loop.end_iteration(improved, incumbents, result);
  }
  loop.finish(mission, incumbents, result);
  return result;
}

std::unique_ptr<Planner> make_pso_planner(const PlannerParams& params) {
  return std::make_unique<PsoPlanner>(parse_pso_params(params));
}

}  // namespace auvplan
