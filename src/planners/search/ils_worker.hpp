#pragma once
// One thread of the iterated local search: its elite pool of routes, its local search and
// random stream, and its iteration step (fill the pool, recombine two members or perturb
// one, bring the best back after a while without progress).

#include <atomic>
#include <cstdint>
#include <exception>
#include <vector>

#include "auvplan/model/rng.hpp"
#include "auvplan/planners/planner.hpp"
#include "auvplan/planners/search/iterated_local_search.hpp"
#include "auvplan/planners/stop_condition.hpp"
#include "planners/search/leg_table.hpp"
#include "planners/search/local_search.hpp"
#include "planners/search/neighbours.hpp"
#include "planners/search/search_route.hpp"

namespace auvplan::search {

/// The lexicographic order of routes: more weight, then less time.
bool better(const SearchRoute& a, const SearchRoute& b);

/// What every thread's search shares, fixed for the run.
struct IlsSetup {
  const LegTable& table;
  const NeighbourLists& neighbours;  ///< insertion candidates
  const NeighbourLists& reorder;     ///< 2-opt, Or-opt and swap candidates
  LocalSearchParams search;
  const IlsParams& params;
  const SearchRoute& start;  ///< after the first local search: the pool's first member
  const SearchRoute& base;   ///< before it: the seed of fresh routes
  bool warm;                 ///< started from a salvaged previous plan
  double fresh_noise;        ///< noise of fresh pool routes (0: none)
  double accept;             ///< a perturbed member may lose this share of its weight
  const StopCondition& limits;
  std::uint64_t seed;
  bool verbose;
  /// Set by the thread that reaches the target weight (or sees the cancel flag): all stop.
  std::atomic<bool>* target_reached;
};

class IlsWorker {
 public:
  /// Thread `index` of the run, its random stream Rng::stream(seed, index).
  IlsWorker(const IlsSetup& setup, int index);

  /// Iterates until the limits say stop; with keep_pool the elite pool is kept in pool.
  /// An exception is caught and kept in error.
  void run(bool keep_pool) noexcept;

  SearchRoute best;
  std::vector<SearchRoute> pool;  ///< the elite routes at the end (asked for by tour merging)
  std::int64_t iterations = 0;
  std::vector<double> history;  ///< the best weight after each iteration
  std::exception_ptr error;

 private:
  /// Whether to stop before iteration it; tells the other threads when the target is met.
  bool stop(std::int64_t it);
  /// One iteration: a pool member grown, two recombined or one perturbed.
  void step(std::int64_t it);
  void grow_pool();
  void recombine();
  void perturb_member();
  /// After `restart` idle iterations: the best back in the pool in place of the worst (and
  /// a fresh route in place of another member).
  void restart();
  /// Repair, then a noisy local search with the perturbation's tabu, then a plain one.
  bool improve(SearchRoute& r);
  /// A fresh route from the bare start: from a random anchor, by noisy ratio insertion.
  void fresh(SearchRoute& r);
  bool duplicate(const SearchRoute& r) const;
  std::size_t worst() const;

  const IlsSetup& setup_;
  const int index_;
  LocalSearch search_;
  Rng rng_;
  std::size_t pool_size_;
  SearchRoute candidate_;
  std::vector<NodeIndex> scratch_;
  std::int64_t idle_ = 0;
};

}  // namespace auvplan::search
