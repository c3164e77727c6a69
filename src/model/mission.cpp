#include "auvplan/model/mission.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string_view>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

std::string fmt_number(double v) { return fmt::format("{}", v); }

// Where a value sits in the input. Turned into a string only when a check fails: a mission
// of 500k edges must not format 500k JSON paths just to be validated (re-planning builds a
// Mission per request).
class Where {
 public:
  Where(const char* fixed) : base_(fixed) {}         // NOLINT: implicit by design
  Where(const std::string& fixed) : base_(fixed) {}  // NOLINT: implicit by design
  Where(std::string_view base, std::size_t index) : base_(base), index_(index) {}

  Where operator/(std::string_view part) const {
    Where w = *this;
    if (w.count_ < w.parts_.size()) w.parts_[w.count_++] = part;
    return w;
  }

  std::string str() const {
    std::string out(base_);
    if (index_ != kNoIndex) out += fmt::format("[{}]", index_);
    for (std::size_t k = 0; k < count_; ++k) out += parts_[k];
    return out;
  }

 private:
  static constexpr std::size_t kNoIndex = static_cast<std::size_t>(-1);
  std::string_view base_;
  std::size_t index_ = kNoIndex;
  std::array<std::string_view, 3> parts_{};
  std::size_t count_ = 0;
};

// A set of task ids seen so far, by view into the spec (which outlives it): open addressing,
// no allocation per id (a G2 mission has thousands of tasks and is built per re-plan).
class IdSet {
 public:
  /// False when `id` was already in the set.
  bool insert(std::string_view id) {
    if (2 * (count_ + 1) > slots_.size()) grow();
    if (place(id)) {
      ++count_;
      return true;
    }
    return false;
  }

 private:
  bool place(std::string_view id) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t k = std::hash<std::string_view>{}(id)&mask;; k = (k + 1) & mask) {
      if (!used_[k]) {
        used_[k] = 1;
        slots_[k] = id;
        return true;
      }
      if (slots_[k] == id) return false;
    }
  }
  void grow() {
    std::vector<std::string_view> old;
    old.reserve(count_);
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      if (used_[k]) old.push_back(slots_[k]);
    }
    const std::size_t size = std::max<std::size_t>(64, 2 * slots_.size());
    slots_.assign(size, {});
    used_.assign(size, 0);
    for (const auto id : old) place(id);
  }

  std::vector<std::string_view> slots_;
  std::vector<char> used_;
  std::size_t count_ = 0;
};

class Checker {
 public:
  explicit Checker(const MissionSpec& spec) : spec_(spec) {}

  [[noreturn]] void fail(const Where& path, const std::string& problem) const {
    throw InputError(spec_.source, path.str(), problem);
  }

  void finite(double v, const Where& path) const {
    if (!std::isfinite(v)) fail(path, "must be a finite number, got " + fmt_number(v));
  }

  void positive(double v, const Where& path) const {
    finite(v, path);
    if (!(v > 0.0)) fail(path, "must be > 0, got " + fmt_number(v));
  }

  void task(const TaskSpec& t, const Where& path) const {
    if (auto p = task_problem(t)) fail(path / p->path, p->problem);
  }

 private:
  const MissionSpec& spec_;
};

// Which entry of a MissionEdit (if any) replaces each parent edge's and waypoint's task:
// the last one given; -1: none.
struct EditSlots {
  std::vector<std::int32_t> edge;
  std::vector<std::int32_t> node;
};

bool in_range(std::int64_t i, std::size_t size) {
  return i >= 0 && static_cast<std::size_t>(i) < size;
}

EditSlots edit_slots(std::size_t waypoints, std::size_t parent_edges, const MissionEdit& edit) {
  if (!edit.removed_edges.empty() && edit.removed_edges.size() != parent_edges) {
    throw InternalError(fmt::format("MissionEdit: {} removal flags for {} edges",
                                    edit.removed_edges.size(), parent_edges));
  }
  EditSlots slots{std::vector<std::int32_t>(parent_edges, -1),
                  std::vector<std::int32_t>(waypoints, -1)};
  for (std::size_t q = 0; q < edit.edge_tasks.size(); ++q) {
    const EdgeIndex e = edit.edge_tasks[q].first;
    if (!in_range(e, parent_edges)) {
      throw InternalError(fmt::format("MissionEdit: no edge {} in the parent mission", e));
    }
    slots.edge[static_cast<std::size_t>(e)] = static_cast<std::int32_t>(q);
  }
  for (std::size_t q = 0; q < edit.waypoint_tasks.size(); ++q) {
    const NodeIndex i = edit.waypoint_tasks[q].first;
    if (!in_range(i, waypoints)) {
      throw InternalError(fmt::format("MissionEdit: no waypoint {} in the parent mission", i));
    }
    slots.node[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(q);
  }
  return slots;
}

bool edge_removed(const MissionEdit& edit, std::size_t k) {
  return !edit.removed_edges.empty() && edit.removed_edges[k] != 0;
}

// The edited spec: the parent's copied, with the edit's tasks, removals and scalars applied
// (start and destination are set by the caller, which checks them).
MissionSpec edited_spec(const MissionSpec& ps, const MissionEdit& edit, const EditSlots& slots) {
  MissionSpec spec;
  spec.source = ps.source;
  spec.name = edit.name ? *edit.name : ps.name;
  spec.speed = ps.speed;
  spec.time_available = edit.time_available ? *edit.time_available : ps.time_available;
  spec.allow_transit = ps.allow_transit;
  spec.description = ps.description;
  spec.origin = ps.origin;
  spec.environment = ps.environment;
  spec.distance_matrix = ps.distance_matrix;
  spec.transit_time_matrix =
      edit.transit_time_matrix ? edit.transit_time_matrix : ps.transit_time_matrix;
  spec.waypoints_path = ps.waypoints_path;
  spec.edges_path = ps.edges_path;
  spec.waypoints = ps.waypoints;
  for (std::size_t i = 0; i < spec.waypoints.size(); ++i) {
    if (slots.node[i] >= 0) {
      spec.waypoints[i].task = edit.waypoint_tasks[static_cast<std::size_t>(slots.node[i])].second;
    }
  }
  std::size_t kept = 0;
  for (std::size_t k = 0; k < ps.edges.size(); ++k) kept += edge_removed(edit, k) ? 0 : 1;
  spec.edges.reserve(kept);
  for (std::size_t k = 0; k < ps.edges.size(); ++k) {
    if (edge_removed(edit, k)) continue;
    spec.edges.push_back(ps.edges[k]);
    if (slots.edge[k] >= 0) {
      spec.edges.back().task = edit.edge_tasks[static_cast<std::size_t>(slots.edge[k])].second;
    }
  }
  return spec;
}

// Every task id of the spec once at most (a changed task's new id may repeat another).
void check_task_ids_unique(const MissionSpec& spec, const Checker& check) {
  IdSet task_ids;
  for (std::size_t i = 0; i < spec.waypoints.size(); ++i) {
    const auto& t = spec.waypoints[i].task;
    if (t && !t->id.empty() && !task_ids.insert(t->id)) {
      check.fail(Where(spec.waypoints_path, i) / ".task" / ".id",
                 "duplicate task id \"" + t->id + "\"");
    }
  }
  for (std::size_t k = 0; k < spec.edges.size(); ++k) {
    const auto& t = spec.edges[k].task;
    if (t && !t->id.empty() && !task_ids.insert(t->id)) {
      check.fail(Where(spec.edges_path, k) / ".task" / ".id",
                 "duplicate task id \"" + t->id + "\"");
    }
  }
}

}  // namespace

std::optional<TaskProblem> task_problem(const TaskSpec& t) {
  auto finite = [](double v) -> std::optional<std::string> {
    if (std::isfinite(v)) return std::nullopt;
    return "must be a finite number, got " + fmt_number(v);
  };
  if (auto p = finite(t.priority)) return TaskProblem{".priority", *p};
  if (t.priority < 0.0)
    return TaskProblem{".priority", "must be >= 0, got " + fmt_number(t.priority)};
  if (auto p = finite(t.risk)) return TaskProblem{".risk", *p};
  if (!(t.risk > 0.0 && t.risk <= 100.0))
    return TaskProblem{".risk", "must be a percentage in (0, 100], got " + fmt_number(t.risk)};
  if (const double weight = t.priority / t.risk; !(weight <= kMaxTaskWeight)) {
    return TaskProblem{
        ".priority",
        fmt::format("priority / risk = {} exceeds {} (priority {}, risk {})", fmt_number(weight),
                    fmt_number(kMaxTaskWeight), fmt_number(t.priority), fmt_number(t.risk))};
  }
  if (auto p = finite(t.duration)) return TaskProblem{".duration", *p};
  if (t.duration < 0.0)
    return TaskProblem{".duration", "must be >= 0 seconds, got " + fmt_number(t.duration)};
  return std::nullopt;
}

Mission::Mission(MissionSpec spec) : spec_(std::move(spec)) {
  const Checker check(spec_);
  check.positive(spec_.speed, "$.vehicle.speed");
  check.positive(spec_.time_available, "$.time_available");

  const std::size_t n = spec_.waypoints.size();
  if (n == 0) check.fail(spec_.waypoints_path, "a mission needs at least one waypoint");
  if (n > kMaxWaypoints) {
    check.fail(spec_.waypoints_path,
               fmt::format("{} waypoints, at most {} are supported (dense n x n matrices)", n,
                           kMaxWaypoints));
  }
  if (spec_.edges.empty()) {
    check.fail(spec_.edges_path, "a mission needs at least one edge (no route is possible)");
  }

  IdSet task_ids;
  auto note_task_id = [&](const TaskSpec& t, const Where& path) {
    if (!t.id.empty() && !task_ids.insert(t.id)) {
      check.fail(path / ".id", "duplicate task id \"" + t.id + "\"");
    }
  };

  index_of_.reserve(n);
  node_weight_.assign(n, 0.0);
  node_time_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& w = spec_.waypoints[i];
    const Where path(spec_.waypoints_path, i);
    if (w.id.empty()) check.fail(path / ".id", "must be a non-empty string or an integer");
    if (const auto [it, fresh] = index_of_.emplace(w.id, static_cast<NodeIndex>(i)); !fresh) {
      // 1 and "1" are the same id: integers are kept as their decimal text.
      check.fail(path / ".id", fmt::format("duplicate waypoint id \"{}\" (also {}[{}])", w.id,
                                           spec_.waypoints_path, it->second));
    }
    check.finite(w.x, path / ".x");
    check.finite(w.y, path / ".y");
    check.finite(w.z, path / ".z");
    if (w.task) {
      check.task(*w.task, path / ".task");
      note_task_id(*w.task, path / ".task");
      node_weight_[i] = w.task->priority / w.task->risk;
      node_time_[i] = w.task->duration;
      has_node_profits_ = true;
    }
  }

  auto lookup = [&](const std::string& id, const Where& path) {
    const NodeIndex k = find(id);
    if (k < 0) check.fail(path, "unknown waypoint id \"" + id + "\"");
    return k;
  };
  start_ = lookup(spec_.start, "$.start");
  destination_ = lookup(spec_.destination, "$.destination");

  if (spec_.distance_matrix && spec_.distance_matrix->size() != n * n) {
    check.fail("distance_matrix", fmt::format("has {} entries, expected {} x {}",
                                              spec_.distance_matrix->size(), n, n));
  }
  if (spec_.transit_time_matrix && spec_.transit_time_matrix->size() != n * n) {
    check.fail("transit_time_matrix", fmt::format("has {} entries, expected {} x {}",
                                                  spec_.transit_time_matrix->size(), n, n));
  }

  edge_id_ = Matrix<EdgeIndex>(n, n, kNoEdge);
  leg_time_ = Matrix<double>(n, n, kInfinity);
  transit_time_ = Matrix<double>(n, n, kInfinity);
  weight_ = Matrix<double>(n, n, 0.0);
  edges_.reserve(spec_.edges.size());
  std::vector<std::int32_t> degree(n, 0);

  // Edge lists usually come grouped by their first end: look it up once per group.
  std::string_view last_from;
  NodeIndex last_i = -1;
  for (std::size_t k = 0; k < spec_.edges.size(); ++k) {
    const auto& es = spec_.edges[k];
    const Where path(spec_.edges_path, k);
    if (last_i < 0 || es.from != last_from) {
      last_i = lookup(es.from, path / ".from");
      last_from = es.from;
    }
    const NodeIndex i = last_i;
    const NodeIndex j = lookup(es.to, path / ".to");
    if (i == j) check.fail(path, "self-loop on waypoint \"" + es.from + "\"");
    if (edge_id_(idx(i), idx(j)) != kNoEdge) {
      // Edges are undirected: a-b and b-a are the same edge.
      check.fail(path,
                 fmt::format("duplicate edge \"{}\"-\"{}\" (also {}[{}]; edges are undirected)",
                             es.from, es.to, spec_.edges_path, edge_id_(idx(i), idx(j))));
    }
    Edge e;
    e.a = std::min(i, j);
    e.b = std::max(i, j);
    if (spec_.distance_matrix) {
      e.distance = (*spec_.distance_matrix)[idx(i) * n + idx(j)];
      if (!std::isfinite(e.distance) || e.distance < 0.0) {
        check.fail(path, "distance must be finite and >= 0, got " + fmt_number(e.distance));
      }
    } else {
      const auto& p = spec_.waypoints[idx(i)];
      const auto& q = spec_.waypoints[idx(j)];
      e.distance = std::sqrt((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) +
                             (q.z - p.z) * (q.z - p.z));
      if (!std::isfinite(e.distance)) {
        check.fail(path, fmt::format("the distance \"{}\"-\"{}\" overflows (coordinates too large)",
                                     es.from, es.to));
      }
    }
    if (es.task) {
      check.task(*es.task, path / ".task");
      note_task_id(*es.task, path / ".task");
      e.has_task = true;
      e.task = *es.task;
      e.weight = es.task->priority / es.task->risk;
      has_edge_tasks_ = true;
    }
    const auto id = static_cast<EdgeIndex>(edges_.size());
    edge_id_(idx(i), idx(j)) = id;
    edge_id_(idx(j), idx(i)) = id;
    for (const auto& [u, v] : {std::pair{i, j}, std::pair{j, i}}) {
      double transit = e.distance / spec_.speed;
      if (spec_.transit_time_matrix) {
        transit = (*spec_.transit_time_matrix)[idx(u) * n + idx(v)];
        if (std::isnan(transit) || transit < 0.0) {
          check.fail(path, "transit time must be >= 0 or +inf, got " + fmt_number(transit));
        }
      } else if (!std::isfinite(transit)) {
        check.fail(
            path, fmt::format("the transit time {} m / {} m/s overflows", e.distance, spec_.speed));
      }
      transit_time_(idx(u), idx(v)) = transit;
      leg_time_(idx(u), idx(v)) = transit + (e.has_task ? e.task.duration : 0.0);
      weight_(idx(u), idx(v)) = e.weight;
    }
    ++degree[idx(i)];
    ++degree[idx(j)];
    edges_.push_back(e);
  }

  build_adjacency(degree);
}

Mission::Mission(const Mission& parent, const MissionEdit& edit) {
  const MissionSpec& ps = parent.spec_;
  const std::size_t n = ps.waypoints.size();
  const std::size_t parent_edges = parent.edges_.size();
  const EditSlots slots = edit_slots(n, parent_edges, edit);
  const std::vector<std::int32_t>& edge_edit = slots.edge;
  const std::vector<std::int32_t>& node_edit = slots.node;
  auto removed = [&](std::size_t k) { return edge_removed(edit, k); };
  spec_ = edited_spec(ps, edit, slots);
  const std::size_t kept = spec_.edges.size();

  // Checks of what the edit changed, in the order the full validation makes them.
  const Checker check(spec_);
  if (edit.time_available) check.positive(spec_.time_available, "$.time_available");
  // A changed task with a new id may repeat another one: then all ids are checked again.
  bool new_ids = false;
  index_of_ = parent.index_of_;
  node_weight_ = parent.node_weight_;
  node_time_ = parent.node_time_;
  for (std::size_t i = 0; i < n; ++i) {
    if (node_edit[i] < 0) continue;
    const auto& t = spec_.waypoints[i].task;
    const auto& before = ps.waypoints[i].task;
    node_weight_[i] = 0.0;
    node_time_[i] = 0.0;
    if (!t) continue;
    check.task(*t, Where(spec_.waypoints_path, i) / ".task");
    if (!t->id.empty() && !(before && before->id == t->id)) new_ids = true;
    node_weight_[i] = t->priority / t->risk;
    node_time_[i] = t->duration;
  }
  has_node_profits_ = false;
  for (const auto& w : spec_.waypoints) has_node_profits_ = has_node_profits_ || w.task.has_value();
  start_ = edit.start ? *edit.start : parent.start_;
  destination_ = edit.destination ? *edit.destination : parent.destination_;
  if (!in_range(start_, n)) check.fail("$.start", fmt::format("unknown waypoint index {}", start_));
  if (!in_range(destination_, n)) {
    check.fail("$.destination", fmt::format("unknown waypoint index {}", destination_));
  }
  spec_.start = ps.waypoints[idx(start_)].id;
  spec_.destination = ps.waypoints[idx(destination_)].id;
  if (edit.transit_time_matrix && edit.transit_time_matrix->size() != n * n) {
    check.fail("transit_time_matrix", fmt::format("has {} entries, expected {} x {}",
                                                  edit.transit_time_matrix->size(), n, n));
  }
  if (spec_.edges.empty()) {
    check.fail(spec_.edges_path, "a mission needs at least one edge (no route is possible)");
  }

  edge_id_ = Matrix<EdgeIndex>(n, n, kNoEdge);
  leg_time_ = Matrix<double>(n, n, kInfinity);
  transit_time_ = Matrix<double>(n, n, kInfinity);
  weight_ = Matrix<double>(n, n, 0.0);
  edges_.reserve(kept);
  std::vector<std::int32_t> degree(n, 0);
  const std::vector<double>* times =
      edit.transit_time_matrix ? &*edit.transit_time_matrix : nullptr;
  for (std::size_t k = 0; k < parent_edges; ++k) {
    if (removed(k)) continue;
    const auto id = static_cast<EdgeIndex>(edges_.size());
    const Where path(spec_.edges_path, idx(id));
    Edge e = parent.edges_[k];
    if (edge_edit[k] >= 0) {
      const auto& t = spec_.edges[idx(id)].task;
      const auto& before = ps.edges[k].task;
      e.has_task = t.has_value();
      e.task = t ? *t : TaskSpec{};
      e.weight = 0.0;
      if (t) {
        check.task(*t, path / ".task");
        if (!t->id.empty() && !(before && before->id == t->id)) new_ids = true;
        e.weight = t->priority / t->risk;
      }
    }
    const NodeIndex i = e.a;
    const NodeIndex j = e.b;
    edge_id_(idx(i), idx(j)) = id;
    edge_id_(idx(j), idx(i)) = id;
    for (const auto& [u, v] : {std::pair{i, j}, std::pair{j, i}}) {
      double transit = parent.transit_time_(idx(u), idx(v));
      if (times != nullptr) {
        transit = (*times)[idx(u) * n + idx(v)];
        if (std::isnan(transit) || transit < 0.0) {
          check.fail(path, "transit time must be >= 0 or +inf, got " + fmt_number(transit));
        }
      }
      transit_time_(idx(u), idx(v)) = transit;
      leg_time_(idx(u), idx(v)) = transit + (e.has_task ? e.task.duration : 0.0);
      weight_(idx(u), idx(v)) = e.weight;
    }
    ++degree[idx(i)];
    ++degree[idx(j)];
    has_edge_tasks_ = has_edge_tasks_ || e.has_task;
    edges_.push_back(std::move(e));
  }
  if (new_ids) check_task_ids_unique(spec_, check);
  build_adjacency(degree);
}

void Mission::build_adjacency(const std::vector<std::int32_t>& degree) {
  const std::size_t n = spec_.waypoints.size();
  // Adjacency in CSR form, neighbours ascending (the decoder's tie-break depends on it).
  adjacency_offset_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) adjacency_offset_[i + 1] = adjacency_offset_[i] + degree[i];
  adjacency_.resize(static_cast<std::size_t>(adjacency_offset_[n]));
  std::vector<std::int32_t> fill(adjacency_offset_.begin(), adjacency_offset_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const EdgeIndex* row = edge_id_.row(i);
    for (std::size_t j = 0; j < n; ++j) {
      if (row[j] != kNoEdge && std::isfinite(transit_time_(i, j))) {
        adjacency_[static_cast<std::size_t>(fill[i]++)] = static_cast<NodeIndex>(j);
      }
    }
  }
  // Unusable legs (infinite transit) were left out, so trim each row to what was filled.
  std::vector<NodeIndex> compact;
  compact.reserve(adjacency_.size());
  std::vector<std::int32_t> offsets(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (auto k = adjacency_offset_[i]; k < fill[i]; ++k) {
      compact.push_back(adjacency_[static_cast<std::size_t>(k)]);
    }
    offsets[i + 1] = static_cast<std::int32_t>(compact.size());
  }
  adjacency_ = std::move(compact);
  adjacency_offset_ = std::move(offsets);
}

NodeIndex Mission::find(std::string_view id) const {
  const auto it = index_of_.find(id);
  return it == index_of_.end() ? NodeIndex{-1} : it->second;
}

double Mission::distance(NodeIndex i, NodeIndex j) const noexcept {
  const EdgeIndex e = edge_index(i, j);
  return e == kNoEdge ? kInfinity : edges_[static_cast<std::size_t>(e)].distance;
}

}  // namespace auvplan
