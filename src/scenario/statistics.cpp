// Summaries and per-planner aggregation of experiment runs.

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "auvplan/scenario/experiments.hpp"

namespace auvplan {

Summary summarise(std::span<const double> values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  s.min = sorted.front();
  s.max = sorted.back();
  s.median = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  double sum = 0.0;
  for (double v : sorted) sum += v;
  s.mean = sum / static_cast<double>(n);
  double sq = 0.0;
  for (double v : sorted) sq += (v - s.mean) * (v - s.mean);
  s.sd = n > 1 ? std::sqrt(sq / static_cast<double>(n - 1)) : 0.0;
  return s;
}

std::vector<Aggregate> aggregate_runs(const std::vector<RunRecord>& runs) {
  // Reference weight per mission: the best feasible route any planner returned on it.
  using MissionKey = std::pair<std::string, std::uint64_t>;
  std::map<MissionKey, double> best_weight;
  std::map<MissionKey, bool> proven;
  for (const auto& r : runs) {
    const MissionKey key{r.scenario, r.scenario_seed};
    if (r.metrics.feasible && r.valid) {
      auto [it, inserted] = best_weight.try_emplace(key, r.metrics.weight);
      if (!inserted) it->second = std::max(it->second, r.metrics.weight);
    }
    if (r.status == SolveStatus::Optimal) proven[key] = true;
  }

  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, std::vector<const RunRecord*>> groups;
  for (const auto& r : runs) {
    auto key = std::make_pair(r.scenario, r.planner);
    auto& g = groups[key];
    if (g.empty()) order.push_back(key);
    g.push_back(&r);
  }

  std::vector<Aggregate> out;
  out.reserve(order.size());
  for (const auto& key : order) {
    const auto& g = groups[key];
    Aggregate a;
    a.scenario = key.first;
    a.planner = key.second;
    a.runs = g.size();
    std::vector<double> seconds, cost, travel, distance, weight, tasks, violation;
    std::vector<double> bc_cost, bc_violation, bc_travel, bc_weight, gap;
    std::size_t feasible = 0, valid = 0, bc_feasible = 0;
    a.reference_optimal = true;
    for (const RunRecord* r : g) {
      seconds.push_back(r->seconds);
      cost.push_back(r->metrics.cost);
      travel.push_back(r->metrics.travel_time);
      distance.push_back(r->metrics.distance);
      weight.push_back(r->metrics.weight);
      tasks.push_back(static_cast<double>(r->metrics.tasks));
      violation.push_back(r->metrics.violation);
      bc_cost.push_back(r->best_cost.cost);
      bc_violation.push_back(r->best_cost.violation);
      bc_travel.push_back(r->best_cost.travel_time);
      bc_weight.push_back(r->best_cost.weight);
      feasible += r->metrics.feasible ? 1 : 0;
      valid += r->valid ? 1 : 0;
      bc_feasible += r->best_cost.feasible ? 1 : 0;
      const MissionKey mk{r->scenario, r->scenario_seed};
      if (!proven.contains(mk)) a.reference_optimal = false;
      const auto ref = best_weight.find(mk);
      if (r->metrics.feasible && r->valid && ref != best_weight.end() && ref->second > 0.0) {
        gap.push_back(100.0 * (ref->second - r->metrics.weight) / ref->second);
        if (r->metrics.weight >= ref->second * (1.0 - 1e-9)) ++a.reached_reference;
      }
    }
    const auto n = static_cast<double>(g.size());
    a.seconds = summarise(seconds);
    a.cost = summarise(cost);
    a.travel_time = summarise(travel);
    a.distance = summarise(distance);
    a.weight = summarise(weight);
    a.tasks = summarise(tasks);
    a.violation = summarise(violation);
    a.feasible_rate = static_cast<double>(feasible) / n;
    a.valid_rate = static_cast<double>(valid) / n;
    a.best_cost_feasible_rate = static_cast<double>(bc_feasible) / n;
    a.best_cost_cost = summarise(bc_cost);
    a.best_cost_violation = summarise(bc_violation);
    a.best_cost_travel_time = summarise(bc_travel);
    a.best_cost_weight = summarise(bc_weight);
    a.gap = summarise(gap);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace auvplan
