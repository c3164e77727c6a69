// Turns a mission state into the updated mission, the executed prefix and the residual
// mission (the semantics are documented in docs/replanning.md).

#include <fmt/format.h>

#include <cmath>
#include <unordered_map>

#include "auvplan/model/errors.hpp"
#include "auvplan/replan/replan.hpp"

namespace auvplan {
namespace {

std::uint64_t pair_key(NodeIndex a, NodeIndex b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32U) | hi;
}

// Index of a spec's edges and tasks by waypoint pair / task id (the spec is edited in place,
// so this holds positions, not pointers).
class SpecIndex {
 public:
  SpecIndex(const MissionSpec& spec, const Mission& mission, const std::string& source)
      : mission_(mission), source_(source) {
    for (std::size_t k = 0; k < spec.edges.size(); ++k) add_edge(spec, k);
    for (std::size_t i = 0; i < spec.waypoints.size(); ++i) {
      const auto& t = spec.waypoints[i].task;
      if (t && !t->id.empty()) task_waypoint_[t->id] = static_cast<NodeIndex>(i);
    }
  }

  void add_edge(const MissionSpec& spec, std::size_t k) {
    const auto& e = spec.edges[k];
    const auto [a, b] = ends(spec, k);
    edge_[pair_key(a, b)] = k;
    if (e.task && !e.task->id.empty()) task_edge_[e.task->id] = k;
  }

  /// Waypoint indices of spec edge k: the mission's own edges are in spec order, so only
  /// edges added by the state need a lookup by id.
  std::pair<NodeIndex, NodeIndex> ends(const MissionSpec& spec, std::size_t k) const {
    if (k < mission_.edges().size()) {
      const Edge& e = mission_.edge(static_cast<EdgeIndex>(k));
      return {e.a, e.b};
    }
    return {mission_.find(spec.edges[k].from), mission_.find(spec.edges[k].to)};
  }

  NodeIndex node(const std::string& id, const std::string& path) const {
    const NodeIndex i = mission_.find(id);
    if (i < 0) {
      throw InputError(
          source_, path,
          fmt::format("unknown waypoint \"{}\" in mission \"{}\"", id, mission_.name()));
    }
    return i;
  }

  /// Position of edge {a, b} in the spec's edge list, or -1.
  std::ptrdiff_t edge(NodeIndex a, NodeIndex b) const {
    const auto it = edge_.find(pair_key(a, b));
    return it == edge_.end() ? -1 : static_cast<std::ptrdiff_t>(it->second);
  }

  std::size_t existing_edge(const EdgeRef& r) const {
    const auto k = edge(node(r.from, r.path), node(r.to, r.path));
    if (k < 0) {
      throw InputError(source_, r.path,
                       fmt::format("no edge \"{}\"-\"{}\" in the mission", r.from, r.to));
    }
    return static_cast<std::size_t>(k);
  }

  bool task_id_taken(const std::string& id) const {
    return task_edge_.count(id) != 0 || task_waypoint_.count(id) != 0;
  }

  /// The task slot a reference names; InputError when it names no task.
  std::optional<TaskSpec>& slot(MissionSpec& spec, const TaskRef& r,
                                bool must_have_task = true) const {
    std::optional<TaskSpec>* s = nullptr;
    std::string what;
    switch (r.kind) {
      case TaskRef::Kind::TaskId: {
        if (const auto it = task_edge_.find(r.id); it != task_edge_.end()) {
          s = &spec.edges[it->second].task;
        } else if (const auto jt = task_waypoint_.find(r.id); jt != task_waypoint_.end()) {
          s = &spec.waypoints[static_cast<std::size_t>(jt->second)].task;
        }
        what = fmt::format("no task with id \"{}\" in the mission", r.id);
        break;
      }
      case TaskRef::Kind::Edge:
        s = &spec.edges[existing_edge(EdgeRef{r.from, r.to, r.path})].task;
        what = fmt::format("edge \"{}\"-\"{}\" has no task", r.from, r.to);
        break;
      case TaskRef::Kind::Waypoint:
        s = &spec.waypoints[static_cast<std::size_t>(node(r.id, r.path))].task;
        what = fmt::format("waypoint \"{}\" has no task", r.id);
        break;
    }
    if (s == nullptr || (must_have_task && !s->has_value()))
      throw InputError(source_, r.path, what);
    return *s;
  }

 private:
  const Mission& mission_;
  const std::string& source_;
  std::unordered_map<std::uint64_t, std::size_t> edge_;
  std::unordered_map<std::string, std::size_t> task_edge_;
  std::unordered_map<std::string, NodeIndex> task_waypoint_;
};

void check_task_values(const TaskSpec& t, const std::string& source, const std::string& path) {
  if (!(t.priority >= 0.0))
    throw InputError(source, path + ".priority", fmt::format("must be >= 0, got {}", t.priority));
  if (!(t.risk > 0.0 && t.risk <= 100.0)) {
    throw InputError(source, path + ".risk", fmt::format("must be in (0, 100], got {}", t.risk));
  }
  if (!(t.duration >= 0.0))
    throw InputError(source, path + ".duration", fmt::format("must be >= 0, got {}", t.duration));
}

double spec_distance(const MissionSpec& spec, std::size_t u, std::size_t v) {
  const std::size_t n = spec.waypoints.size();
  if (spec.distance_matrix) return (*spec.distance_matrix)[u * n + v];
  const auto& p = spec.waypoints[u];
  const auto& q = spec.waypoints[v];
  return std::sqrt((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) +
                   (q.z - p.z) * (q.z - p.z));
}

}  // namespace

ResolvedState resolve_state(const Mission& mission, const MissionState& state,
                            const std::optional<Route>& previous) {
  const std::string& src = state.source;
  auto fail = [&](const std::string& path, const std::string& problem) -> void {
    throw InputError(src, path, problem);
  };
  const std::size_t n = mission.size();
  MissionSpec up = mission.spec();
  SpecIndex index(up, mission, src);

  // 1. The mission as it is now (additions, changes, slower edges, new goal and budget).
  std::vector<std::size_t> new_edges;
  for (std::size_t k = 0; k < state.added.size(); ++k) {
    const AddedTask& a = state.added[k];
    const NodeIndex i = index.node(a.edge.from, a.edge.path);
    const NodeIndex j = index.node(a.edge.to, a.edge.path);
    const std::string tpath = fmt::format("$.added[{}].task", k);
    check_task_values(a.task, src, tpath);
    if (!a.task.id.empty() && index.task_id_taken(a.task.id)) {
      fail(tpath + ".id", fmt::format("task id \"{}\" is already used", a.task.id));
    }
    const auto e = index.edge(i, j);
    if (e >= 0) {
      auto& slot = up.edges[static_cast<std::size_t>(e)].task;
      if (slot)
        fail(a.edge.path, fmt::format("edge \"{}\"-\"{}\" already has a task; use \"changed\"",
                                      a.edge.from, a.edge.to));
      slot = a.task;
      index.add_edge(up, static_cast<std::size_t>(e));
    } else {
      up.edges.push_back(EdgeSpec{mission.waypoint(i).id, mission.waypoint(j).id, a.task});
      new_edges.push_back(up.edges.size() - 1);
      index.add_edge(up, up.edges.size() - 1);
    }
  }
  for (const TaskChange& c : state.changed) {
    auto& slot = index.slot(up, c.task);
    if (c.priority) slot->priority = *c.priority;
    if (c.risk) slot->risk = *c.risk;
    if (c.duration) slot->duration = *c.duration;
    check_task_values(*slot, src, c.task.path);
  }
  if (state.destination)
    up.destination = mission.waypoint(index.node(*state.destination, "$.destination")).id;
  if (state.time_available) up.time_available = *state.time_available;
  if (state.time_remaining)
    up.time_available = std::max(state.elapsed + *state.time_remaining, 1e-9);
  if (!state.slower.empty() || (up.transit_time_matrix && !new_edges.empty())) {
    // Slow edges become a directed transit-time matrix (the model's hook for currents).
    std::vector<double> t(n * n, kInfinity);
    for (std::size_t k = 0; k < up.edges.size(); ++k) {
      const auto [a, b] = index.ends(up, k);
      const auto i = static_cast<std::size_t>(a);
      const auto j = static_cast<std::size_t>(b);
      for (const auto& [u, v] : {std::pair{i, j}, std::pair{j, i}}) {
        const auto ui = static_cast<NodeIndex>(u);
        const auto vi = static_cast<NodeIndex>(v);
        t[u * n + v] = mission.has_edge(ui, vi) ? mission.transit_time(ui, vi)
                                                : spec_distance(up, u, v) / up.speed;
      }
    }
    for (const SlowEdge& s : state.slower) {
      index.existing_edge(s.edge);
      const auto i = static_cast<std::size_t>(index.node(s.edge.from, s.edge.path));
      const auto j = static_cast<std::size_t>(index.node(s.edge.to, s.edge.path));
      t[i * n + j] *= s.factor;
      t[j * n + i] *= s.factor;
    }
    up.transit_time_matrix = std::move(t);
  }
  for (const EdgeRef& e : state.closed) index.existing_edge(e);
  for (const TaskRef& r : state.done) index.slot(up, r);
  for (const TaskRef& r : state.cancelled) index.slot(up, r);

  ResolvedState out;
  const bool unchanged = state.added.empty() && state.changed.empty() && state.slower.empty() &&
                         !state.destination && !state.time_available && !state.time_remaining;
  // Nothing changed the mission itself: refer to it rather than validating a copy (the
  // common case underway; saves a Mission construction per re-plan).
  out.updated = unchanged ? std::shared_ptr<const Mission>(&mission, [](const Mission*) {})
                          : std::make_shared<const Mission>(up);
  const Mission& m = *out.updated;

  // 2. The executed part.
  NodeIndex here = mission.start();
  std::string here_path = "$.position";
  if (state.at) {
    here = index.node(*state.at, "$.position.at");
    here_path = "$.position.at";
  } else if (state.on_edge) {
    here = index.node(state.on_edge->from, state.on_edge->path + ".from");
    here_path = state.on_edge->path + ".from";
  } else if (!state.visited.empty()) {
    here = index.node(state.visited.back(), fmt::format("$.visited[{}]", state.visited.size() - 1));
  }
  Route& prefix = out.prefix;
  if (!state.visited.empty()) {
    for (std::size_t k = 0; k < state.visited.size(); ++k) {
      prefix.nodes.push_back(index.node(state.visited[k], fmt::format("$.visited[{}]", k)));
    }
    if (prefix.nodes.back() != here) {
      fail(here_path, fmt::format("\"{}\" is not the last visited waypoint \"{}\"",
                                  m.waypoint(here).id, state.visited.back()));
    }
  } else if (previous) {
    std::optional<std::size_t> p;
    for (std::size_t k = 0; k < previous->nodes.size() && !p; ++k) {
      if (previous->nodes[k] == here) p = k;
    }
    if (!p) {
      fail("$.visited",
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
    fail("$.visited",
         "required when the vehicle is not at the start and no previous route is given");
  }
  if (prefix.nodes.front() != mission.start()) {
    fail("$.visited[0]", fmt::format("must be the mission start \"{}\", got \"{}\"",
                                     mission.spec().start, m.waypoint(prefix.nodes.front()).id));
  }
  std::vector<char> seen(n, 0);
  auto visit = [&](std::size_t k, const std::string& path) {
    const NodeIndex v = prefix.nodes[k];
    const bool closing = k > 0 && v == prefix.nodes.front() && mission.closed_tour();
    if (k > 0 && !m.has_edge(prefix.nodes[k - 1], v)) {
      fail(path, fmt::format("no edge \"{}\"-\"{}\" in the mission",
                             m.waypoint(prefix.nodes[k - 1]).id, m.waypoint(v).id));
    }
    if (seen[static_cast<std::size_t>(v)] && !closing) {
      fail(path, fmt::format("waypoint \"{}\" visited twice", m.waypoint(v).id));
    }
    seen[static_cast<std::size_t>(v)] = 1;
  };
  for (std::size_t k = 0; k < prefix.nodes.size(); ++k) visit(k, fmt::format("$.visited[{}]", k));
  out.elapsed_at_current = state.elapsed;
  if (state.on_edge) {
    const NodeIndex to = index.node(state.on_edge->to, state.on_edge->path + ".to");
    if (!m.has_edge(here, to)) {
      fail(state.on_edge->path, fmt::format("no edge \"{}\"-\"{}\" in the mission",
                                            m.waypoint(here).id, m.waypoint(to).id));
    }
    out.elapsed_at_current += (1.0 - state.on_edge->fraction) * m.leg_time(here, to);
    prefix.nodes.push_back(to);
    if (!prefix.transit.empty()) prefix.transit.push_back(0);
    visit(prefix.nodes.size() - 1, state.on_edge->path + ".to");
    here = to;
  }
  out.current = here;
  out.time_left = m.time_available() - out.elapsed_at_current;
  out.finished = prefix.nodes.size() > 1 && here == m.destination();
  const bool closing_allowed = m.closed_tour() && m.destination() == prefix.nodes.front();
  if (!out.finished && seen[static_cast<std::size_t>(m.destination())] && !closing_allowed) {
    fail("$.destination",
         fmt::format("\"{}\" has already been visited", m.waypoint(m.destination()).id));
  }

  // 3. What is left to plan.
  MissionSpec r = up;
  r.name = up.name + " (residual)";
  r.start = m.waypoint(here).id;
  r.time_available = std::max(out.time_left, 1e-9);
  // Done and cancelled tasks earn nothing more; their edges stay, as transit.
  for (const TaskRef& t : state.done) index.slot(r, t, false).reset();
  for (const TaskRef& t : state.cancelled) index.slot(r, t, false).reset();
  r.waypoints[static_cast<std::size_t>(here)].task.reset();  // done on arrival
  std::vector<char> closed(r.edges.size(), 0);
  for (const EdgeRef& e : state.closed) closed[index.existing_edge(e)] = 1;
  // Edges flown already go too (the destination keeps its others: a closed tour's return).
  for (std::size_t k = 1; k < prefix.nodes.size(); ++k) {
    const auto e = index.edge(prefix.nodes[k - 1], prefix.nodes[k]);
    if (e >= 0) closed[static_cast<std::size_t>(e)] = 1;
  }
  std::vector<char> cut(n, 0);
  for (const NodeIndex v : prefix.nodes) cut[static_cast<std::size_t>(v)] = 1;
  cut[static_cast<std::size_t>(here)] = 0;
  cut[static_cast<std::size_t>(m.destination())] = 0;
  std::vector<EdgeSpec> kept;
  kept.reserve(r.edges.size());
  for (std::size_t k = 0; k < r.edges.size(); ++k) {
    const auto [a, b] = index.ends(r, k);
    const auto i = static_cast<std::size_t>(a);
    const auto j = static_cast<std::size_t>(b);
    if (closed[k] || cut[i] || cut[j]) continue;
    kept.push_back(std::move(r.edges[k]));
  }
  r.edges = std::move(kept);
  if (out.finished) r.start = r.destination;
  out.residual = std::make_shared<const Mission>(std::move(r));
  return out;
}

}  // namespace auvplan
