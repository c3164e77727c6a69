// auvplan generate: a seeded paper-style mission (docs/scenarios.md).

#include <fmt/format.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

#include "auvplan/io/files.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/scenario/generator.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

struct GenerateArgs {
  std::string preset;
  std::int64_t waypoints = -1;
  std::int64_t edges = -1;
  std::uint64_t seed = 1;
  double time_available = -1.0;
  double speed = -1.0;
  std::string topology;
  double sigma = -1.0;
  std::pair<std::int64_t, std::int64_t> priority{-1, -1};
  std::pair<double, double> risk{-1.0, -1.0};
  std::pair<std::int64_t, std::int64_t> duration{-1, -1};
  bool allow_transit = false;
  bool closed_tour = false;
  bool node_tasks = false;
  std::string name;
  std::string out;
};

ScenarioSpec spec_from(const GenerateArgs& a, const CLI::App& sub) {
  auto given = [&sub](const char* option) { return sub.count(option) > 0; };
  if (a.preset.empty() && !given("--waypoints")) {
    throw InputError("", "generate", "give --preset G1|G2|montecarlo or --waypoints N");
  }
  ScenarioSpec s = a.preset.empty() ? ScenarioSpec{} : scenario_preset(a.preset);
  if (a.preset.empty()) s.name = "random";
  if (given("--waypoints")) {
    s.waypoints = a.waypoints;
    s.edges = -1;  // a preset's edge count belongs to its waypoint count
  }
  if (given("--edges")) s.edges = a.edges;
  if (given("--time-available")) s.time_available = a.time_available;
  if (given("--speed")) s.speed = a.speed;
  if (given("--topology")) {
    s.topology = a.topology == "gaussian" ? Topology::Gaussian : Topology::Uniform;
  }
  if (given("--sigma")) s.gaussian_sigma = a.sigma;
  if (given("--priority")) {
    s.tasks.priority_min = a.priority.first;
    s.tasks.priority_max = a.priority.second;
  }
  if (given("--risk")) {
    s.tasks.risk_min = a.risk.first;
    s.tasks.risk_max = a.risk.second;
  }
  if (given("--duration")) {
    s.tasks.duration_min = a.duration.first;
    s.tasks.duration_max = a.duration.second;
  }
  s.allow_transit = a.allow_transit;
  s.closed_tour = a.closed_tour;
  if (a.node_tasks) s.placement = TaskPlacement::Waypoints;
  if (!a.name.empty()) {
    // The mission is written as JSON, which holds UTF-8 only (dump() threw: exit 4).
    try {
      (void)nlohmann::json(a.name).dump();
    } catch (const nlohmann::json::type_error&) {
      throw InputError("", "--name", "is not valid UTF-8 text");
    }
    s.name = a.name;
  }
  s.seed = a.seed;
  return s;
}

int run_generate(const GenerateArgs& a, const CLI::App& sub) {
  const ScenarioSpec s = spec_from(a, sub);
  MissionSpec spec = generate_scenario(s);
  const std::string text = mission_spec_to_json(spec).dump(1) + "\n";
  // Built once so that a generator bug shows here, not in the user's next command.
  const Mission mission(std::move(spec));
  if (a.out.empty()) {
    std::cout << text;
    return kOk;
  }
  write_file_atomic(a.out, text);
  std::cout << fmt::format(
      "wrote {}: mission {}, {} waypoints, {} edges, {} s available, seed {}\n", a.out,
      mission.name(), mission.size(), mission.edges().size(), mission.time_available(), s.seed);
  return kOk;
}

const CommandRegistration registration{Command{
    "generate", "generate a seeded paper-style mission (presets G1, G2, montecarlo)",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<GenerateArgs>();
      sub.add_option("--preset", a->preset,
                     "G1 (50 waypoints, 1197 edges), G2 (100, 4886) or montecarlo (Fig. 8: 20 "
                     "Gaussian waypoints, 30600 s)")
          ->check(CLI::IsMember(scenario_preset_names()));
      sub.add_option("--waypoints,-n", a->waypoints,
                     "number of waypoints (ids 1..N; overrides the preset, complete graph "
                     "unless --edges)");
      sub.add_option("--edges,-m", a->edges,
                     "number of edges, N-1 (a tree) to N(N-1)/2 (complete); kept connected");
      sub.add_option("--seed", a->seed, "random seed (same seed, byte-identical mission)")
          ->check(seed_value())
          ->capture_default_str();
      sub.add_option("--time-available", a->time_available,
                     "time budget in seconds (default 25200 = 7 h; montecarlo 30600)");
      sub.add_option("--speed", a->speed, "vehicle speed in m/s (default 3)");
      sub.add_option("--topology", a->topology,
                     "waypoint positions: uniform in the box, or gaussian around its centre")
          ->check(CLI::IsMember({"uniform", "gaussian"}));
      sub.add_option("--sigma", a->sigma,
                     "gaussian topology: standard deviation as a fraction of the box side "
                     "(default 0.25)");
      sub.add_option("--priority", a->priority,
                     "task priority range MIN MAX, integers (default 1 10)");
      sub.add_option("--risk", a->risk, "task risk range MIN MAX, percent (default 1 5)");
      sub.add_option("--duration", a->duration,
                     "task duration range MIN MAX, whole seconds (default 60 300)");
      sub.add_flag("--allow-transit", a->allow_transit,
                   "let the vehicle travel an edge without doing its task");
      sub.add_flag("--closed-tour", a->closed_tour,
                   "destination = start (waypoint 1): a tour back to the recovery point");
      sub.add_flag("--node-tasks", a->node_tasks,
                   "put the tasks on waypoints (all but start and destination), not on edges");
      sub.add_option("--name", a->name, "mission name (default: the preset's, or \"random\")");
      sub.add_option("--out,-o", a->out,
                     "write the mission (auvplan-mission/1 JSON) here; default: stdout");
      return [a, &sub] { return run_generate(*a, sub); };
    }}};

}  // namespace
}  // namespace auvplan::cli
