// auvplan bench FOLDER: a planner over a folder of missions / benchmark instances, gaps to
// reference values, a table on stdout, progress on stderr, optionally one CSV row per run.

#include "auvplan/analysis/bench.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "auvplan/io/files.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

struct BenchArgs {
  BenchOptions options;
  PlannerFlags flags;
  std::string csv;
  bool quiet = false;
};

int run_bench(BenchArgs& a) {
  BenchOptions& o = a.options;
  o.planner = a.flags.planner;
  o.params = a.flags.planner_params();
  o.time_limit = a.flags.time_limit;
  o.cpu_time = a.flags.cpu_time;
  o.iterations = a.flags.iterations;
  o.first_seed = a.flags.seed;
  o.threads = a.flags.threads;
  o.cost = a.flags.cost;

  BenchProgress progress;
  if (!a.quiet) {
    progress = [](const RunRecord& r, std::size_t done, std::size_t total) {
      const std::string gap =
          std::isnan(r.gap) ? std::string("-") : fmt::format("{:.3f}%", 100.0 * r.gap);
      std::cerr << fmt::format("[{}/{}] {} seed {}: {} gap {} {:.3f} s {}{}\n", done, total,
                               r.instance, r.seed, r.value, gap, r.seconds, to_string(r.status),
                               r.feasible ? "" : " (no feasible route)");
    };
  }
  const BenchReport report = run_benchmark(o, progress);
  if (!a.csv.empty()) write_file_atomic(a.csv, runs_csv(report));
  std::cout << format_table(report);
  return report.overall.feasible_runs == report.overall.runs ? kOk : kNoFeasibleRoute;
}

const CommandRegistration registration{Command{
    "bench",
    "run a planner over a folder of missions / OPLib / Tsiligirides instances against "
    "reference values",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<BenchArgs>();
      BenchOptions& o = args->options;
      sub.add_option("folder", o.folder,
                     "folder searched recursively for .json missions, .oplib and .txt "
                     "(Tsiligirides) instances; or one instance file")
          ->required();
      sub.add_option("--reference,-r", o.reference_csvs,
                     "reference CSV (instance,n,reference,status or "
                     "instance,budget,optimum,literature_best; paths relative to the folder "
                     "or to the CSV); repeatable");
      sub.add_option("--seeds", o.seeds, "runs per instance (seeds --seed, --seed + 1, ...)")
          ->check(CLI::Range(1, 1000))
          ->capture_default_str();
      sub.add_option("--max-n", o.max_n, "skip instances with more waypoints (-1: no limit)")
          ->capture_default_str();
      sub.add_option("--filter", o.filter, "only instances whose path contains this text");
      sub.add_flag("--stop-at-reference", o.stop_at_reference,
                   "let a run stop once it reaches the reference value (time-to-target)");
      sub.add_option("--csv", args->csv, "write one CSV row per run here");
      sub.add_flag("--quiet,-q", args->quiet, "no progress lines on stderr");
      args->flags.time_limit = 0.1;
      args->flags.add_to(sub);
      add_cpu_time_flag(sub, args->flags.cpu_time);
      sub.get_option("--time-limit")
          ->description(
              "wall-clock limit per run in seconds (-1: the planner's own end, as in solve)")
          ->capture_default_str();
      return [args] { return run_bench(*args); };
    }}};

}  // namespace
}  // namespace auvplan::cli
