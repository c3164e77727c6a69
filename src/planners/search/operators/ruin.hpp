#pragma once
// Perturbations that remove waypoints: a run of consecutive ones, random ones, or a spatial
// ruin (a waypoint and its nearest visited neighbours). The waypoints removed are tabu until
// the tabu is released, so that the next local search has to look elsewhere instead of
// rebuilding the same route.

#include <cstdint>

#include "auvplan/model/rng.hpp"
#include "planners/search/operators/operator.hpp"

namespace auvplan::search {

struct Ruin {
  /// `count` consecutive waypoints from a random interior position (runs bypassed where no
  /// edge joins a waypoint's neighbours).
  static void segment(SearchState& s, SearchRoute& r, Rng& rng, std::uint64_t count);
  /// `count` random waypoints.
  static void random(SearchState& s, SearchRoute& r, Rng& rng, std::uint64_t count);
  /// A random visited waypoint and its nearest visited neighbours, `count` in all, so that
  /// the (tabu) region is left and the route has to cover another one.
  static void spatial(SearchState& s, SearchRoute& r, Rng& rng, std::uint64_t count);
};

}  // namespace auvplan::search
