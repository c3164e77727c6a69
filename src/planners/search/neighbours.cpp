#include "planners/search/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace auvplan::search {

std::size_t NeighbourLists::start(const Mission& mission, int k) {
  const std::size_t n = mission.size();
  std::size_t max_degree = 0;
  for (std::size_t i = 0; i < n; ++i) {
    max_degree = std::max(max_degree, mission.neighbours(static_cast<NodeIndex>(i)).size());
  }
  full_ = k <= 0 || static_cast<std::size_t>(k) >= max_degree;
  const std::size_t keep = full_ ? max_degree : static_cast<std::size_t>(k);
  offset_.assign(n + 1, 0);
  list_.reserve(n * keep);
  return keep;
}

template <typename Cost>
void NeighbourLists::keep_cheapest(const Mission& mission, int k, const NeighbourLists* among,
                                   Cost cost) {
  const std::size_t n = mission.size();
  const std::size_t keep = start(mission, k);
  if (among != nullptr) full_ = full_ && among->full();
  std::vector<std::pair<double, NodeIndex>> ranked;
  for (std::size_t i = 0; i < n; ++i) {
    const auto u = static_cast<NodeIndex>(i);
    ranked.clear();
    const auto candidates = among != nullptr ? among->of(u) : mission.neighbours(u);
    for (const NodeIndex v : candidates) ranked.emplace_back(cost(u, v), v);
    const std::size_t take = std::min(keep, ranked.size());
    const auto mid = ranked.begin() + static_cast<std::ptrdiff_t>(take);
    if (take < ranked.size()) std::nth_element(ranked.begin(), mid, ranked.end());
    std::sort(ranked.begin(), mid);
    for (std::size_t q = 0; q < take; ++q) list_.push_back(ranked[q].second);
    offset_[i + 1] = static_cast<std::int64_t>(list_.size());
  }
}

NeighbourLists::NeighbourLists(const Mission& mission, int k) {
  keep_cheapest(mission, k, nullptr, [&](NodeIndex u, NodeIndex v) {
    // Symmetrised so that a leg that is quick one way still counts as close.
    const double there = mission.transit_time(u, v);
    const double back = mission.transit_time(v, u);
    return std::isfinite(back) ? 0.5 * (there + back) : there;
  });
}

NeighbourLists::NeighbourLists(const Mission& mission, const NeighbourLists& wider, int k) {
  const std::size_t n = mission.size();
  const std::size_t keep = start(mission, k);
  for (std::size_t i = 0; i < n; ++i) {
    const auto all = wider.of(static_cast<NodeIndex>(i));
    const std::size_t take = std::min(keep, all.size());
    list_.insert(list_.end(), all.begin(), all.begin() + static_cast<std::ptrdiff_t>(take));
    offset_[i + 1] = static_cast<std::int64_t>(list_.size());
  }
}

NeighbourLists::NeighbourLists(const Mission& mission, const LegTable& table, int k, double rate,
                               const NeighbourLists* among) {
  // A leg's value in its better mode (with transit allowed, passing through may be worth
  // more than a slow task), its far end's task included.
  auto value = [&](NodeIndex a, NodeIndex b) {
    if (!table.usable(a, b)) return -kInfinity;
    double best = table.weight(a, b, kTask) - rate * table.time(a, b, kTask);
    if (table.allow_transit()) best = std::max(best, -rate * table.time(a, b, kTransit));
    return best + table.node_weight(b) - rate * table.node_time(b);
  };
  keep_cheapest(mission, k, among, [&](NodeIndex u, NodeIndex v) {
    const double there = value(u, v);
    const double back = value(v, u);
    return -(back > -kInfinity ? 0.5 * (there + back) : there);
  });
}

}  // namespace auvplan::search
