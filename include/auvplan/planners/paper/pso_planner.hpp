#pragma once
// The paper's particle swarm optimisation (section IV, eq. 8-9; section V.B, Fig. 6):
// particles are priority vectors decoded into routes by PriorityDecoder.

#include <cstdint>
#include <memory>
#include <string_view>

#include "auvplan/planners/params.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan {

/// PSO parameters (`--param key=value`), declared in pso_param_table() (docs/parameters.md).
struct PsoParams {
  std::int64_t particles = 100;   ///< swarm size, [2, 100000]
  std::int64_t iterations = 250;  ///< when the StopCondition sets none; 0: none, [0, 1e9]
  double w = 0.7298;              ///< inertia weight omega of eq. 8, [0, 2]
  double w_damp = 1.0;            ///< omega *= w_damp after each iteration, [0.5, 1]
  double c1 = 1.49618;            ///< cognitive acceleration of eq. 8, [0, 4]
  double c2 = 1.49618;            ///< social acceleration of eq. 8, [0, 4]
  double position_bound = 100.0;  ///< positions clamped to [-b, b] (paper: 100), (0, 1e6]
  double init_velocity = 20.0;    ///< initial velocities in [-v, v] (paper: 20), [0, 1e6]
  double max_velocity = 0.0;      ///< |velocity| clamp per dimension, 0: none, [0, 1e6]
  std::int64_t stall = 0;         ///< stop after this many iterations without a better
                                  ///< G_best, 0: off, [0, 1e9]
};

/// The PSO's declared parameters (names, bounds, descriptions; defaults from PsoParams{}).
const ParamTable<PsoParams>& pso_param_table();
/// Parses `params` (unknown keys and out-of-range values are InputErrors).
PsoParams parse_pso_params(const PlannerParams& params);
/// "pso" for the registry.
std::unique_ptr<Planner> make_pso_planner(const PlannerParams& params);

class PsoPlanner final : public Planner {
 public:
  explicit PsoPlanner(PsoParams params) : params_(params) {}
  std::string_view name() const noexcept override { return "pso"; }
  SolveResult solve(const Mission& mission, const StopCondition& stop,
                    const SolveOptions& options) override;
  const PsoParams& params() const noexcept { return params_; }

 private:
  PsoParams params_;
};

}  // namespace auvplan
