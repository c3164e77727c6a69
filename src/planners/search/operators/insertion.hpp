#pragma once
// Ratio insertion: the unvisited waypoint with the highest weight per added time that fits,
// at its best leg, until nothing fits. Without transit each free waypoint keeps its best
// insertions from one call to the next (see run()).

#include <cstdint>
#include <vector>

#include "planners/search/operators/exchange_op.hpp"
#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

class RatioInsertion {
 public:
  explicit RatioInsertion(std::size_t n);

  /// Unvisited k inserted between positions p and p+1.
  static Delta evaluate(const LegTable& t, const SearchRoute& r, NodeIndex k, int p,
                        double slack) noexcept {
    return insert_delta(t, r, k, p, slack);
  }
  static void apply(SearchRoute& r, NodeIndex k, int p, const Delta& d) {
    r.insert(p, k, d.modes[0], d.modes[1]);
  }
  /// Inserts until nothing fits; with `record`, the last scan (finding nothing) leaves the
  /// exchange's insertions of the same route in ops.spend (ops.spend_ready).
  bool run(SearchState& s, SearchRoute& r, ExchangeOps& ops, bool record);

 private:
  /// A waypoint's best insertion: into the leg a -> b (a = -1: none), which stays the same
  /// leg, at whatever position, while other legs change.
  struct InsertBest {
    double ratio = 0.0;
    double dt = 0.0;
    double dw = 0.0;
    NodeIndex a = -1;
    NodeIndex b = -1;
  };
  /// With transit allowed: the legs' modes depend on the slack, so every insertion scans
  /// all free waypoints again.
  static bool run_with_modes(SearchState& s, SearchRoute& r);
  /// Compares the legs made since the last call with the kept bests; rescans where needed.
  void update_bests(SearchState& s, const SearchRoute& r, std::uint32_t id, double slack);
  /// Every leg in task mode: k's best insertions over all its legs.
  void scan(const SearchState& s, const SearchRoute& r, NodeIndex k, double slack);
  /// Compares inserting k into leg p with k's best insertions so far.
  void consider(const SearchState& s, const SearchRoute& r, NodeIndex k, int p, double slack);
  /// Keeps an insertion (dt, dw) into leg a -> b if it beats one of the three bests.
  static void note(InsertBest& fit, InsertBest& by_weight, InsertBest& by_time, double dt,
                   double dw, NodeIndex a, NodeIndex b, double slack);
  void record_spends(const SearchState& s, const SearchRoute& r, ExchangeOps& ops) const;

  std::vector<InsertBest> fits_;       ///< per waypoint: best ratio (no noise) that fits
  std::vector<InsertBest> by_weight_;  ///< per waypoint: most weight (ties: less time)
  std::vector<InsertBest> by_time_;    ///< per waypoint: least time
  std::vector<double> factor_;         ///< per waypoint: this call's noise factor
  /// Calls are numbered; a waypoint's bests are current when it was free in the previous
  /// call (seen_), and a leg is new when its start node was not followed by the same node
  /// in the previous call (next_at_scan_, next_scan_). A call cut short by the clock skips
  /// a number, so that nothing half-updated carries over.
  std::uint32_t scan_id_ = 1;
  std::vector<std::uint32_t> seen_;
  std::vector<NodeIndex> next_at_scan_;
  std::vector<std::uint32_t> next_scan_;
  std::vector<int> new_legs_;
  double last_slack_ = 0.0;
};

}  // namespace auvplan::search
