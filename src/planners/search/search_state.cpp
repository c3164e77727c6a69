#include "planners/search/search_state.hpp"

#include <cmath>

namespace auvplan::search {
namespace {

// Path insertions of two (three) waypoints cost legs x degree^2 (^3) evaluations: searched
// when the mean degree is at most these (a complete graph of 100 waypoints would cost
// 44 x 99^2 per call).
constexpr double kPathDegree2 = 24.0;
constexpr double kPathDegree3 = 7.0;

}  // namespace

SearchState::SearchState(const LegTable& table, const NeighbourLists& neighbours,
                         const NeighbourLists& reorder, LocalSearchParams p)
    : t(table),
      nb(neighbours),
      rb(reorder),
      params(p),
      tabus(table.size(), 0),
      pins(table.size(), 0),
      dirty(table.size(), 1) {
  // Unit scores: every waypoint that has a weight has the same one, and no leg has any.
  double score = 0.0;
  equal_scores = true;
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(t.size()) && equal_scores; ++i) {
    const double w = t.node_weight(i);
    if (w <= 0.0) continue;
    if (score == 0.0) score = w;
    equal_scores = std::abs(w - score) <= kWeightEps;
  }
  const std::size_t cells = t.size() * t.size();
  for (std::size_t c = 0; c < cells && equal_scores; ++c) {
    equal_scores = !(t.task_weights()[c] > 0.0 && t.task_times()[c] < kInfinity);
  }
  if (!nb.full() || t.size() == 0) return;
  std::size_t arcs = 0;
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(t.size()); ++i) arcs += nb.of(i).size();
  const double degree = static_cast<double>(arcs) / static_cast<double>(t.size());
  path_insertions = degree <= kPathDegree3 ? 3 : degree <= kPathDegree2 ? 2 : 0;
  if (path_insertions > 0) free_mark.assign(t.size(), 0);
}

void SearchState::collect_free(const SearchRoute& r) {
  free.clear();
  const auto n = static_cast<NodeIndex>(t.size());
  for (NodeIndex k = 0; k < n; ++k) {
    if (!r.visited(k) && !tabu(k) && t.reachable(k)) free.push_back(k);
  }
}

int SearchState::bypass_run(const SearchRoute& r, int p, int longest) const {
  const NodeIndex before = r.node(p - 1);
  for (int len = 2; len <= longest && p + len <= r.legs(); ++len) {
    if (pinned(r.node(p + len - 1))) return 0;
    if (!run_replaceable(t, r, p, len, 0)) return 0;
    if (t.usable(before, r.node(p + len))) return pinned(r.node(p)) ? 0 : len;
  }
  return 0;
}

}  // namespace auvplan::search
