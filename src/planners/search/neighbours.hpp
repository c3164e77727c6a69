#pragma once
// Candidate lists: for every waypoint its k nearest neighbours by leg time, so that moves
// on large graphs only look at legs that could be short, or its k most profitable legs
// (weight minus time at a rate), for missions whose profits are on the edges.

#include <cstdint>
#include <span>
#include <vector>

#include "auvplan/model/mission.hpp"
#include "planners/search/leg_table.hpp"

namespace auvplan::search {

class NeighbourLists {
 public:
  /// k <= 0 or k >= the largest degree: every neighbour (full()).
  NeighbourLists(const Mission& mission, int k);
  /// The first k entries of every list of `wider` (which must list at least as many):
  /// one ranking of the legs serves both the insertion and the reordering lists.
  NeighbourLists(const Mission& mission, const NeighbourLists& wider, int k);
  /// For every waypoint its k most profitable legs: ranked by weight minus `rate` times
  /// time, of the leg in its better mode and of its far end's task, the two directions
  /// averaged (as the nearest lists are symmetrised). With `among`, only the legs it lists
  /// are ranked (a large graph's nearest legs instead of all of them).
  NeighbourLists(const Mission& mission, const LegTable& table, int k, double rate,
                 const NeighbourLists* among = nullptr);

  std::span<const NodeIndex> of(NodeIndex i) const noexcept {
    const auto b = static_cast<std::size_t>(offset_[static_cast<std::size_t>(i)]);
    const auto e = static_cast<std::size_t>(offset_[static_cast<std::size_t>(i) + 1]);
    return {list_.data() + b, e - b};
  }
  /// Every neighbour is listed: moves may as well enumerate all positions.
  bool full() const noexcept { return full_; }

 private:
  std::vector<NodeIndex> list_;
  std::vector<std::int64_t> offset_;
  /// Sets full_, sizes offset_ and list_ for k per node; returns how many each list keeps.
  std::size_t start(const Mission& mission, int k);
  /// Fills the lists with every waypoint's k neighbours of least cost(u, v), in that order,
  /// from all its neighbours or from those `among` lists (nullptr: all).
  template <typename Cost>
  void keep_cheapest(const Mission& mission, int k, const NeighbourLists* among, Cost cost);

  bool full_ = true;
};

}  // namespace auvplan::search
