// Re-planning latency and quality on G2-style missions (docs/replanning.md).
//
//   bench_replan_bench [--states 100] [--missions 5] [--planner auto] [--limit 0.005]
//                      [--reference 1.0] [--seed 1] [--plan-iterations N] [--ref-cache FILE]
//                      [--csv FILE] [--malloc default|tuned] [--threads T]
//                      [--iterations N] [--param key=value]...
//
// For each of `missions` G2 missions (100 waypoints, 4886 edges) a 1 s plan is flown for a
// random number of legs with log-normal leg-time noise (cv 0.2), then random changes are
// made (edges on the rest of the plan closed or slowed, tasks done, a lower battery
// estimate). Each state is re-planned (a) with the repair alone and (b) with the planner,
// warm-started, under `--limit` seconds; the reference is a cold `--reference`-second solve
// of the same residual mission by the planner. Latency is the wall time of the whole
// re-plan (state resolution, residual mission, repair, planner, stitching); the wall time of
// each phase (ReplanPhases) is reported too.
//
// --plan-iterations N: the first plans by N iterations instead of 1 s (the same states on
// every run and machine). --ref-cache FILE: the reference weights are read from FILE when
// it has them (keyed by mission, state and residual mission), else computed and written to
// it, so that repeated runs compare against the same references. --csv FILE: one row per
// re-plan (times in ms, phases, weights). --threads T: the warm-started planner's threads
// (the plan and the reference keep one). --malloc default: glibc's default trimming of the
// heap (see below; the default here is "tuned": M_TRIM_THRESHOLD 512 MB, M_MMAP_THRESHOLD 64 MB).
// --iterations N: the warm-started planner also stops after N iterations (0: after its
// first local search), so that its quality can be compared without the clock's noise
// (pair it with a large --limit).

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/rng.hpp"
#include "auvplan/planners/registry.hpp"
#include "auvplan/replan/heap.hpp"
#include "auvplan/replan/replan.hpp"
#include "auvplan/scenario/generator.hpp"

namespace {

using namespace auvplan;

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Sample {
  double cpu_ms = 0.0;  ///< this thread's CPU time: what the re-plan costs on an idle core
  double ms = 0.0;
  double quality = 1.0;
  bool feasible = true;
  ReplanPhases phases;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

MissionState random_state(const Mission& m, const Route& plan, Rng& rng) {
  MissionState s;
  s.source = "<bench>";
  const std::size_t legs = plan.legs();
  const std::size_t flown = legs <= 2 ? 0 : 1 + rng.below(legs - 2);
  double t = 0.0;
  for (std::size_t k = 0; k <= flown; ++k) {
    s.visited.push_back(m.waypoint(plan.nodes[k]).id);
    if (k > 0) t += rng.lognormal_mean_cv(m.leg_time(plan.nodes[k - 1], plan.nodes[k]), 0.2);
  }
  s.elapsed = t;
  auto edge_ref = [&](std::size_t k) {
    return EdgeRef{m.waypoint(plan.nodes[k]).id, m.waypoint(plan.nodes[k + 1]).id, "bench"};
  };
  // Changes on the rest of the plan, so that the re-plan has something to repair.
  for (std::size_t k = flown + 1; k + 1 < plan.nodes.size(); ++k) {
    if (rng.chance(0.15))
      s.closed.push_back(edge_ref(k));
    else if (rng.chance(0.1))
      s.slower.push_back({edge_ref(k), 1.5});
    else if (rng.chance(0.1) && m.edge(m.edge_index(plan.nodes[k], plan.nodes[k + 1])).has_task) {
      s.done.push_back(TaskRef{TaskRef::Kind::Edge, "", m.waypoint(plan.nodes[k]).id,
                               m.waypoint(plan.nodes[k + 1]).id, "bench"});
    }
  }
  if (rng.chance(0.3)) s.time_remaining = 0.8 * std::max(0.0, m.time_available() - t);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int states = 100;
  int missions = 5;
  std::string planner = "auto";
  double limit = 0.005;
  double reference = 1.0;
  std::uint64_t seed = 1;
  std::int64_t plan_iterations = 0;
  std::int64_t warm_iterations = -1;
  std::string ref_cache;
  std::string csv;
  bool malloc_default = false;
  int threads = 1;
  PlannerParams params;  // of the warm-started planner only (not the plan, not the reference)
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--states")
      states = std::atoi(v);
    else if (k == "--missions")
      missions = std::atoi(v);
    else if (k == "--planner")
      planner = v;
    else if (k == "--limit")
      limit = std::atof(v);
    else if (k == "--reference")
      reference = std::atof(v);
    else if (k == "--seed")
      seed = std::strtoull(v, nullptr, 10);
    else if (k == "--plan-iterations")
      plan_iterations = std::atoll(v);
    else if (k == "--iterations")
      warm_iterations = std::atoll(v);
    else if (k == "--ref-cache")
      ref_cache = v;
    else if (k == "--csv")
      csv = v;
    else if (k == "--threads")
      threads = std::max(1, std::atoi(v));
    else if (k == "--param") {
      const std::string kv = v;
      const auto eq = kv.find('=');
      if (eq == std::string::npos) {
        fmt::print(stderr, "--param expects key=value, got {}\n", kv);
        return 2;
      }
      params[kv.substr(0, eq)] = kv.substr(eq + 1);
    } else if (k == "--malloc")
      malloc_default = std::string(v) == "default";
    else {
      fmt::print(stderr, "unknown option {}\n", k);
      return 2;
    }
  }
  if (!malloc_default) retain_freed_memory();
  // Reference cache: "mission state edges time_left weight found" per line.
  using Key = std::tuple<int, int, std::size_t, long long>;
  std::map<Key, std::pair<double, bool>> cached;
  if (!ref_cache.empty()) {
    std::ifstream in(ref_cache);
    int mi = 0;
    int si = 0;
    std::size_t edges = 0;
    long long left = 0;
    double w = 0.0;
    int found = 0;
    // A line that does not parse (a truncated write, stray text) is skipped, not the end.
    for (std::string line; std::getline(in, line);) {
      std::istringstream fields(line);
      if (fields >> mi >> si >> edges >> left >> w >> found)
        cached[{mi, si, edges, left}] = {w, found != 0};
    }
  }
  std::ofstream rows;
  if (!csv.empty()) {
    rows.open(csv);
    rows << "mission,state,planner,ms,cpu_ms,update,prefix,residual,repair,planner_ms,finish,"
            "planner_cpu_ms,planner_limit_ms,weight,reference,feasible,iterations\n";
  }
  std::vector<Sample> repair_samples;
  std::vector<Sample> planner_samples;
  int done = 0;
  for (int mi = 0; mi < missions; ++mi) {
    ScenarioSpec spec = scenario_preset("G2");
    spec.seed = seed + static_cast<std::uint64_t>(mi);
    const Mission mission(generate_scenario(spec));
    StopCondition first_stop;
    if (plan_iterations > 0)
      first_stop.with_max_iterations(plan_iterations);
    else
      first_stop.with_time_limit(1.0);
    SolveOptions so;
    so.seed = seed;
    const Route plan = make_planner(planner)->solve(mission, first_stop, so).route;
    Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(mi));
    const int per_mission = states / missions + (mi < states % missions ? 1 : 0);
    for (int si = 0; si < per_mission; ++si) {
      const MissionState state = random_state(mission, plan, rng);
      // Cold reference: the planner alone on the same residual mission, no warm start.
      const ResolvedState rs = resolve_state(mission, state, plan);
      const Key key{mi, si, rs.residual->edges().size(),
                    static_cast<long long>(std::llround(rs.time_left * 1e3))};
      double ref_weight = 0.0;
      bool ref_found = false;
      if (const auto it = cached.find(key); it != cached.end()) {
        std::tie(ref_weight, ref_found) = it->second;
      } else {
        StopCondition ref_stop;
        ref_stop.with_time_limit(reference);
        SolveOptions ref_options;
        ref_options.seed = seed + 1000 + static_cast<std::uint64_t>(done);
        const SolveResult ref = make_planner(planner)->solve(*rs.residual, ref_stop, ref_options);
        ref_found = ref.found_feasible;
        ref_weight = ref_found ? validate(*rs.residual, ref.route).weight : 0.0;
        if (!ref_cache.empty()) {
          std::ofstream(ref_cache, std::ios::app)
              << fmt::format("{} {} {} {} {:.17g} {}\n", mi, si, std::get<2>(key), std::get<3>(key),
                             ref_weight, ref_found ? 1 : 0);
        }
      }
      for (const bool use_planner : {false, true}) {
        ReplanOptions ro;
        ro.planner = use_planner ? planner : "repair";
        if (use_planner) ro.params = params;
        ro.solve.seed = seed;
        ro.solve.threads = use_planner ? threads : 1;
        StopCondition stop;
        stop.with_time_limit(limit);
        if (use_planner && warm_iterations >= 0) stop.with_max_iterations(warm_iterations);
        const double cpu0 = thread_cpu_seconds();
        const ReplanResult r = replan(mission, state, plan, stop, ro);
        Sample s;
        s.cpu_ms = (thread_cpu_seconds() - cpu0) * 1e3;
        s.ms = r.seconds * 1e3;
        s.feasible = r.feasible;
        s.phases = r.phases;
        // Both infeasible (nothing fits the time left): as good as the reference.
        s.quality = ref_found ? (ref_weight > 0.0 ? r.planned_weight / ref_weight : 1.0) : 1.0;
        (use_planner ? planner_samples : repair_samples).push_back(s);
        if (rows.is_open()) {
          const auto& p = r.phases;
          rows << fmt::format(
              "{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},"
              "{:.6f},{:.6f},{},{}\n",
              mi, si, ro.planner, s.ms, s.cpu_ms, p.update * 1e3, p.prefix * 1e3, p.residual * 1e3,
              p.repair * 1e3, p.planner * 1e3, p.finish * 1e3, p.planner_cpu * 1e3,
              p.planner_limit * 1e3, r.planned_weight, ref_weight, r.feasible ? 1 : 0,
              r.solve.iterations);
        }
      }
      ++done;
      fmt::print(stderr, "\rreplan bench: {}/{} states", done, states);
    }
  }
  fmt::print(stderr, "\n");
  fmt::print(
      "G2 missions: {}, mid-mission states: {}, re-plan limit {} ms, reference: cold {} {} s, "
      "malloc: {}\n",
      missions, states, limit * 1e3, planner, reference,
      malloc_default ? "glibc defaults" : "no trimming");
  fmt::print("{:<16} {:>8} {:>8} {:>8} {:>8} {:>8} {:>12} {:>12} {:>10} {:>9}\n", "re-plan",
             "p50 ms", "p99 ms", "max ms", "cpu p50", "cpu p99", "quality avg", "quality min",
             ">=99% ref", "feasible");
  for (const auto& [name, samples] : {std::pair{std::string("repair"), &repair_samples},
                                      std::pair{planner + " warm", &planner_samples}}) {
    std::vector<double> ms;
    std::vector<double> cpu;
    std::vector<double> q;
    int good = 0;
    int feasible = 0;
    for (const auto& s : *samples) {
      ms.push_back(s.ms);
      cpu.push_back(s.cpu_ms);
      q.push_back(s.quality);
      good += s.quality >= 0.99 - 1e-12 ? 1 : 0;
      feasible += s.feasible ? 1 : 0;
    }
    double avg = 0.0;
    for (const double x : q) avg += x;
    avg /= static_cast<double>(std::max<std::size_t>(q.size(), 1));
    fmt::print(
        "{:<16} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>12.4f} {:>12.4f} {:>9.0f}% "
        "{:>8.0f}%\n",
        name, percentile(ms, 0.5), percentile(ms, 0.99), percentile(ms, 1.0), percentile(cpu, 0.5),
        percentile(cpu, 0.99), avg, q.empty() ? 0.0 : *std::min_element(q.begin(), q.end()),
        100.0 * good / static_cast<double>(std::max<std::size_t>(samples->size(), 1)),
        100.0 * feasible / static_cast<double>(std::max<std::size_t>(samples->size(), 1)));
  }
  {
    // How far the planner ran past the time it was given (wall and its CPU time).
    std::vector<double> over;
    std::vector<double> over_cpu;
    for (const auto& s : planner_samples) {
      if (s.phases.planner_limit <= 0.0) continue;
      over.push_back((s.phases.planner - s.phases.planner_limit) * 1e3);
      over_cpu.push_back((s.phases.planner_cpu - s.phases.planner_limit) * 1e3);
    }
    fmt::print(
        "\n{} past its limit (ms, {} runs): wall p50 {:.3f} p99 {:.3f} max {:.3f}, cpu p50 {:.3f} "
        "p99 {:.3f} max {:.3f}\n",
        planner, over.size(), percentile(over, 0.5), percentile(over, 0.99), percentile(over, 1.0),
        percentile(over_cpu, 0.5), percentile(over_cpu, 0.99), percentile(over_cpu, 1.0));
  }
  fmt::print("\nphases, wall ms p50 / p99\n{:<16}", "re-plan");
  const char* names[] = {"update", "prefix", "residual", "repair", "planner", "finish"};
  for (const char* name : names) fmt::print(" {:>15}", name);
  fmt::print("\n");
  for (const auto& [name, samples] : {std::pair{std::string("repair"), &repair_samples},
                                      std::pair{planner + " warm", &planner_samples}}) {
    fmt::print("{:<16}", name);
    for (std::size_t p = 0; p < std::size(names); ++p) {
      std::vector<double> v;
      for (const auto& s : *samples) {
        const double x[] = {s.phases.update, s.phases.prefix,  s.phases.residual,
                            s.phases.repair, s.phases.planner, s.phases.finish};
        v.push_back(x[p] * 1e3);
      }
      fmt::print(" {:>7.3f}/{:>7.3f}", percentile(v, 0.5), percentile(v, 0.99));
    }
    fmt::print("\n");
  }
  return 0;
}
