#pragma once
// The immutable, validated mission every planner reads (eq. 1-7 of the paper). All
// per-pair quantities live in dense flat matrices indexed by waypoint index, so a planner's
// inner loop is a few array reads.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "auvplan/model/matrix.hpp"
#include "auvplan/model/mission_spec.hpp"

namespace auvplan {

using NodeIndex = std::int32_t;
using EdgeIndex = std::int32_t;
inline constexpr EdgeIndex kNoEdge = -1;
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// One validated undirected edge, a < b.
struct Edge {
  NodeIndex a = 0;
  NodeIndex b = 0;
  double distance = 0.0;  ///< d_ij, metres
  bool has_task = false;
  TaskSpec task;        ///< valid when has_task
  double weight = 0.0;  ///< w_ij = rho_ij / xi_ij, 0 without a task
};

/// Changes to a validated mission that keep its waypoints and the ends and distances of the
/// edges it keeps (re-planning: a new budget, start or destination, other transit times,
/// tasks changed, added or removed on existing edges and waypoints, edges removed).
struct MissionEdit {
  std::optional<std::string> name;
  std::optional<NodeIndex> start;
  std::optional<NodeIndex> destination;
  std::optional<double> time_available;
  /// Replaces the directed transit times (as MissionSpec::transit_time_matrix, n*n).
  std::optional<std::vector<double>> transit_time_matrix;
  /// New task (std::nullopt: none) of a parent edge, by the parent's edge index.
  std::vector<std::pair<EdgeIndex, std::optional<TaskSpec>>> edge_tasks;
  /// New task (std::nullopt: none) of a waypoint.
  std::vector<std::pair<NodeIndex, std::optional<TaskSpec>>> waypoint_tasks;
  /// Per parent edge, non-zero: the edge is removed (the others keep their order). Empty:
  /// none removed.
  std::vector<char> removed_edges;
};

class Mission {
 public:
  /// Validates `spec` completely; throws InputError naming spec.source, the JSON path and
  /// the problem on the first violation found.
  explicit Mission(MissionSpec spec);

  /// The mission of `parent.spec()` with `edit` applied: the same as Mission(edited spec)
  /// (an edit that makes it invalid is the same InputError, when it has one problem), but
  /// only the edited values are checked and nothing is looked up by id: O(n^2 + edges)
  /// without hashing (re-planning builds one or two per request). InternalError for an
  /// edge or waypoint index that is not the parent's.
  Mission(const Mission& parent, const MissionEdit& edit);

  const MissionSpec& spec() const noexcept { return spec_; }
  const std::string& name() const noexcept { return spec_.name; }
  std::size_t size() const noexcept { return spec_.waypoints.size(); }
  NodeIndex start() const noexcept { return start_; }
  NodeIndex destination() const noexcept { return destination_; }
  bool closed_tour() const noexcept { return start_ == destination_; }
  double time_available() const noexcept { return spec_.time_available; }
  double speed() const noexcept { return spec_.speed; }
  bool allow_transit() const noexcept { return spec_.allow_transit; }

  const WaypointSpec& waypoint(NodeIndex i) const noexcept { return spec_.waypoints[idx(i)]; }
  /// Index of a waypoint id, or -1.
  NodeIndex find(std::string_view id) const;

  const std::vector<Edge>& edges() const noexcept { return edges_; }
  const Edge& edge(EdgeIndex e) const noexcept { return edges_[static_cast<std::size_t>(e)]; }
  EdgeIndex edge_index(NodeIndex i, NodeIndex j) const noexcept { return edge_id_(idx(i), idx(j)); }
  bool has_edge(NodeIndex i, NodeIndex j) const noexcept { return edge_index(i, j) != kNoEdge; }

  /// Waypoints adjacent to i, ascending index.
  std::span<const NodeIndex> neighbours(NodeIndex i) const noexcept {
    const auto b = static_cast<std::size_t>(adjacency_offset_[idx(i)]);
    const auto e = static_cast<std::size_t>(adjacency_offset_[idx(i) + 1]);
    return {adjacency_.data() + b, e - b};
  }

  /// t_ij of eq. 2 for travelling i->j and doing the edge's task: transit time plus task
  /// duration; +infinity when there is no usable edge.
  double leg_time(NodeIndex i, NodeIndex j) const noexcept { return leg_time_(idx(i), idx(j)); }
  /// Time to travel i->j without doing the task (d/V, or the current-aware time).
  double transit_time(NodeIndex i, NodeIndex j) const noexcept {
    return transit_time_(idx(i), idx(j));
  }
  /// w_ij of eq. 5 collected by doing the task on edge {i,j}; 0 without edge or task.
  double edge_weight(NodeIndex i, NodeIndex j) const noexcept { return weight_(idx(i), idx(j)); }
  /// d_ij, metres (or instance units); +infinity without an edge.
  double distance(NodeIndex i, NodeIndex j) const noexcept;

  /// Profit collected once by visiting waypoint i (its task's rho/xi), 0 without a task.
  double node_weight(NodeIndex i) const noexcept { return node_weight_[idx(i)]; }
  /// Time spent at waypoint i doing its task, seconds.
  double node_time(NodeIndex i) const noexcept { return node_time_[idx(i)]; }
  bool has_node_profits() const noexcept { return has_node_profits_; }
  bool has_edge_tasks() const noexcept { return has_edge_tasks_; }

  /// Direct matrix access for planners' inner loops (row-major, n*n).
  const Matrix<double>& leg_time_matrix() const noexcept { return leg_time_; }
  const Matrix<double>& transit_time_matrix() const noexcept { return transit_time_; }
  const Matrix<double>& edge_weight_matrix() const noexcept { return weight_; }
  const Matrix<EdgeIndex>& edge_index_matrix() const noexcept { return edge_id_; }

 private:
  static std::size_t idx(NodeIndex i) noexcept { return static_cast<std::size_t>(i); }
  void build_adjacency(const std::vector<std::int32_t>& degree);

  /// Lookup by std::string_view without making a std::string.
  struct IdHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const noexcept {
      return std::hash<std::string_view>{}(s);
    }
  };

  MissionSpec spec_;
  NodeIndex start_ = 0;
  NodeIndex destination_ = 0;
  std::unordered_map<std::string, NodeIndex, IdHash, std::equal_to<>> index_of_;
  std::vector<Edge> edges_;
  Matrix<EdgeIndex> edge_id_;
  Matrix<double> leg_time_;
  Matrix<double> transit_time_;
  Matrix<double> weight_;
  std::vector<NodeIndex> adjacency_;
  std::vector<std::int32_t> adjacency_offset_;
  std::vector<double> node_weight_;
  std::vector<double> node_time_;
  bool has_node_profits_ = false;
  bool has_edge_tasks_ = false;
};

}  // namespace auvplan
