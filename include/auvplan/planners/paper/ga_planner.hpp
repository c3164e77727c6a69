#pragma once
// The paper's genetic algorithm (section III, Fig. 2; section V.C): variable-length
// node-sequence chromosomes seeded by PriorityDecoder, roulette-wheel selection, uniform
// crossover and inversion / insertion / swap mutation with validation, elitism.

#include <cstdint>
#include <memory>
#include <string_view>

#include "auvplan/planners/params.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan {

/// GA parameters (`--param key=value`), declared in ga_param_table() (docs/parameters.md).
struct GaParams {
  std::int64_t population = 100;  ///< chromosomes per generation, [2, 100000]
  std::int64_t iterations = 250;  ///< generations when the StopCondition sets none; 0: none
  double crossover_rate = 0.9;    ///< probability a selected pair is recombined, [0, 1]
  double mix = 0.5;               ///< uniform crossover: per-gene swap probability, [0, 1]
  double inversion_rate = 0.2;    ///< probability an offspring gets an inversion, [0, 1]
  double insertion_rate = 0.2;    ///< ... an insertion (one gene moved), [0, 1]
  double swap_rate = 0.2;         ///< ... a swap of two genes, [0, 1]
  std::int64_t elite = 2;         ///< best chromosomes copied unchanged, [0, population - 1]
  std::int64_t stall = 100;       ///< stall generations (no better best cost), 0: off
  double immigrants = 0.3;        ///< share of each generation drawn fresh from the decoder, [0, 1]
  std::int64_t init_attempts = 20;  ///< decoder draws per initial chromosome to find a
                                    ///< structurally valid route, [1, 10000]
};

/// The GA's declared parameters (names, bounds, descriptions; defaults from GaParams{}).
const ParamTable<GaParams>& ga_param_table();
/// Parses `params` (unknown keys and out-of-range values are InputErrors).
GaParams parse_ga_params(const PlannerParams& params);
/// "ga" for the registry.
std::unique_ptr<Planner> make_ga_planner(const PlannerParams& params);

class GaPlanner final : public Planner {
 public:
  explicit GaPlanner(GaParams params) : params_(params) {}
  std::string_view name() const noexcept override { return "ga"; }
  SolveResult solve(const Mission& mission, const StopCondition& stop,
                    const SolveOptions& options) override;
  const GaParams& params() const noexcept { return params_; }

 private:
  GaParams params_;
};

}  // namespace auvplan
