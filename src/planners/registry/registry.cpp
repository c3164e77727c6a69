#include "auvplan/planners/registry.hpp"

#include <functional>

#include "auvplan/model/errors.hpp"
#include "auvplan/planners/exact/exact_planner.hpp"
#include "auvplan/planners/merge/tour_merging_planner.hpp"
#include "auvplan/planners/paper/ga_planner.hpp"
#include "auvplan/planners/paper/pso_planner.hpp"
#include "auvplan/planners/search/iterated_local_search.hpp"

namespace auvplan {
namespace {

struct Entry {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<Planner>(const PlannerParams&)> make;
  std::function<std::vector<ParamSpec>()> params;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      {"auto",
       "tour merging over the iterated local search (default): near-optimal in milliseconds",
       make_tour_merging_planner, [] { return merge::tour_merging_param_table().specs(); }},
      {"exact", "branch-and-cut on COIN-OR CBC/CLP: proves the optimum or reports a gap",
       make_exact_planner, [] { return exact_param_table().specs(); }},
      {"ils", "the iterated local search alone (no tour merging)", make_iterated_local_search,
       [] { return search::ils_param_table().specs(); }},
      {"ga", "the paper's genetic algorithm (section V.C)", make_ga_planner,
       [] { return ga_param_table().specs(); }},
      {"pso", "the paper's particle swarm optimisation (section V.B)", make_pso_planner,
       [] { return pso_param_table().specs(); }},
  };
  return all;
}

const Entry& entry(std::string_view name) {
  for (const auto& e : entries()) {
    if (e.name == name) return e;
  }
  std::string known;
  for (const auto& e : entries()) known += (known.empty() ? "" : ", ") + e.name;
  throw PlannerOptionError(
      std::string(name), "",
      "unknown planner \"" + std::string(name) + "\"; expected one of: " + known);
}

}  // namespace

std::vector<PlannerInfo> planner_catalogue() {
  std::vector<PlannerInfo> out;
  for (const auto& e : entries()) out.push_back({e.name, e.description});
  return out;
}

std::vector<ParamSpec> planner_params(std::string_view name) { return entry(name).params(); }

std::unique_ptr<Planner> make_planner(std::string_view name, const PlannerParams& params) {
  return entry(name).make(params);
}

}  // namespace auvplan
