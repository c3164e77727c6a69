// The bench report as a terminal table and as CSV.

#include <fmt/format.h>

#include <cmath>

#include "auvplan/analysis/bench.hpp"

namespace auvplan {
namespace {

// Scores are integers in every shared data set; missions' weights are not.
std::string value_text(double v) {
  if (std::isnan(v)) return "-";
  if (std::abs(v - std::round(v)) < 1e-9) return fmt::format("{:.0f}", v);
  return fmt::format("{:.3f}", v);
}

std::string percent(double gap) {
  return std::isnan(gap) ? "-" : fmt::format("{:.3f}", 100.0 * gap);
}

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string format_table(const BenchReport& report) {
  std::size_t width = 8;
  for (const auto& s : report.instances) width = std::max(width, s.instance.size());
  std::string out = fmt::format(
      "{:<{}} {:>5} {:>9} {:<10} {:>9} {:>10} {:>8} {:>8} {:>5} {:>8}  {}\n", "instance", width,
      "n", "reference", "ref", "best", "mean", "gap%", "maxgap%", "hits", "time s", "status");
  for (const auto& s : report.instances) {
    out += fmt::format(
        "{:<{}} {:>5} {:>9} {:<10} {:>9} {:>10} {:>8} {:>8} {:>5} {:>8.3f}  {}\n", s.instance,
        width, s.n, value_text(s.reference), s.reference_status.empty() ? "-" : s.reference_status,
        value_text(s.best_value), value_text(s.mean_value), percent(s.mean_gap), percent(s.max_gap),
        fmt::format("{}/{}", s.hits, s.runs), s.median_seconds, s.statuses);
  }
  const OverallSummary& o = report.overall;
  const std::string limit =
      report.time_limit >= 0.0 ? fmt::format("{} s", report.time_limit) : std::string("none");
  out += fmt::format("\noverall: planner {}, time limit {}, {} seed{}, {} thread{}\n",
                     report.planner, limit, report.seeds, report.seeds == 1 ? "" : "s",
                     report.threads, report.threads == 1 ? "" : "s");
  out += fmt::format("  instances {}, runs {} ({} with a reference, {} feasible)\n", o.instances,
                     o.runs, o.runs_with_reference, o.feasible_runs);
  out += fmt::format("  gap      mean {}%, max {}%, mean of best-of-{} {}%\n", percent(o.mean_gap),
                     percent(o.max_gap), report.seeds, percent(o.mean_best_gap));
  out += fmt::format("  hits     {}/{} runs, {}/{} instances (best of {})\n", o.hits,
                     o.runs_with_reference, o.instances_hit, o.instances, report.seeds);
  out += fmt::format("  time     median {} s, max {} s\n",
                     std::isnan(o.median_seconds) ? "-" : fmt::format("{:.3f}", o.median_seconds),
                     std::isnan(o.max_seconds) ? "-" : fmt::format("{:.3f}", o.max_seconds));
  if (o.conflicts > 0) {
    out += fmt::format("  CONFLICTS with the reference on {} instance{}:\n", o.conflicts,
                       o.conflicts == 1 ? "" : "s");
    for (const auto& s : report.instances) {
      if (!s.conflict.empty()) out += fmt::format("    {}: {}\n", s.instance, s.conflict);
    }
  }
  return out;
}

std::string runs_csv(const BenchReport& report) {
  std::string out =
      "instance,n,seed,planner,value,reference,reference_status,gap,seconds,status,feasible,"
      "bound,iterations\n";
  for (const auto& r : report.runs) {
    out += fmt::format("{},{},{},{},{},{},{},{},{:.6f},{},{},{},{}\n", csv_field(r.instance), r.n,
                       r.seed, csv_field(report.planner), csv_number(r.value),
                       csv_number(r.reference), csv_field(r.reference_status), csv_number(r.gap),
                       r.seconds, to_string(r.status), r.feasible ? "yes" : "no",
                       csv_number(r.bound), r.iterations);
  }
  return out;
}

}  // namespace auvplan
