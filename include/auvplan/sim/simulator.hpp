#pragma once
// The closed-loop mission simulator (docs/simulation.md): flies a plan leg by leg with
// noisy leg times, injects events, re-plans by a policy, and repeats it Monte Carlo.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "auvplan/model/route.hpp"
#include "auvplan/planners/planner.hpp"

namespace auvplan::sim {

/// When the vehicle re-plans: at every waypoint, at the first waypoint after an event, or
/// never (only when the next planned edge is closed, which forces it).
enum class ReplanPolicy { Waypoint, Events, Never };
const char* to_string(ReplanPolicy p) noexcept;
ReplanPolicy policy_from_string(const std::string& s);  ///< InputError on other names

/// Something that happens at a mission time (seconds): an edge closes, gets slower, or a
/// task appears on an edge.
struct SimEvent {
  enum class Kind { Close, Slow, Add };
  Kind kind = Kind::Close;
  std::string from;
  std::string to;
  double time = 0.0;
  double factor = 1.0;  ///< Slow
  TaskSpec task;        ///< Add
  std::string text;     ///< as given
};

/// "close:A-B@t", "slow:A-B*1.5@t", "add:A-B:priority:risk[:duration]@t". InputError on a
/// malformed text (ids are checked against the mission by check_events()).
SimEvent parse_sim_event(const std::string& text);

/// InputError (naming the event) unless the events apply in the order a run meets them (by
/// time, ties in the order given), each to the mission as the earlier ones left it: an edge
/// added by one can be closed or slowed by a later one; a closed edge cannot be closed again,
/// slowed or given a task (docs/simulation.md). simulate() checks this first.
void check_events(const Mission& mission, const std::vector<SimEvent>& events);

struct SimOptions {
  int runs = 100;
  int threads = 1;
  std::uint64_t seed = 1;
  double cv = 0.2;  ///< coefficient of variation of each leg's actual time
  ReplanPolicy policy = ReplanPolicy::Waypoint;
  std::vector<SimEvent> events;
  std::string planner = "auto";  ///< for re-planning ("repair": the built-in repair only)
  PlannerParams params;
  double plan_time_limit = 0.02;      ///< per re-plan, seconds (<= 0: none)
  std::int64_t plan_iterations = -1;  ///< per re-plan (-1: none); makes runs reproducible
};

struct RunResult {
  int run = 0;
  ReplanPolicy policy = ReplanPolicy::Waypoint;
  double weight = 0.0;       ///< collected
  int tasks = 0;             ///< done
  bool reached = false;      ///< got to the destination
  bool on_time = false;      ///< reached within the time available
  double finish_time = 0.0;  ///< seconds
  double lateness = 0.0;     ///< max(0, finish - time available)
  int replans = 0;
  double planning_seconds = 0.0;  ///< total wall time spent re-planning
  int legs = 0;
};

struct Summary {
  ReplanPolicy policy = ReplanPolicy::Waypoint;
  int runs = 0;
  double weight_mean = 0.0;
  double weight_sd = 0.0;
  double tasks_mean = 0.0;
  double on_time_percent = 0.0;
  double reached_percent = 0.0;
  double lateness_mean = 0.0;
  double lateness_max = 0.0;
  double replans_mean = 0.0;
  double planning_ms_per_replan = 0.0;
};

/// One flight of `plan` (the same stream of leg-time noise for a given (seed, run)).
RunResult simulate_run(const Mission& mission, const Route& plan, const SimOptions& options,
                       ReplanPolicy policy, int run);

/// Monte Carlo: options.runs flights on options.threads threads; results in run order.
/// `progress(done, total)` is called from the worker threads (may be empty).
std::vector<RunResult> simulate(const Mission& mission, const Route& plan,
                                const SimOptions& options, ReplanPolicy policy,
                                const std::function<void(int, int)>& progress = {});

Summary summarise(const std::vector<RunResult>& runs);

/// CSV with a header line: policy,run,weight,tasks,reached,on_time,finish_time,...
std::string to_csv(const std::vector<RunResult>& runs);

}  // namespace auvplan::sim
