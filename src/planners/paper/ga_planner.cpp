#include "auvplan/planners/paper/ga_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "auvplan/model/rng.hpp"
#include "auvplan/planners/paper/ga_operators.hpp"
#include "auvplan/planners/paper/priority_decoder.hpp"
#include "auvplan/planners/paper/route_evaluator.hpp"
#include "auvplan/planners/params.hpp"
#include "planners/paper/incumbents.hpp"

namespace auvplan {

using paper::Chromosome;

const ParamTable<GaParams>& ga_param_table() {
  static const ParamTable<GaParams> table =
      ParamTable<GaParams>("ga")
          .integer("population", &GaParams::population, 2, 100000, "chromosomes a generation")
          .integer("iterations", &GaParams::iterations, 0, 1000000000,
                   "generations when the stop condition sets none (0: none)")
          .real("crossover_rate", &GaParams::crossover_rate, 0.0, 1.0,
                "probability that a selected pair is recombined")
          .real("mix", &GaParams::mix, 0.0, 1.0, "uniform crossover: a gene's swap probability")
          .real("inversion_rate", &GaParams::inversion_rate, 0.0, 1.0,
                "probability that an offspring gets an inversion")
          .real("insertion_rate", &GaParams::insertion_rate, 0.0, 1.0,
                "probability that an offspring gets an insertion (one gene moved)")
          .real("swap_rate", &GaParams::swap_rate, 0.0, 1.0,
                "probability that an offspring gets a swap of two genes")
          .integer("elite", &GaParams::elite, 0, 100000 - 1,
                   "best chromosomes copied unchanged (at most population - 1)")
          .integer("stall", &GaParams::stall, 0, 1000000000,
                   "generations without a better best cost that end the run (0: off)")
          .real("immigrants", &GaParams::immigrants, 0.0, 1.0,
                "share of each generation drawn fresh from the decoder")
          .integer("init_attempts", &GaParams::init_attempts, 1, 10000,
                   "decoder draws an initial chromosome may take to be structurally valid",
                   ParamLevel::Advanced)
          .check([](const GaParams& p) {
            if (p.elite > p.population - 1) {
              throw PlannerOptionError("ga", "elite",
                                       fmt::format("must be in [0, population - 1 = {}], got {}",
                                                   p.population - 1, p.elite));
            }
          });
  return table;
}

GaParams parse_ga_params(const PlannerParams& params) { return ga_param_table().parse(params); }

SolveResult GaPlanner::solve(const Mission& mission, const StopCondition& stop,
                             const SolveOptions& options) {
  paper::RunLoop loop(stop, params_.iterations, params_.stall, options.verbose, "ga");
  const std::size_t n = mission.size();
  const auto pop = static_cast<std::size_t>(params_.population);
  const auto elite = static_cast<std::size_t>(params_.elite);

  Rng rng(options.seed);
  PriorityDecoder decoder(mission);
  RouteEvaluator evaluator(mission, options.cost);
  paper::Incumbents incumbents;
  SolveResult result;
  result.planner = "ga";

  std::vector<Chromosome> current(pop);
  std::vector<Chromosome> next(pop);
  for (auto* generation : {&current, &next}) {
    for (auto& c : *generation) c.reserve(n + 1);
  }
  std::vector<double> cost(pop, kInfinity);
  std::vector<double> next_cost(pop, kInfinity);
  std::vector<double> priority(n);

  // Section V.C.1: chromosomes from the decoder with random priority vectors; a draw whose
  // repaired route breaks a structural criterion is redrawn (up to init_attempts times).
  for (std::size_t i = 0; i < pop; ++i) {
    for (std::int64_t attempt = 0; attempt < params_.init_attempts; ++attempt) {
      for (double& u : priority) u = rng.uniform(-100.0, 100.0);
      decoder.decode(priority, current[i]);
      const CandidateScore s = evaluator.score(current[i]);
      incumbents.offer(current[i], s);
      cost[i] = s.cost;
      if (s.structurally_valid()) break;
    }
  }
  if (options.warm_start) {
    const CandidateScore s = evaluator.score(options.warm_start->nodes);
    if (s.structurally_valid()) {
      current[0] = options.warm_start->nodes;
      cost[0] = s.cost;
      incumbents.offer(current[0], s);
    }
  }
  result.convergence.push_back(incumbents.best_cost());

  std::vector<double> wheel(pop);
  std::vector<std::size_t> order(pop);
  Chromosome child[2];
  Chromosome scratch;
  for (auto* c : {&child[0], &child[1], &scratch}) c->reserve(n + 1);
  // Roulette wheel (section V.C.2): slices proportional to fitness = 1 / cost.
  auto spin = [&] {
    const double r = rng.uniform() * wheel.back();
    const auto it = std::upper_bound(wheel.begin(), wheel.end(), r);
    return std::min<std::size_t>(static_cast<std::size_t>(it - wheel.begin()), pop - 1);
  };
  const std::size_t max_attempts = 20 * pop;
  const paper::MutationRates rates{params_.inversion_rate, params_.insertion_rate,
                                   params_.swap_rate};

  while (!loop.done()) {
    double total = 0.0;
    for (std::size_t i = 0; i < pop; ++i) {
      total += 1.0 / std::max(cost[i], 1e-12);
      wheel[i] = total;
    }
    // Elitism: the best chromosomes pass unchanged (ties broken by position: deterministic).
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(elite),
                      order.end(), [&](std::size_t a, std::size_t b) {
                        return cost[a] < cost[b] || (cost[a] == cost[b] && a < b);
                      });
    std::size_t filled = 0;
    for (; filled < elite; ++filled) {
      next[filled] = current[order[filled]];
      next_cost[filled] = cost[order[filled]];
    }

    const double best_before = incumbents.best_cost();
    // Immigrants: fresh decoder routes, new genetic material the operators cannot create.
    const std::size_t immigrants_end = std::min(
        pop, filled + static_cast<std::size_t>(params_.immigrants * static_cast<double>(pop)));
    for (std::size_t tries = 0; filled < immigrants_end && tries < max_attempts; ++tries) {
      for (double& u : priority) u = rng.uniform(-100.0, 100.0);
      decoder.decode(priority, next[filled]);
      const CandidateScore s = evaluator.score(next[filled]);
      if (!s.structurally_valid()) continue;
      incumbents.offer(next[filled], s);
      next_cost[filled] = s.cost;
      ++filled;
    }
    std::size_t attempts = 0;
    while (filled < pop && attempts < max_attempts) {
      child[0] = current[spin()];
      child[1] = current[spin()];
      if (rng.chance(params_.crossover_rate))
        paper::uniform_crossover(rng, params_.mix, child[0], child[1], scratch);
      for (Chromosome& c : child) {
        ++attempts;
        paper::mutate(rng, rates, c);
        // Validation (section V.C.3): offspring breaking a structural criterion are dropped;
        // lateness is left to the cost's penalty.
        const CandidateScore s = evaluator.score(c);
        if (!s.structurally_valid()) continue;
        incumbents.offer(c, s);
        if (filled < pop) {
          next[filled] = c;
          next_cost[filled] = s.cost;
          ++filled;
        }
      }
    }
    // Too many offspring dropped (a sparse graph): the rest of the generation is reproduced
    // from the roulette wheel unchanged, so the population size stays fixed.
    for (; filled < pop; ++filled) {
      const std::size_t k = spin();
      next[filled] = current[k];
      next_cost[filled] = cost[k];
    }
    std::swap(current, next);
    std::swap(cost, next_cost);

    loop.end_iteration(incumbents.best_cost() < best_before, incumbents, result);
  }
  loop.finish(mission, incumbents, result);
  return result;
}

std::unique_ptr<Planner> make_ga_planner(const PlannerParams& params) {
  return std::make_unique<GaPlanner>(parse_ga_params(params));
}

}  // namespace auvplan
