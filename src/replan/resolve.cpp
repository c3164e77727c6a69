// Turns a mission state into the updated mission, the executed prefix and the residual
// mission (the semantics are documented in docs/replanning.md).
//
// Both missions are derived from an already validated one with a MissionEdit (no copy of
// the spec to edit, no lookup by id, only the changed values checked); only a state that
// adds a new edge builds the updated mission from an edited spec.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string_view>
#include <unordered_map>

#include "auvplan/model/errors.hpp"
#include "auvplan/replan/replan.hpp"

namespace auvplan {
namespace {

/// A task slot of the updated mission: an edge (its index there: the mission's edges first,
/// then the edges the state adds) or a waypoint.
struct Slot {
  bool edge = true;
  std::size_t index = 0;
};

/// A task on a new edge between two existing waypoints.
struct NewEdge {
  NodeIndex a = 0;
  NodeIndex b = 0;
  TaskSpec task;
};

// The state's references resolved against the mission, and the task changes made so far.
class Refs {
 public:
  Refs(const Mission& mission, const std::string& source) : mission_(mission), source_(source) {}

  NodeIndex node(const std::string& id, const std::string& path) const {
    const NodeIndex i = mission_.find(id);
    if (i < 0) {
      throw InputError(
          source_, path,
          fmt::format("unknown waypoint \"{}\" in mission \"{}\"", id, mission_.name()));
    }
    return i;
  }

  /// Index of edge {a, b} in the updated mission (new edges after the mission's), or -1.
  std::ptrdiff_t edge(NodeIndex a, NodeIndex b) const {
    const EdgeIndex e = mission_.edge_index(a, b);
    if (e != kNoEdge) return e;
    for (std::size_t q = 0; q < new_edges.size(); ++q) {
      const auto& x = new_edges[q];
      if ((x.a == a && x.b == b) || (x.a == b && x.b == a)) {
        return static_cast<std::ptrdiff_t>(mission_.edges().size() + q);
      }
    }
    return -1;
  }

  std::size_t existing_edge(const EdgeRef& r) const {
    const auto k = edge(node(r.from, r.path), node(r.to, r.path));
    if (k < 0) {
      throw InputError(source_, r.path,
                       fmt::format("no edge \"{}\"-\"{}\" in the mission", r.from, r.to));
    }
    return static_cast<std::size_t>(k);
  }

  bool task_id_taken(const std::string& id) { return find_task_id(id).has_value(); }

  /// The task a slot holds now (after the changes so far).
  std::optional<TaskSpec> task(const Slot& s) const {
    if (const auto* o = override_of(s)) return *o;
    if (s.edge) {
      if (s.index >= mission_.edges().size())
        return new_edges[s.index - mission_.edges().size()].task;
      return mission_.spec().edges[s.index].task;
    }
    return mission_.spec().waypoints[s.index].task;
  }

  void set_task(const Slot& s, const TaskSpec& t) {
    if (s.edge && s.index >= mission_.edges().size()) {
      new_edges[s.index - mission_.edges().size()].task = t;
    } else if (auto* o = override_of(s)) {
      *o = t;
    } else if (s.edge) {
      edge_tasks.emplace_back(static_cast<EdgeIndex>(s.index), t);
    } else {
      waypoint_tasks.emplace_back(static_cast<NodeIndex>(s.index), t);
    }
    if (!t.id.empty()) added_ids_.emplace_back(t.id, s);  // looked up before the mission's
  }

  /// The task slot a reference names; InputError when it names no task.
  Slot slot(const TaskRef& r, bool must_have_task = true) {
    Slot s;
    std::string what;
    bool found = true;
    switch (r.kind) {
      case TaskRef::Kind::TaskId: {
        const auto f = find_task_id(r.id);
        found = f.has_value();
        if (found) s = *f;
        what = fmt::format("no task with id \"{}\" in the mission", r.id);
        break;
      }
      case TaskRef::Kind::Edge:
        s = Slot{true, existing_edge(EdgeRef{r.from, r.to, r.path})};
        what = fmt::format("edge \"{}\"-\"{}\" has no task", r.from, r.to);
        break;
      case TaskRef::Kind::Waypoint:
        s = Slot{false, static_cast<std::size_t>(node(r.id, r.path))};
        what = fmt::format("waypoint \"{}\" has no task", r.id);
        break;
    }
    if (!found || (must_have_task && !task(s))) throw InputError(source_, r.path, what);
    return s;
  }

  std::vector<NewEdge> new_edges;
  std::vector<std::pair<EdgeIndex, std::optional<TaskSpec>>> edge_tasks;
  std::vector<std::pair<NodeIndex, std::optional<TaskSpec>>> waypoint_tasks;

 private:
  std::optional<TaskSpec>* override_of(const Slot& s) {
    if (s.edge) {
      for (auto& [k, t] : edge_tasks) {
        if (static_cast<std::size_t>(k) == s.index) return &t;
      }
    } else {
      for (auto& [i, t] : waypoint_tasks) {
        if (static_cast<std::size_t>(i) == s.index) return &t;
      }
    }
    return nullptr;
  }
  const std::optional<TaskSpec>* override_of(const Slot& s) const {
    return const_cast<Refs*>(this)->override_of(s);  // NOLINT: same lookup, read only
  }

  // Task ids are looked up only by states that name tasks by id (or add tasks with ids):
  // the index over the mission's thousands of tasks is built on first use.
  std::optional<Slot> find_task_id(const std::string& id) {
    for (const auto& [added, s] : added_ids_) {
      if (added == id) return s;
    }
    if (!ids_built_) {
      const MissionSpec& spec = mission_.spec();
      for (std::size_t k = 0; k < spec.edges.size(); ++k) {
        const auto& t = spec.edges[k].task;
        if (t && !t->id.empty()) ids_.emplace(t->id, Slot{true, k});
      }
      for (std::size_t i = 0; i < spec.waypoints.size(); ++i) {
        const auto& t = spec.waypoints[i].task;
        if (t && !t->id.empty()) ids_.emplace(t->id, Slot{false, i});
      }
      ids_built_ = true;
    }
    const auto it = ids_.find(id);
    if (it == ids_.end()) return std::nullopt;
    return it->second;
  }

  const Mission& mission_;
  const std::string& source_;
  bool ids_built_ = false;
  std::unordered_map<std::string_view, Slot> ids_;  ///< views into the mission's spec
  std::vector<std::pair<std::string, Slot>> added_ids_;
};

// The mission's own task check, naming the state's (or the event's) field: a task the
// updated mission would refuse never reaches it (its message would name the mission).
void check_task_values(const TaskSpec& t, const std::string& source, const std::string& path) {
  if (auto p = task_problem(t)) throw InputError(source, path + std::string(p->path), p->problem);
}

double spec_distance(const MissionSpec& spec, std::size_t u, std::size_t v) {
  const std::size_t n = spec.waypoints.size();
  if (spec.distance_matrix) return (*spec.distance_matrix)[u * n + v];
  const auto& p = spec.waypoints[u];
  const auto& q = spec.waypoints[v];
  return std::sqrt((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) +
                   (q.z - p.z) * (q.z - p.z));
}

// The JSON path of the state's k-th visited waypoint (the last one may come from an event).
std::string visited_path(const MissionState& state, std::size_t k) {
  if (k + 1 == state.visited.size() && !state.last_visited_path.empty())
    return state.last_visited_path;
  return fmt::format("$.visited[{}]", k);
}

[[noreturn]] void fail(const std::string& source, const std::string& path,
                       const std::string& problem) {
  throw InputError(source, path, problem);
}

// Stage 1a: the state's added and changed tasks, recorded in `refs`.
void edit_tasks(const Mission& mission, const MissionState& state, Refs& refs) {
  const std::string& src = state.source;
  for (std::size_t k = 0; k < state.added.size(); ++k) {
    const AddedTask& a = state.added[k];
    const NodeIndex i = refs.node(a.edge.from, a.edge.path);
    const NodeIndex j = refs.node(a.edge.to, a.edge.path);
    const std::string tpath = a.path.empty() ? fmt::format("$.added[{}].task", k) : a.path;
    check_task_values(a.task, src, tpath);
    if (!a.task.id.empty() && refs.task_id_taken(a.task.id)) {
      fail(src, tpath + ".id", fmt::format("task id \"{}\" is already used", a.task.id));
    }
    const auto e = refs.edge(i, j);
    if (e >= 0) {
      const Slot s{true, static_cast<std::size_t>(e)};
      if (refs.task(s))
        fail(src, a.edge.path,
             fmt::format("edge \"{}\"-\"{}\" already has a task; change it instead "
                         "(\"changed\" in a state, a \"task_changed\" event)",
                         a.edge.from, a.edge.to));
      refs.set_task(s, a.task);
    } else {
      refs.new_edges.push_back(NewEdge{i, j, a.task});
      refs.set_task(Slot{true, mission.edges().size() + refs.new_edges.size() - 1}, a.task);
    }
  }
  for (const TaskChange& c : state.changed) {
    const Slot s = refs.slot(c.task);
    TaskSpec t = *refs.task(s);
    if (c.priority) t.priority = *c.priority;
    if (c.risk) t.risk = *c.risk;
    if (c.duration) t.duration = *c.duration;
    check_task_values(t, src, c.path.empty() ? c.task.path : c.path);
    refs.set_task(s, t);
  }
}

// Stage 1b: slow edges become a directed transit-time matrix (the model's hook for
// currents): the mission's times (+infinity off its edges), then the new edges at
// distance / speed. nullopt: the mission's own times stand.
std::optional<std::vector<double>> edited_transit_times(const Mission& mission,
                                                        const MissionState& state, Refs& refs) {
  const MissionSpec& base = mission.spec();
  if (state.slower.empty() && !(base.transit_time_matrix && !refs.new_edges.empty())) {
    return std::nullopt;
  }
  const std::size_t n = mission.size();
  std::vector<double> t = mission.transit_time_matrix().data();
  for (const NewEdge& x : refs.new_edges) {
    const auto i = static_cast<std::size_t>(x.a);
    const auto j = static_cast<std::size_t>(x.b);
    t[i * n + j] = spec_distance(base, i, j) / base.speed;
    t[j * n + i] = spec_distance(base, j, i) / base.speed;
  }
  for (const SlowEdge& s : state.slower) {
    refs.existing_edge(s.edge);
    const auto i = static_cast<std::size_t>(refs.node(s.edge.from, s.edge.path));
    const auto j = static_cast<std::size_t>(refs.node(s.edge.to, s.edge.path));
    // An overflow to infinity would make an edge already flown unusable (the stitched route
    // then broke the mission: an internal error, and a service mission answering 500 for good).
    bool overflow = false;
    for (const std::size_t at : {i * n + j, j * n + i}) {
      const bool finite = std::isfinite(t[at]);
      t[at] *= s.factor;
      overflow = overflow || (finite && !std::isfinite(t[at]));
    }
    if (overflow) {
      fail(state.source, s.edge.path,
           fmt::format("slowing edge \"{}\"-\"{}\" by a factor of {} makes its transit time "
                       "infinite",
                       s.edge.from, s.edge.to, s.factor));
    }
  }
  return t;
}

// Stage 1: the mission as it is now (additions, changes, slower edges, new goal and budget).
std::shared_ptr<const Mission> updated_mission(const Mission& mission, const MissionState& state,
                                               Refs& refs) {
  const std::string& src = state.source;
  edit_tasks(mission, state, refs);
  std::optional<NodeIndex> destination;
  if (state.destination) destination = refs.node(*state.destination, "$.destination");
  std::optional<double> time_available;
  if (state.time_available) time_available = *state.time_available;
  if (state.time_remaining)
    time_available =
        budget_from_remaining(state.elapsed, *state.time_remaining, src, "$.time_remaining");
  std::optional<std::vector<double>> times = edited_transit_times(mission, state, refs);
  for (const EdgeRef& e : state.closed) refs.existing_edge(e);
  for (const TaskRef& r : state.done) refs.slot(r);
  for (const TaskRef& r : state.cancelled) refs.slot(r);

  const bool unchanged = state.added.empty() && state.changed.empty() && state.slower.empty() &&
                         !state.destination && !state.time_available && !state.time_remaining;
  if (unchanged) {
    // Nothing changed the mission itself: refer to it (the common case underway).
    return std::shared_ptr<const Mission>(&mission, [](const Mission*) {});
  }
  if (refs.new_edges.empty()) {
    MissionEdit edit;
    edit.destination = destination;
    edit.time_available = time_available;
    edit.transit_time_matrix = std::move(times);
    edit.edge_tasks = refs.edge_tasks;
    edit.waypoint_tasks = refs.waypoint_tasks;
    return std::make_shared<const Mission>(mission, edit);
  }
  // New edges: the one case that needs the spec edited and validated in full.
  MissionSpec up = mission.spec();
  for (const auto& [k, t] : refs.edge_tasks) up.edges[static_cast<std::size_t>(k)].task = t;
  for (const auto& [i, t] : refs.waypoint_tasks) up.waypoints[static_cast<std::size_t>(i)].task = t;
  for (const NewEdge& x : refs.new_edges)
    up.edges.push_back(EdgeSpec{mission.waypoint(x.a).id, mission.waypoint(x.b).id, x.task});
  if (destination) up.destination = mission.waypoint(*destination).id;
  if (time_available) up.time_available = *time_available;
  if (times) up.transit_time_matrix = std::move(times);
  return std::make_shared<const Mission>(std::move(up));
}

// Stage 2a: the route flown so far up to the current waypoint, from the state's `visited`,
// else from the previous route, else the start alone. `here` is the current waypoint.
Route flown_prefix(const Mission& mission, const Mission& m, const MissionState& state,
                   const std::optional<Route>& previous, Refs& refs, NodeIndex here,
                   const std::string& here_path) {
  const std::string& src = state.source;
  Route prefix;
  if (!state.visited.empty()) {
    for (std::size_t k = 0; k < state.visited.size(); ++k) {
      NodeIndex v = mission.find(state.visited[k]);
      if (v < 0) v = refs.node(state.visited[k], visited_path(state, k));  // throws
      prefix.nodes.push_back(v);
    }
    if (prefix.nodes.back() != here) {
      fail(src, here_path,
           fmt::format("\"{}\" is not the last visited waypoint \"{}\"", m.waypoint(here).id,
                       state.visited.back()));
    }
  } else if (previous) {
    std::optional<std::size_t> p;
    for (std::size_t k = 0; k < previous->nodes.size() && !p; ++k) {
      if (previous->nodes[k] == here) p = k;
    }
    if (!p) {
      fail(src, "$.visited",
           fmt::format("missing, and the current waypoint \"{}\" is not on the previous "
                       "route, so the executed part is unknown",
                       m.waypoint(here).id));
    }
    prefix.nodes.assign(previous->nodes.begin(),
                        previous->nodes.begin() + static_cast<std::ptrdiff_t>(*p + 1));
    if (!previous->transit.empty()) {
      prefix.transit.assign(previous->transit.begin(),
                            previous->transit.begin() + static_cast<std::ptrdiff_t>(*p));
    }
  } else if (here == mission.start()) {
    prefix.nodes = {here};
  } else {
    fail(src, "$.visited",
         "required when the vehicle is not at the start and no previous route is given");
  }
  if (prefix.nodes.front() != mission.start()) {
    fail(src, "$.visited[0]",
         fmt::format("must be the mission start \"{}\", got \"{}\"", mission.spec().start,
                     m.waypoint(prefix.nodes.front()).id));
  }
  return prefix;
}

// Stage 2: the executed part (the prefix flown, where the vehicle is, the time it has left).
void resolve_executed_part(const Mission& mission, const MissionState& state,
                           const std::optional<Route>& previous, Refs& refs, ResolvedState& out) {
  const std::string& src = state.source;
  const Mission& m = *out.updated;
  NodeIndex here = mission.start();
  std::string here_path = "$.position";
  if (state.at) {
    here = refs.node(*state.at, "$.position.at");
    here_path = "$.position.at";
  } else if (state.on_edge) {
    here = refs.node(state.on_edge->from, state.on_edge->path + ".from");
    here_path = state.on_edge->path + ".from";
  } else if (!state.visited.empty()) {
    here = refs.node(state.visited.back(), visited_path(state, state.visited.size() - 1));
  }
  Route& prefix = out.prefix;
  prefix = flown_prefix(mission, m, state, previous, refs, here, here_path);
  std::vector<char> seen(mission.size(), 0);
  auto visit = [&](std::size_t k, auto&& path) {
    const NodeIndex v = prefix.nodes[k];
    const bool closing = k > 0 && v == prefix.nodes.front() && mission.closed_tour();
    if (k > 0 && !m.has_edge(prefix.nodes[k - 1], v)) {
      fail(src, path(),
           fmt::format("no edge \"{}\"-\"{}\" in the mission", m.waypoint(prefix.nodes[k - 1]).id,
                       m.waypoint(v).id));
    }
    if (seen[static_cast<std::size_t>(v)] && !closing) {
      fail(src, path(), fmt::format("waypoint \"{}\" visited twice", m.waypoint(v).id));
    }
    seen[static_cast<std::size_t>(v)] = 1;
  };
  for (std::size_t k = 0; k < prefix.nodes.size(); ++k)
    visit(k, [&, k] { return visited_path(state, k); });
  out.elapsed_at_current = state.elapsed;
  if (state.on_edge) {
    const NodeIndex to = refs.node(state.on_edge->to, state.on_edge->path + ".to");
    if (!m.has_edge(here, to)) {
      fail(src, state.on_edge->path,
           fmt::format("no edge \"{}\"-\"{}\" in the mission", m.waypoint(here).id,
                       m.waypoint(to).id));
    }
    out.elapsed_at_current += (1.0 - state.on_edge->fraction) * m.leg_time(here, to);
    prefix.nodes.push_back(to);
    if (!prefix.transit.empty()) prefix.transit.push_back(0);
    visit(prefix.nodes.size() - 1, [&] { return state.on_edge->path + ".to"; });
    here = to;
  }
  out.current = here;
  out.time_left = m.time_available() - out.elapsed_at_current;
  out.finished = prefix.nodes.size() > 1 && here == m.destination();
  const bool closing_allowed = m.closed_tour() && m.destination() == prefix.nodes.front();
  if (!out.finished && seen[static_cast<std::size_t>(m.destination())] && !closing_allowed) {
    fail(src, "$.destination",
         fmt::format("\"{}\" has already been visited", m.waypoint(m.destination()).id));
  }
}

// Stage 3: what is left to plan: the updated mission edited again (its edge indices are
// those of the slots: the mission's edges, then the new ones).
std::shared_ptr<const Mission> residual_mission(const MissionState& state, Refs& refs,
                                                const ResolvedState& out) {
  const Mission& m = *out.updated;
  const std::size_t n = m.size();
  const NodeIndex here = out.current;
  const Route& prefix = out.prefix;
  MissionEdit r;
  r.name = m.name() + " (residual)";
  r.start = out.finished ? m.destination() : here;
  r.time_available = std::max(out.time_left, 1e-9);
  // Done and cancelled tasks earn nothing more; their edges stay, as transit.
  auto drop_task = [&](const TaskRef& t) {
    const Slot s = refs.slot(t, false);
    if (s.edge)
      r.edge_tasks.emplace_back(static_cast<EdgeIndex>(s.index), std::nullopt);
    else
      r.waypoint_tasks.emplace_back(static_cast<NodeIndex>(s.index), std::nullopt);
  };
  for (const TaskRef& t : state.done) drop_task(t);
  for (const TaskRef& t : state.cancelled) drop_task(t);
  if (m.waypoint(here).task) r.waypoint_tasks.emplace_back(here, std::nullopt);  // on arrival
  std::vector<char>& removed = r.removed_edges;
  removed.assign(m.edges().size(), 0);
  for (const EdgeRef& e : state.closed) removed[refs.existing_edge(e)] = 1;
  // Edges flown already go too (the destination keeps its others: a closed tour's return).
  for (std::size_t k = 1; k < prefix.nodes.size(); ++k) {
    const EdgeIndex e = m.edge_index(prefix.nodes[k - 1], prefix.nodes[k]);
    if (e != kNoEdge) removed[static_cast<std::size_t>(e)] = 1;
  }
  std::vector<char> cut(n, 0);
  for (const NodeIndex v : prefix.nodes) cut[static_cast<std::size_t>(v)] = 1;
  cut[static_cast<std::size_t>(here)] = 0;
  cut[static_cast<std::size_t>(m.destination())] = 0;
  const auto& edges = m.edges();
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (cut[static_cast<std::size_t>(edges[k].a)] || cut[static_cast<std::size_t>(edges[k].b)])
      removed[k] = 1;
  }
  if (std::all_of(removed.begin(), removed.end(), [](char x) { return x != 0; })) {
    // Nothing is left to travel, but a Mission needs an edge: keep one the vehicle cannot
    // make (+infinity both ways), so that the residual has no route and reports why.
    removed[0] = 0;
    std::vector<double> t = m.transit_time_matrix().data();
    const auto a = static_cast<std::size_t>(edges[0].a);
    const auto b = static_cast<std::size_t>(edges[0].b);
    t[a * n + b] = kInfinity;
    t[b * n + a] = kInfinity;
    r.transit_time_matrix = std::move(t);
  }
  return std::make_shared<const Mission>(m, r);
}

}  // namespace

ResolvedState resolve_state(const Mission& mission, const MissionState& state,
                            const std::optional<Route>& previous) {
  using Clock = std::chrono::steady_clock;
  auto lap = [t = Clock::now()]() mutable {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  };
  Refs refs(mission, state.source);
  ResolvedState out;
  out.updated = updated_mission(mission, state, refs);
  out.phases.update = lap();
  resolve_executed_part(mission, state, previous, refs, out);
  out.phases.prefix = lap();
  out.residual = residual_mission(state, refs, out);
  out.phases.residual = lap();
  return out;
}

}  // namespace auvplan
