// auvplan experiment table2|fig7|montecarlo: the paper's experiments (section VI), as CSV and
// as a table beside the paper's numbers. The runs live in the library
// (auvplan/scenario/experiments.hpp); this file parses flags and prints.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "auvplan/io/files.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/scenario/experiments.hpp"
#include "auvplan/scenario/report.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

struct CommonArgs {
  std::uint64_t base_seed = 1;
  std::string planners;
  std::int64_t iterations = -1;
  double time_limit = 120.0;
  double auto_time_limit = 1.0;
  double exact_time_limit = 60.0;
  bool cpu_time = false;
  int threads = 1;
  int auto_threads = 1;
  std::string csv;
  std::string summary_csv;
  bool quiet = false;
};

struct ExperimentArgs {
  CommonArgs common;
  int seeds = 10;
  std::uint64_t scenario_seed = 1;
  bool vary_graph = false;
  std::string scenarios = "G1,G2";
  int runs = 100;
};

std::vector<std::string> split_list(const std::string& text, const char* option) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) throw InputError("", option, "empty name in list \"" + text + "\"");
    out.push_back(item);
  }
  if (out.empty()) throw InputError("", option, "expected a comma-separated list");
  return out;
}

std::string display(const std::string& planner) {
  if (planner == "ga") return "GA";
  if (planner == "pso") return "PSO";
  return planner;
}

std::vector<PlannerSetup> setups(const CommonArgs& a, const std::vector<PlannerSetup>& defaults) {
  std::vector<PlannerSetup> out;
  if (a.planners.empty()) {
    out = defaults;
  } else {
    for (const auto& name : split_list(a.planners, "--planners")) {
      PlannerSetup s{name, {}, a.time_limit};
      s.once_per_scenario = name == "exact";
      out.push_back(s);
    }
  }
  for (auto& s : out) {
    s.cpu_time = a.cpu_time;
    if (s.name == "auto") {
      s.time_limit = a.auto_time_limit;
      s.threads = a.auto_threads;
    } else if (s.name == "exact") {
      s.time_limit = a.exact_time_limit;
    } else {
      s.time_limit = a.time_limit;
      s.iterations = a.iterations;
    }
  }
  return out;
}

ProgressFn progress_printer(bool quiet) {
  if (quiet) return {};
  return [](std::size_t done, std::size_t total, const RunRecord& r) {
    std::cerr << fmt::format(
        "  [{:>4}/{}] {:<10} {:<5} run {:>3} seed {:<20} weight {:8.3f}  "
        "{:>7.0f} s  {:6.2f} s cpu  {}\n",
        done, total, r.scenario, display(r.planner), r.run, r.seed, r.metrics.weight,
        r.metrics.travel_time, r.seconds, r.metrics.feasible ? "feasible" : "INFEASIBLE");
  };
}

void write_outputs(const CommonArgs& a, const ExperimentResult& result) {
  if (!a.csv.empty()) write_file_atomic(a.csv, runs_csv(result.runs));
  if (!a.summary_csv.empty()) write_file_atomic(a.summary_csv, aggregates_csv(result.aggregates));
}

std::string unavailable_note_of(const std::vector<PlannerAvailability>& planners) {
  std::string out;
  for (const auto& p : planners) {
    if (!p.available)
      out += fmt::format("  {} skipped: not available in this build\n", display(p.name));
  }
  return out;
}

std::string unavailable_note(const ExperimentResult& result) {
  return unavailable_note_of(result.planners);
}

std::string rate(double r, std::size_t runs) {
  return fmt::format("{}/{}", static_cast<std::size_t>(std::lround(r * static_cast<double>(runs))),
                     runs);
}

std::string value(double v, const char* format) {
  return std::isnan(v) ? std::string("-") : fmt::format(fmt::runtime(format), v);
}

int table2_command(const ExperimentArgs& a) {
  Table2Config config;
  config.scenarios = split_list(a.scenarios, "--scenarios");
  config.scenario_seed = a.scenario_seed;
  config.vary_graph = a.vary_graph;
  config.planners = setups(a.common, default_table2_planners());
  config.seeds = a.seeds;
  config.base_seed = a.common.base_seed;
  config.threads = a.common.threads;
  const ExperimentResult result = run_table2(config, progress_printer(a.common.quiet));
  write_outputs(a.common, result);

  const std::uint64_t last_seed = a.common.base_seed + static_cast<std::uint64_t>(a.seeds) - 1;
  if (a.vary_graph) {
    std::cout << fmt::format(
        "Table II reproduction: medians over {} graphs per scenario (generator seeds {}..{}), "
        "each with\nplanner seed {}..{}; exact, if run, once per graph.\n",
        a.seeds, a.scenario_seed, a.scenario_seed + static_cast<std::uint64_t>(a.seeds) - 1,
        a.common.base_seed, last_seed);
  } else {
    std::cout << fmt::format(
        "Table II reproduction: medians over {} planner seeds ({}..{}), one fixed graph per "
        "scenario\n(generator seed {}); exact, if run, runs once per scenario.\n",
        a.seeds, a.common.base_seed, last_seed, a.scenario_seed);
  }
  for (const auto& sc : result.scenarios) {
    std::vector<const Aggregate*> columns;
    for (const auto& ag : result.aggregates) {
      if (ag.scenario == sc.name) columns.push_back(&ag);
    }
    std::vector<std::string> header{
        fmt::format("{}: {} waypoints, {} edges", sc.name, sc.waypoints, sc.edges)};
    for (const auto* c : columns) {
      header.push_back(display(c->planner));
      if (paper_table2_column(sc.name, c->planner) != nullptr) header.push_back("(paper)");
    }
    TextTable table(header);
    using Getter = std::function<std::string(const Aggregate&)>;
    using PaperGetter = std::function<std::string(const PaperTable2Column&)>;
    auto row = [&](const std::string& label, const Getter& get, const PaperGetter& paper) {
      std::vector<std::string> cells{label};
      for (const auto* c : columns) {
        cells.push_back(get(*c));
        if (const auto* p = paper_table2_column(sc.name, c->planner)) {
          cells.push_back(paper ? paper(*p) : std::string());
        }
      }
      table.add_row(std::move(cells));
    };
    // The planners' own seconds: CPU seconds of the calling thread with --cpu-time, else wall.
    row(
        a.common.cpu_time ? "CPU time (s)" : "time (s)",
        [](const Aggregate& g) { return value(g.seconds.median, "{:.3f}"); },
        [](const PaperTable2Column& p) { return fmt::format("{}", p.cpu_seconds); });
    row(
        "best cost", [](const Aggregate& g) { return value(g.cost.median, "{:.4f}"); },
        [](const PaperTable2Column& p) { return fmt::format("{}", p.best_cost); });
    row(
        "available time (s)",
        [&](const Aggregate&) { return fmt::format("{:.0f}", sc.time_available); },
        [](const PaperTable2Column& p) { return fmt::format("{:.0f}", p.time_available); });
    row(
        "travel time (s)", [](const Aggregate& g) { return value(g.travel_time.median, "{:.0f}"); },
        [](const PaperTable2Column& p) { return fmt::format("{:.0f}", p.travel_time); });
    row(
        "distance (m)", [](const Aggregate& g) { return value(g.distance.median, "{:.0f}"); },
        [](const PaperTable2Column& p) { return fmt::format("{:.0f}", p.distance); });
    row(
        "weight", [](const Aggregate& g) { return value(g.weight.median, "{:.2f}"); },
        [](const PaperTable2Column& p) { return fmt::format("{:.0f}", p.weight); });
    row(
        "tasks", [](const Aggregate& g) { return value(g.tasks.median, "{:.1f}"); },
        [](const PaperTable2Column& p) { return fmt::format("{}", p.tasks); });
    row(
        "violation", [](const Aggregate& g) { return value(g.violation.median, "{:.4f}"); },
        [](const PaperTable2Column& p) { return fmt::format("{}", p.violation); });
    row(
        "feasible", [](const Aggregate& g) { return rate(g.feasible_rate, g.runs); },
        [](const PaperTable2Column& p) { return std::string(p.feasibility); });
    row("paper's rule: feasible",
        [](const Aggregate& g) { return rate(g.best_cost_feasible_rate, g.runs); }, {});
    row("paper's rule: violation",
        [](const Aggregate& g) { return value(g.best_cost_violation.median, "{:.4f}"); }, {});
    row("gap to best weight (%)",
        [](const Aggregate& g) {
          return value(g.gap.median, "{:.2f}") + (g.reference_optimal ? "" : "*");
        },
        {});
    row("reached best weight",
        [](const Aggregate& g) { return fmt::format("{}/{}", g.reached_reference, g.runs); }, {});
    std::cout << "\n" << table.render("");
  }
  std::cout << "\n  weight = sum of priority/risk (eq. 5); cost = eq. 10 (lower is better).\n"
               "  paper's rule = the lowest-cost route seen, feasible or not (what the paper's "
               "planners return).\n"
               "  gap: below the best feasible weight any planner found on the graph (the proven "
               "optimum,\n  unless marked *). The paper's PSO distance on G2 (678532) is "
               "evidently a typo.\n";
  std::cout << unavailable_note(result);
  return kOk;
}

int montecarlo_command(const ExperimentArgs& a) {
  MonteCarloConfig config;
  config.runs = a.runs;
  config.base_seed = a.common.base_seed;
  config.planners = setups(a.common, config.planners);
  config.threads = a.common.threads;
  const ExperimentResult result = run_montecarlo(config, progress_printer(a.common.quiet));
  write_outputs(a.common, result);

  const ScenarioInfo& sc = result.scenarios.front();
  std::cout << fmt::format(
      "Fig. 8 Monte Carlo: {} runs, each a new random topology ({} waypoints, {} edges, Gaussian "
      "around the box centre),\n{:.0f} s available; topology seed of run k = stream(base seed "
      "{}, k), planner seed = {} + k.\n\n",
      a.runs, sc.waypoints, sc.edges, sc.time_available, a.common.base_seed, a.common.base_seed);
  TextTable table({"planner / metric", "mean", "sd", "min", "median", "max"});
  for (const auto& g : result.aggregates) {
    auto row = [&](const std::string& metric, const Summary& s, const char* f) {
      table.add_row({display(g.planner) + " " + metric, value(s.mean, f), value(s.sd, f),
                     value(s.min, f), value(s.median, f), value(s.max, f)});
    };
    row("travel time (s)", g.travel_time, "{:.0f}");
    row("weight", g.weight, "{:.2f}");
    row("tasks", g.tasks, "{:.1f}");
    row(a.common.cpu_time ? "CPU time (s)" : "time (s)", g.seconds, "{:.3f}");
    table.add_row({display(g.planner) + " feasible", rate(g.feasible_rate, g.runs)});
    table.add_row(
        {display(g.planner) + " feasible, paper's rule", rate(g.best_cost_feasible_rate, g.runs)});
    if (result.aggregates.size() > 1) row("gap to best weight (%)", g.gap, "{:.2f}");
    table.add_rule();
  }
  std::cout << table.render("")
            << "  gap: below the best weight any of these planners found on the same topology.\n"
            << unavailable_note(result);
  return kOk;
}

struct Fig7Args {
  std::string scenario = "G2";
  std::uint64_t scenario_seed = 1;
  std::uint64_t seed = 1;
  std::int64_t iterations = 250;
  std::string csv;
};

int fig7_command(const Fig7Args& a) {
  ConvergenceConfig config;
  config.scenario = a.scenario;
  config.scenario_seed = a.scenario_seed;
  config.seed = a.seed;
  for (auto& p : config.planners) p.iterations = a.iterations;
  const ConvergenceResult result = run_convergence(config);
  if (!a.csv.empty()) write_file_atomic(a.csv, convergence_csv(result));

  std::cout << fmt::format(
      "Fig. 7: best cost per iteration on {} ({} waypoints, {} edges), planner seed {}, up to {} "
      "iterations\n\n",
      result.scenario.name, result.scenario.waypoints, result.scenario.edges, a.seed, a.iterations);
  std::vector<std::string> header{"iteration"};
  for (const auto& r : result.runs) header.push_back(display(r.planner));
  TextTable table(header);
  std::size_t longest = 0;
  for (const auto& r : result.runs) longest = std::max(longest, r.convergence.size());
  for (std::size_t it : {0, 1, 2, 5, 10, 20, 50, 100, 150, 200, 250, 500, 1000}) {
    if (it >= longest) continue;
    std::vector<std::string> cells{fmt::format("{}", it)};
    for (const auto& r : result.runs) {
      cells.push_back(it < r.convergence.size() ? fmt::format("{:.5f}", r.convergence[it])
                                                : std::string("(stopped)"));
    }
    table.add_row(std::move(cells));
  }
  table.add_rule();
  std::vector<std::string> last{"final"};
  std::vector<std::string> its{"iterations run"};
  std::vector<std::string> weight{"weight / tasks"};
  for (const auto& r : result.runs) {
    last.push_back(r.convergence.empty() ? "-" : fmt::format("{:.5f}", r.convergence.back()));
    its.push_back(fmt::format("{}", r.iterations));
    weight.push_back(fmt::format("{:.2f} / {}", r.metrics.weight, r.metrics.tasks));
  }
  table.add_row(last);
  table.add_row(its);
  table.add_row(weight);
  std::cout << table.render("") << unavailable_note_of(result.planners);
  return kOk;
}

void add_common(CLI::App& app, CommonArgs& a, const std::string& default_planners) {
  app.add_option("--base-seed", a.base_seed, "base seed; run k uses one derived from it and k")
      ->check(seed_value())
      ->capture_default_str();
  app.add_option(
      "--planners", a.planners,
      "comma-separated planners (default " + default_planners + "; unavailable ones are skipped)");
  app.add_option("--iterations", a.iterations,
                 "GA/PSO generation limit (-1: the planner's own termination rule)")
      ->capture_default_str();
  app.add_option("--time-limit", a.time_limit, "GA/PSO wall-clock cap per run, seconds")
      ->check(seconds_or_none())
      ->capture_default_str();
  app.add_option("--auto-time-limit", a.auto_time_limit, "auto planner time per run, seconds")
      ->check(seconds_or_none())
      ->capture_default_str();
  app.add_option("--exact-time-limit", a.exact_time_limit, "exact planner time limit, seconds")
      ->check(seconds_or_none())
      ->capture_default_str();
  add_cpu_time_flag(app, a.cpu_time);
  app.add_option("--threads", a.threads,
                 "independent runs in parallel (results do not depend on it; CPU times do)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--auto-threads", a.auto_threads,
                 "threads of each auto run (--threads runs several runs at once: use one of the "
                 "two, or the runs compete for the cores)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--csv", a.csv, "write one CSV line per run here");
  app.add_option("--summary-csv", a.summary_csv, "write the per-planner summary as CSV here");
  app.add_flag("--quiet,-q", a.quiet, "no progress lines on stderr");
}

const CommandRegistration registration{Command{
    "experiment", "reproduce the paper's experiments: table2 (Table II), fig7, montecarlo (Fig. 8)",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<ExperimentArgs>();
      sub.require_subcommand(1);
      CLI::App* t2 = sub.add_subcommand(
          "table2", "Table II: G1 and G2, PSO and GA (+ auto, exact), several seeds, medians");
      add_common(*t2, a->common, "pso,ga,auto,exact");
      t2->add_option("--seeds", a->seeds, "planner seeds per scenario and planner")
          ->check(CLI::Range(1, 100000))
          ->capture_default_str();
      t2->add_option("--scenarios", a->scenarios, "comma-separated presets")->capture_default_str();
      t2->add_option("--scenario-seed", a->scenario_seed, "generator seed of the G1/G2 graphs")
          ->check(seed_value())
          ->capture_default_str();
      t2->add_flag("--vary-graph", a->vary_graph,
                   "a new graph per seed index k (generator seed scenario-seed + k) instead of "
                   "one fixed graph");
      CLI::App* mc = sub.add_subcommand(
          "montecarlo", "Fig. 8: a new random 20-waypoint topology per run, GA and PSO");
      add_common(*mc, a->common, "pso,ga");
      mc->add_option("--runs", a->runs, "Monte Carlo runs")
          ->check(CLI::Range(1, 100000))
          ->capture_default_str();
      auto f7args = std::make_shared<Fig7Args>();
      CLI::App* f7 = sub.add_subcommand(
          "fig7", "Fig. 7: best cost per iteration of PSO and GA on one graph (CSV for a plot)");
      f7->add_option("--scenario", f7args->scenario, "preset (the paper's figure: 100 nodes)")
          ->check(CLI::IsMember(scenario_preset_names()))
          ->capture_default_str();
      f7->add_option("--scenario-seed", f7args->scenario_seed, "generator seed of the graph")
          ->check(seed_value())
          ->capture_default_str();
      f7->add_option("--seed", f7args->seed, "planner seed (the same for both)")
          ->check(seed_value())
          ->capture_default_str();
      f7->add_option("--iterations", f7args->iterations, "iterations / generations")
          ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000}))
          ->capture_default_str();
      f7->add_option("--csv", f7args->csv, "write iteration,PSO,GA best costs here");
      return [a, t2, mc, f7, f7args]() -> int {
        if (t2->parsed()) return table2_command(*a);
        if (mc->parsed()) return montecarlo_command(*a);
        if (f7->parsed()) return fig7_command(*f7args);
        return kBadInput;
      };
    }}};

}  // namespace
}  // namespace auvplan::cli
