// auvplan demo: every planner on the embedded G1-like mission, compared like the paper's
// Tables I and II. Needs no file; this is what a fresh checkout runs first.

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "auvplan/io/files.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/planners/registry.hpp"
#include "auvplan/scenario/experiments.hpp"
#include "auvplan/scenario/generator.hpp"
#include "auvplan/scenario/report.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

struct DemoArgs {
  std::uint64_t seed = 1;
  double time_limit = -1.0;
  std::string save_mission;
};

// Per-planner wall-clock caps: the whole demo stays under half a minute on two cores.
// GA and PSO normally stop earlier, by their own generation / stall rule.
double default_time_limit(const std::string& planner) {
  if (planner == "auto") return 1.0;
  if (planner == "exact") return 15.0;
  return 6.0;
}

std::string upper(std::string s) {
  if (s == "ga" || s == "pso") {
    for (char& c : s) c = static_cast<char>(c - 'a' + 'A');
  }
  return s;
}

std::string bracketed(const std::string& ids) {
  std::string out = "[";
  for (char c : ids) out += c == ' ' ? std::string(", ") : std::string(1, c);
  return out + "]";
}

std::string feasibility(const RouteMetrics& m) {
  if (m.feasible) return "yes";
  return m.violation > 0.0 ? "late" : "no";
}

int run_demo(const DemoArgs& a) {
  const ScenarioSpec scenario = demo_scenario();
  MissionSpec spec = generate_scenario(scenario);
  spec.source = "<embedded demo mission>";
  if (!a.save_mission.empty()) {
    write_file_atomic(a.save_mission, mission_spec_to_json(spec).dump(1) + "\n");
  }
  const Mission mission(std::move(spec));

  std::cout << fmt::format(
      "auvplan demo: route and task planning for an AUV (MahmoudZadeh et al., section VI)\n\n"
      "mission {}: {} waypoints, {} edges with a task each, start {} -> destination {},\n"
      "{:.0f} s ({:.1f} h) available, vehicle speed {} m/s, generator seed {}\n\n",
      mission.name(), mission.size(), mission.edges().size(), mission.waypoint(mission.start()).id,
      mission.waypoint(mission.destination()).id, mission.time_available(),
      mission.time_available() / 3600.0, mission.speed(), scenario.seed);

  std::vector<PlannerSetup> setups;
  for (const auto& info : planner_catalogue()) {
    setups.push_back(
        {info.name, {}, a.time_limit >= 0.0 ? a.time_limit : default_time_limit(info.name)});
  }
  const std::vector<PlannerAvailability> availability = check_planners(setups);

  std::vector<const PlannerSetup*> ran;
  std::vector<RunRecord> records;
  std::vector<std::string> notes;
  for (std::size_t i = 0; i < setups.size(); ++i) {
    if (!availability[i].available) {
      notes.push_back(fmt::format("{}: not available in this build", upper(setups[i].name)));
      continue;
    }
    std::cerr << fmt::format("  running {:<5} (up to {:g} s) ... ", upper(setups[i].name),
                             setups[i].time_limit)
              << std::flush;
    RunRecord r = run_planner_once(mission, setups[i], a.seed, CostParams{});
    std::cerr << fmt::format("{:.2f} s, {}\n", r.seconds, to_string(r.status));
    ran.push_back(&setups[i]);
    records.push_back(std::move(r));
  }
  std::cerr << "\n";

  std::vector<std::string> header{"Table II-style comparison"};
  for (const auto* s : ran) header.push_back(upper(s->name));
  TextTable table(header);
  auto row = [&](const std::string& label, auto cell) {
    std::vector<std::string> cells{label};
    for (const auto& r : records) cells.push_back(cell(r));
    table.add_row(std::move(cells));
  };
  row("CPU time (s)", [](const RunRecord& r) { return fmt::format("{:.3f}", r.seconds); });
  row("best cost", [](const RunRecord& r) { return fmt::format("{:.4f}", r.metrics.cost); });
  row("available time (s)",
      [&](const RunRecord&) { return fmt::format("{:.0f}", mission.time_available()); });
  row("travel time (s)",
      [](const RunRecord& r) { return fmt::format("{:.0f}", r.metrics.travel_time); });
  row("distance (m)", [](const RunRecord& r) { return fmt::format("{:.0f}", r.metrics.distance); });
  row("weight", [](const RunRecord& r) { return fmt::format("{:.2f}", r.metrics.weight); });
  row("tasks", [](const RunRecord& r) { return fmt::format("{}", r.metrics.tasks); });
  row("violation", [](const RunRecord& r) { return fmt::format("{:.4f}", r.metrics.violation); });
  row("feasibility", [](const RunRecord& r) { return feasibility(r.metrics); });
  row("status", [](const RunRecord& r) { return std::string(to_string(r.status)); });
  std::cout << table.render("") << "\n";

  std::cout << "Routes (Table I style)\n";
  bool broken = false;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const RunRecord& r = records[k];
    std::cout << fmt::format("  {:<6} {}\n", upper(ran[k]->name), bracketed(r.route));
    if (r.best_cost_route != r.route) {
      std::cout << fmt::format("  {:<6} paper's best-cost rule would return {} ({}, cost {:.4f})\n",
                               "", bracketed(r.best_cost_route), feasibility(r.best_cost),
                               r.best_cost.cost);
    }
    if (r.found_feasible && !r.valid) {
      broken = true;
      std::cout << fmt::format("  {:<6} INVALID: {}\n", "", r.validation);
    }
  }
  for (const auto& n : notes) std::cout << "  " << n << "\n";
  std::cout
      << "\nThe paper's Table II on its own G1 (50 waypoints, 1197 edges): PSO 8.4 s, weight 38, "
         "16 tasks;\nGA 4.5 s, weight 52, 19 tasks. Its cost rewards filling the time, not "
         "the weight, which is\nwhy auto and exact (which maximise the weight) collect "
         "far more.\n";
  std::cout << "\nweight = sum of priority/risk over the tasks done (eq. 5); cost = eq. 10, lower "
               "is better.\n"
               "Every route above was checked by the independent validator (Fig. 4 criteria).\n"
               "Next: `auvplan generate --preset G2 --out g2.json && auvplan solve g2.json`,\n"
               "`auvplan experiment table2` (docs/paper-reproduction.md).\n";
  if (broken) {
    std::cerr << "auvplan: a planner returned a route the validator rejects (a bug)\n";
    return kInternal;
  }
  return kOk;
}

const CommandRegistration registration{Command{
    "demo", "run every planner on the embedded G1-like mission and compare them (Table II)",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<DemoArgs>();
      sub.add_option("--seed", a->seed, "planner seed (the mission itself is fixed)")
          ->check(seed_value())
          ->capture_default_str();
      sub.add_option("--time-limit", a->time_limit,
                     "seconds per planner (default: auto 1, exact 15, GA and PSO 6)")
          ->check(seconds_or_none());
      sub.add_option("--save-mission", a->save_mission,
                     "also write the embedded mission (auvplan-mission/1 JSON) to this file");
      return [a] { return run_demo(*a); };
    }}};

}  // namespace
}  // namespace auvplan::cli
