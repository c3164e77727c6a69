#include "auvplan/sim/simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "auvplan/model/errors.hpp"
#include "auvplan/model/rng.hpp"
#include "auvplan/replan/events.hpp"
#include "auvplan/replan/replan.hpp"

namespace auvplan::sim {

const char* to_string(ReplanPolicy p) noexcept {
  switch (p) {
    case ReplanPolicy::Waypoint:
      return "waypoint";
    case ReplanPolicy::Events:
      return "events";
    case ReplanPolicy::Never:
      return "never";
  }
  return "?";
}

ReplanPolicy policy_from_string(const std::string& s) {
  if (s == "waypoint") return ReplanPolicy::Waypoint;
  if (s == "events") return ReplanPolicy::Events;
  if (s == "never") return ReplanPolicy::Never;
  throw InputError("", "--replan", "expected waypoint, events or never, got \"" + s + "\"");
}

namespace {

double number(const std::string& text, const std::string& whole) {
  double v = 0.0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || !std::isfinite(v)) {
    throw InputError("", "--event", fmt::format("\"{}\": \"{}\" is not a number", whole, text));
  }
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (true) {
    const std::size_t j = s.find(sep, i);
    out.push_back(s.substr(i, j == std::string::npos ? std::string::npos : j - i));
    if (j == std::string::npos) return out;
    i = j + 1;
  }
}

}  // namespace

SimEvent parse_sim_event(const std::string& text) {
  auto bad = [&](const std::string& why) {
    throw InputError("", "--event",
                     fmt::format("\"{}\": {}; expected close:A-B@t, slow:A-B*factor@t or "
                                 "add:A-B:priority:risk[:duration]@t",
                                 text, why));
  };
  SimEvent e;
  e.text = text;
  const auto at = text.rfind('@');
  if (at == std::string::npos) bad("no \"@time\"");
  e.time = number(text.substr(at + 1), text);
  if (e.time < 0.0) bad("the time must be >= 0");
  const std::string head = text.substr(0, at);
  const auto colon = head.find(':');
  if (colon == std::string::npos) bad("no kind");
  const std::string kind = head.substr(0, colon);
  std::string rest = head.substr(colon + 1);
  std::vector<std::string> extra;
  if (kind == "close") {
    e.kind = SimEvent::Kind::Close;
  } else if (kind == "slow") {
    e.kind = SimEvent::Kind::Slow;
    const auto star = rest.rfind('*');
    if (star == std::string::npos) bad("no \"*factor\"");
    e.factor = number(rest.substr(star + 1), text);
    if (!(e.factor > 0.0)) bad("the factor must be > 0");
    rest = rest.substr(0, star);
  } else if (kind == "add") {
    e.kind = SimEvent::Kind::Add;
    extra = split(rest, ':');
    rest = extra.front();
    if (extra.size() != 3 && extra.size() != 4) bad("an added task needs priority:risk[:duration]");
    e.task.priority = number(extra[1], text);
    e.task.risk = number(extra[2], text);
    if (extra.size() == 4) e.task.duration = number(extra[3], text);
    if (const auto p = task_problem(e.task))
      bad(fmt::format("the task's {}: {}", p->path.substr(1), p->problem));
  } else {
    bad("unknown kind \"" + kind + "\"");
  }
  const auto dash = rest.find('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 == rest.size())
    bad("the edge must be A-B");
  e.from = rest.substr(0, dash);
  e.to = rest.substr(dash + 1);
  return e;
}

namespace {

// The scripted events in the order a run meets them: by time, ties in the order given.
std::vector<SimEvent> in_order(std::vector<SimEvent> events) {
  std::stable_sort(events.begin(), events.end(),
                   [](const SimEvent& a, const SimEvent& b) { return a.time < b.time; });
  return events;
}

MissionState with_event(MissionState s, const SimEvent& e) {
  EdgeRef edge{e.from, e.to, "--event " + e.text};
  switch (e.kind) {
    case SimEvent::Kind::Close:
      record_edge_closed(s, std::move(edge), s.source);
      break;
    case SimEvent::Kind::Slow:
      record_edge_slower(s, {std::move(edge), e.factor}, s.source);
      break;
    case SimEvent::Kind::Add:
      record_task_added(s, {edge, e.task, edge.path}, s.source);
      break;
  }
  return s;
}

bool edge_closed(const MissionState& s, const Mission& m, NodeIndex u, NodeIndex v) {
  for (const auto& c : s.closed) {
    const NodeIndex a = m.find(c.from);
    const NodeIndex b = m.find(c.to);
    if ((a == u && b == v) || (a == v && b == u)) return true;
  }
  return false;
}

}  // namespace

void check_events(const Mission& mission, const std::vector<SimEvent>& events) {
  MissionState s;
  s.source = "";  // the messages name the event: "--event close:A-B@t: ..."
  for (const SimEvent& e : in_order(events)) {
    s = with_event(std::move(s), e);
    resolve_state(mission, s);
  }
}

RunResult simulate_run(const Mission& mission, const Route& plan, const SimOptions& o,
                       ReplanPolicy policy, int run) {
  Rng rng = Rng::stream(o.seed, static_cast<std::uint64_t>(run));
  RunResult out;
  out.run = run;
  out.policy = policy;
  const std::vector<SimEvent> pending = in_order(o.events);
  std::size_t next_event = 0;

  MissionState state;
  state.source = "<simulation>";
  state.visited = {mission.spec().start};
  state.at = mission.spec().start;
  std::shared_ptr<const Mission> truth = resolve_state(mission, state).updated;
  Route route = plan;
  std::size_t k = 0;  // position on `route`
  double t = 0.0;
  bool news = false;

  ReplanOptions ro;
  ro.planner = o.planner;
  ro.params = o.params;
  ro.solve.seed = o.seed + static_cast<std::uint64_t>(run);
  auto do_replan = [&]() {
    StopCondition stop;
    if (o.plan_time_limit > 0.0) stop.with_time_limit(o.plan_time_limit);
    if (o.plan_iterations >= 0) stop.with_max_iterations(o.plan_iterations);
    const ReplanResult r = replan(mission, state, route, stop, ro);
    ++out.replans;
    out.planning_seconds += r.seconds;
    route = r.route;
    k = r.state.prefix.nodes.size() - 1;
    news = false;
  };

  const std::size_t max_legs = mission.size() + 2;
  while (out.legs < static_cast<int>(max_legs)) {
    // Events that have happened by now are known at this waypoint.
    while (next_event < pending.size() && pending[next_event].time <= t) {
      state = with_event(std::move(state), pending[next_event++]);
      truth = resolve_state(mission, state).updated;
      news = true;
    }
    const NodeIndex here = route.nodes[k];
    if (k > 0 && here == truth->destination()) {
      out.reached = true;
      break;
    }
    const bool forced =
        k + 1 < route.nodes.size() && edge_closed(state, mission, here, route.nodes[k + 1]);
    const bool wanted =
        (policy == ReplanPolicy::Waypoint && k > 0) || (policy == ReplanPolicy::Events && news);
    if (forced || wanted || k + 1 >= route.nodes.size()) do_replan();
    if (k + 1 >= route.nodes.size() ||
        edge_closed(state, mission, route.nodes[k], route.nodes[k + 1]))
      break;
    const NodeIndex u = route.nodes[k];
    const NodeIndex v = route.nodes[k + 1];
    const double planned = truth->leg_time(u, v);
    if (!std::isfinite(planned)) break;
    const double actual = o.cv > 0.0 ? rng.lognormal_mean_cv(planned, o.cv) : planned;
    t += actual;
    if (!route.is_transit(k)) {
      const double w = truth->edge_weight(u, v);
      if (w > 0.0 || truth->edge(truth->edge_index(u, v)).has_task) {
        out.weight += w;
        ++out.tasks;
      }
    }
    if (truth->node_weight(v) > 0.0) {
      out.weight += truth->node_weight(v);
      ++out.tasks;
    }
    ++out.legs;
    ++k;
    state.visited.push_back(mission.waypoint(v).id);
    state.at = mission.waypoint(v).id;
    state.elapsed = t;
  }
  out.finish_time = t;
  const double budget = truth->time_available();
  out.on_time = out.reached && t <= budget * (1.0 + 1e-9);
  out.lateness = out.reached ? std::max(0.0, t - budget) : 0.0;
  return out;
}

std::vector<RunResult> simulate(const Mission& mission, const Route& plan, const SimOptions& o,
                                ReplanPolicy policy,
                                const std::function<void(int, int)>& progress) {
  check_events(mission, o.events);
  std::vector<RunResult> out(static_cast<std::size_t>(std::max(o.runs, 0)));
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&]() {
    while (true) {
      const int r = next.fetch_add(1);
      if (r >= o.runs) return;
      try {
        out[static_cast<std::size_t>(r)] = simulate_run(mission, plan, o, policy, r);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next.store(o.runs);
        return;
      }
      const int d = done.fetch_add(1) + 1;
      if (progress) progress(d, o.runs);
    }
  };
  const int threads = std::clamp(o.threads, 1, std::max(1, o.runs));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  return out;
}

Summary summarise(const std::vector<RunResult>& runs) {
  Summary s;
  if (runs.empty()) return s;
  s.policy = runs.front().policy;
  s.runs = static_cast<int>(runs.size());
  double replans = 0.0;
  double planning = 0.0;
  for (const auto& r : runs) {
    s.weight_mean += r.weight;
    s.tasks_mean += r.tasks;
    s.on_time_percent += r.on_time ? 1.0 : 0.0;
    s.reached_percent += r.reached ? 1.0 : 0.0;
    s.lateness_mean += r.lateness;
    s.lateness_max = std::max(s.lateness_max, r.lateness);
    replans += r.replans;
    planning += r.planning_seconds;
  }
  const double n = static_cast<double>(runs.size());
  s.weight_mean /= n;
  s.tasks_mean /= n;
  s.on_time_percent *= 100.0 / n;
  s.reached_percent *= 100.0 / n;
  s.lateness_mean /= n;
  s.replans_mean = replans / n;
  s.planning_ms_per_replan = replans > 0.0 ? 1e3 * planning / replans : 0.0;
  double var = 0.0;
  for (const auto& r : runs) var += (r.weight - s.weight_mean) * (r.weight - s.weight_mean);
  s.weight_sd = runs.size() > 1 ? std::sqrt(var / (n - 1.0)) : 0.0;
  return s;
}

std::string to_csv(const std::vector<RunResult>& runs) {
  std::string out =
      "policy,run,weight,tasks,reached,on_time,finish_time,lateness,replans,planning_ms,legs\n";
  for (const auto& r : runs) {
    out += fmt::format("{},{},{:.6f},{},{},{},{:.3f},{:.3f},{},{:.3f},{}\n", to_string(r.policy),
                       r.run, r.weight, r.tasks, r.reached ? 1 : 0, r.on_time ? 1 : 0,
                       r.finish_time, r.lateness, r.replans, r.planning_seconds * 1e3, r.legs);
  }
  return out;
}

}  // namespace auvplan::sim
