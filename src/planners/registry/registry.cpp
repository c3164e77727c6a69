#include "auvplan/planners/registry.hpp"

#include <functional>

#include "auvplan/model/errors.hpp"
#include "auvplan/planners/factories.hpp"

namespace auvplan {
namespace {

struct Entry {
  PlannerInfo info;
  std::function<std::unique_ptr<Planner>(const PlannerParams&)> make;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      {{"auto", "anytime local search with tour merging (default): near-optimal in milliseconds"},
       make_merging_planner},
      {{"exact", "branch-and-cut on COIN-OR CBC: proves the optimum or reports a gap"},
       make_exact_planner},
      {{"ga", "the paper's genetic algorithm (section V.C)"}, make_ga_planner},
      {{"pso", "the paper's particle swarm optimisation (section V.B)"}, make_pso_planner},
  };
  return all;
}

}  // namespace

std::vector<PlannerInfo> planner_catalogue() {
  std::vector<PlannerInfo> out;
  for (const auto& e : entries()) out.push_back(e.info);
  return out;
}

std::unique_ptr<Planner> make_planner(std::string_view name, const PlannerParams& params) {
  for (const auto& e : entries()) {
    if (e.info.name == name) return e.make(params);
  }
  std::string known;
  for (const auto& e : entries()) known += (known.empty() ? "" : ", ") + e.info.name;
  throw PlannerOptionError(
      std::string(name), "",
      "unknown planner \"" + std::string(name) + "\"; expected one of: " + known);
}

}  // namespace auvplan
