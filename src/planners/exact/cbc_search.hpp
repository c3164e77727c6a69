#pragma once
// Branch-and-cut for an OpModel, in three stages: the root (root_loop.hpp: the cut loop,
// pricing, the fixings), then the tree: CBC's, with lazy cuts through a CglCutGenerator and
// an event handler that rejects every candidate incumbent that is not a route (CBC checks
// heuristic and strong-branching solutions only against the rows already in the LP), or
// the own tree (own_tree.hpp).

#include <cstdint>
#include <functional>
#include <vector>

#include "auvplan/planners/exact/exact_planner.hpp"
#include "auvplan/planners/stop_condition.hpp"
#include "op_model.hpp"

namespace auvplan::exact {

struct CbcOutcome {
  bool finished = false;  ///< the search ended by itself (not by a limit)
  bool proven_infeasible = false;
  double bound = kInfinity;    ///< best bound on the weight
  Route route;                 ///< best route CBC accepted; empty if none
  double weight = -kInfinity;  ///< its weight
  std::int64_t nodes = 0;
  std::int64_t cuts = 0;      ///< lazy cuts generated
  std::int64_t blossoms = 0;  ///< of which blossom inequalities
  std::int64_t rejected = 0;  ///< candidate incumbents killed by the guard
  std::int64_t root_cuts_kept =
      0;  ///< root cuts with a dual value at the root LP (the rest dropped)
  std::int64_t root_cut_elements = 0;  ///< their non-zeros on the columns left
  std::int64_t fixed_one = 0;          ///< columns fixed to 1 by root reduced costs
  std::int64_t fixed = 0;              ///< columns fixed to 0 by root reduced costs
  double lp_bound = kInfinity;         ///< LP relaxation before any cut
  double root_bound = kInfinity;       ///< LP bound after the root's cutting-plane loop
  std::int64_t root_rounds = 0;        ///< LP solves in the root's cutting-plane loop
  double root_seconds = 0.0;           ///< elapsed (stop condition's clock) when the loop ended
  /// The first search hit its node limit; a strong-branching one followed.
  bool escalated = false;
  /// Searches run again because a killed candidate may have taken a better route with it.
  std::int64_t searched_again = 0;
  bool own_tree = false;             ///< the own tree searched (own_tree.hpp), not CBC
  bool own_tree_dense = false;       ///< its node LPs on DenseLp
  std::int64_t dense_fallbacks = 0;  ///< DenseLp solves re-solved by CLP
  std::int64_t priced = 0;           ///< pairs that joined the start core (pricing.hpp)
};

/// Runs CBC single-threaded (CBC 2.10's threaded search aborts with lazy cuts) within
/// stop's time limit. `warm` is a 0/1 vector of a feasible route (may be empty). The own
/// tree (params.own_tree) runs on `threads` workers.
/// `improve_warm`, when set, is called once when the root's cut loop ends and may replace
/// `warm` and its weight by a better route's. `start_core` (a mask over the model's columns;
/// empty: all) is where the root LP starts: the other edges join it as pricing asks
/// (pricing.hpp), so the result is still the whole model's; with `core_only` only those
/// that raise the root LP join, and the result is that of the core and them.
CbcOutcome run_cbc(const OpModel& model, std::vector<double> warm, double warm_weight,
                   const StopCondition& stop, const ExactParams& params, bool verbose,
                   int threads = 1,
                   const std::function<void(std::vector<double>&, double&)>& improve_warm = {},
                   const std::vector<std::uint8_t>& start_core = {}, bool core_only = false);

}  // namespace auvplan::exact
