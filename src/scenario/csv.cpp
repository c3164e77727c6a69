// CSV output of experiment runs and aggregates (RFC 4180 quoting).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "auvplan/scenario/experiments.hpp"

namespace auvplan {
namespace {

std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// Empty for NaN (an empty sample), so spreadsheets read it as missing.
std::string num(double v) { return std::isnan(v) ? std::string() : fmt::format("{}", v); }

}  // namespace

std::string runs_csv(const std::vector<RunRecord>& runs) {
  std::string out =
      "scenario,scenario_seed,planner,run,seed,status,seconds,iterations,cost,travel_time,"
      "distance,weight,tasks,violation,feasible,valid,best_cost_cost,best_cost_travel_time,"
      "best_cost_weight,best_cost_tasks,best_cost_violation,best_cost_feasible,route,"
      "best_cost_route,validation\n";
  for (const auto& r : runs) {
    const RouteMetrics& m = r.metrics;
    const RouteMetrics& b = r.best_cost;
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        field(r.scenario), r.scenario_seed, field(r.planner), r.run, r.seed, to_string(r.status),
        num(r.seconds), r.iterations, num(m.cost), num(m.travel_time), num(m.distance),
        num(m.weight), m.tasks, num(m.violation), m.feasible ? 1 : 0, r.valid ? 1 : 0, num(b.cost),
        num(b.travel_time), num(b.weight), b.tasks, num(b.violation), b.feasible ? 1 : 0,
        field(r.route), field(r.best_cost_route), field(r.validation));
  }
  return out;
}

std::string aggregates_csv(const std::vector<Aggregate>& aggregates) {
  std::string out = "scenario,planner,runs";
  const char* metrics[] = {"seconds",
                           "cost",
                           "travel_time",
                           "distance",
                           "weight",
                           "tasks",
                           "violation",
                           "best_cost_cost",
                           "best_cost_violation",
                           "best_cost_travel_time",
                           "best_cost_weight",
                           "gap_percent"};
  for (const char* m : metrics) {
    for (const char* stat : {"mean", "sd", "min", "median", "max"}) {
      out += fmt::format(",{}_{}", m, stat);
    }
  }
  out += ",feasible_rate,valid_rate,best_cost_feasible_rate,reference_optimal,reached_reference\n";
  for (const auto& a : aggregates) {
    out += fmt::format("{},{},{}", field(a.scenario), field(a.planner), a.runs);
    for (const Summary* s : {&a.seconds, &a.cost, &a.travel_time, &a.distance, &a.weight, &a.tasks,
                             &a.violation, &a.best_cost_cost, &a.best_cost_violation,
                             &a.best_cost_travel_time, &a.best_cost_weight, &a.gap}) {
      out += fmt::format(",{},{},{},{},{}", num(s->mean), num(s->sd), num(s->min), num(s->median),
                         num(s->max));
    }
    out += fmt::format(",{},{},{},{},{}\n", num(a.feasible_rate), num(a.valid_rate),
                       num(a.best_cost_feasible_rate), a.reference_optimal ? 1 : 0,
                       a.reached_reference);
  }
  return out;
}

std::string convergence_csv(const ConvergenceResult& result) {
  std::string out = "iteration";
  std::size_t longest = 0;
  for (const auto& r : result.runs) {
    out += ',';
    out += field(r.planner);
    longest = std::max(longest, r.convergence.size());
  }
  out += "\n";
  for (std::size_t i = 0; i < longest; ++i) {
    out += fmt::format("{}", i);
    for (const auto& r : result.runs) {
      out += ",";
      if (i < r.convergence.size()) out += num(r.convergence[i]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace auvplan
