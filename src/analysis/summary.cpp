// Aggregates of benchmark runs: per instance (over seeds) and overall (over runs).

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "auvplan/analysis/bench.hpp"
#include "auvplan/analysis/stats.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

bool above(double value, double reference) {
  return value > reference + 1e-9 * std::max(1.0, std::abs(reference));
}

}  // namespace

InstanceSummary summarise_instance(const std::vector<RunRecord>& runs) {
  InstanceSummary s;
  if (runs.empty()) return s;
  s.instance = runs.front().instance;
  s.n = runs.front().n;
  s.reference = runs.front().reference;
  s.reference_status = runs.front().reference_status;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> values;
  std::vector<double> gaps;
  std::vector<double> seconds;
  std::vector<std::string> statuses;
  for (const RunRecord& r : runs) {
    if (r.instance != s.instance) {
      throw InternalError("summarise_instance: runs of " + s.instance + " and " + r.instance);
    }
    values.push_back(r.value);
    gaps.push_back(r.gap);
    seconds.push_back(r.seconds);
    if (r.feasible) ++s.feasible_runs;
    if (is_hit(r.gap)) ++s.hits;
    const std::string st = to_string(r.status);
    if (std::find(statuses.begin(), statuses.end(), st) == statuses.end()) statuses.push_back(st);
    if (!s.conflict.empty() || std::isnan(s.reference)) continue;
    if (r.feasible && s.reference_status == "optimal" && above(r.value, s.reference)) {
      s.conflict = fmt::format("seed {} found {} above the optimal reference {}", r.seed, r.value,
                               s.reference);
    } else if (r.status == SolveStatus::Optimal && r.feasible && above(s.reference, r.value)) {
      s.conflict = fmt::format("seed {} proved {} optimal, below the reference {}", r.seed, r.value,
                               s.reference);
    } else if (std::isfinite(r.bound) && above(s.reference, r.bound)) {
      s.conflict = fmt::format("seed {} bounds the weight by {:.4f}, below the reference {}",
                               r.seed, r.bound, s.reference);
    }
  }
  s.best_value = *std::max_element(values.begin(), values.end());
  s.mean_value = mean_of(values);
  s.best_gap = min_of(gaps);
  s.mean_gap = mean_of(gaps);
  s.max_gap = max_of(gaps);
  s.median_seconds = median_of(seconds);
  s.statuses = fmt::format("{}", fmt::join(statuses, "/"));
  return s;
}

OverallSummary summarise(const std::vector<RunRecord>& runs,
                         const std::vector<InstanceSummary>& instances) {
  OverallSummary o;
  o.instances = static_cast<int>(instances.size());
  o.runs = static_cast<int>(runs.size());
  std::vector<double> gaps;
  std::vector<double> seconds;
  for (const RunRecord& r : runs) {
    gaps.push_back(r.gap);
    seconds.push_back(r.seconds);
    if (!std::isnan(r.gap)) ++o.runs_with_reference;
    if (r.feasible) ++o.feasible_runs;
    if (is_hit(r.gap)) ++o.hits;
  }
  std::vector<double> best_gaps;
  for (const InstanceSummary& s : instances) {
    best_gaps.push_back(s.best_gap);
    if (is_hit(s.best_gap)) ++o.instances_hit;
    if (!s.conflict.empty()) ++o.conflicts;
  }
  o.mean_gap = mean_of(gaps);
  o.max_gap = max_of(gaps);
  o.mean_best_gap = mean_of(best_gaps);
  o.median_seconds = median_of(seconds);
  o.max_seconds = max_of(seconds);
  return o;
}

}  // namespace auvplan
