#include "auvplan/planners/search/iterated_local_search.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <optional>
#include <thread>
#include <vector>

#include "auvplan/model/errors.hpp"
#include "auvplan/model/rng.hpp"
#include "auvplan/planners/params.hpp"
#include "planners/search/construct.hpp"
#include "planners/search/ils_worker.hpp"
#include "planners/search/local_search.hpp"
#include "planners/search/neighbours.hpp"

namespace auvplan {
namespace search {
namespace {

int automatic_neighbours(std::size_t n) { return n <= 150 ? 0 : 24; }

}  // namespace

bool has_edge_profits(const Mission& mission) {
  return std::any_of(mission.edges().begin(), mission.edges().end(),
                     [](const Edge& e) { return e.weight > 0.0; });
}

const ParamTable<IlsParams>& ils_param_table() {
  constexpr std::int64_t kLots = std::int64_t{1} << 40;
  static const ParamTable<IlsParams> table =
      ParamTable<IlsParams>("ils")
          .integer("neighbours", &IlsParams::neighbours, 0, 100000,
                   "candidate list length of insertions (0: automatic)")
          .integer(
              "reorder_neighbours", &IlsParams::reorder_neighbours, -1, 100000,
              "list length of 2-opt / Or-opt / swap (0: all; -1: 5 with edge profits, else 16)",
              ParamLevel::Advanced)
          .integer("or_opt", &IlsParams::or_opt, -1, 8,
                   "longest Or-opt segment (-1: 2 with edge profits, else 3)", ParamLevel::Advanced)
          .real(
              "perturb", [](auto& p) -> auto& { return p.search.perturb_fraction; }, 1e-6, 1.0,
              "largest share of the route one perturbation removes")
          .integer(
              "perturb_max", [](auto& p) -> auto& { return p.search.perturb_max; }, 1, 100000,
              "most waypoints one perturbation removes", ParamLevel::Advanced)
          .real(
              "rate", [](auto& p) -> auto& { return p.search.exchange_rate; }, 0.0, 100.0,
              "time's worth in weight for reordering moves, times the route's weight per second "
              "(0: lexicographic)",
              ParamLevel::Advanced)
          .integer("spatial_ruin", &IlsParams::spatial_ruin, -1, 1,
                   "spatial ruin in perturbations (1 on, 0 off; -1: on without edge profits)",
                   ParamLevel::Advanced)
          .integer("run_moves", &IlsParams::run_moves, -1, 1,
                   "moves on runs of two waypoints (1 on, 0 off; -1: on with edge profits)",
                   ParamLevel::Advanced)
          .real("accept", &IlsParams::accept, -1.0, 1.0,
                "keep a worse route within this share (-1: 0.01 with edge profits, else 0.1)")
          .integer("pool", &IlsParams::pool, 1, 1000, "elite routes each thread keeps")
          .real("crossover", &IlsParams::crossover, 0.0, 1.0, "share of iterations that recombine")
          .real("noise", &IlsParams::noise, 0.0, 10.0,
                "randomised ratio insertion after a perturbation", ParamLevel::Advanced)
          .real("anchor", &IlsParams::anchor, 0.0, 1.0,
                "share of fresh routes grown from a random waypoint", ParamLevel::Advanced)
          .real("fresh_noise", &IlsParams::fresh_noise, -1.0, 10.0,
                "noise of fresh pool routes (0: none; -1: 1 without edge profits, else none)",
                ParamLevel::Advanced)
          .integer("warm_grow", &IlsParams::warm_grow, 0, kLots,
                   "warm-started: the pool gains a member every this many iterations (0: at once)",
                   ParamLevel::Advanced)
          .integer("restart", &IlsParams::restart, 1, kLots,
                   "idle iterations before the best route re-enters the pool", ParamLevel::Advanced)
          .integer("stall", &IlsParams::stall, 1, kLots,
                   "idle iterations a thread that end a run given no limit")
          .real("default_time", &IlsParams::default_time, 1e-3, 1e6,
                "seconds a run takes at most when given no time or iteration limit")
          .integer("rank", &IlsParams::rank, -1, 1,
                   "reordering lists: 0 nearest legs, 1 most profitable; -1: 1 with edge profits",
                   ParamLevel::Advanced);
  return table;
}

IlsParams IlsParams::parse(const PlannerParams& params) { return ils_param_table().parse(params); }

SolveResult IteratedLocalSearch::solve(const Mission& mission, const StopCondition& stop,
                                       const SolveOptions& options) {
  return solve(mission, stop, options, nullptr);
}

namespace {

/// The local search's parameters with the automatic ones resolved for this mission.
LocalSearchParams resolve_search_params(const IlsParams& params, bool edge_profits) {
  LocalSearchParams search = params.search;
  // With profits on edges the order of the waypoints decides the weight, and moving segments
  // of three waypoints costs a third of the search time for little gain: on the paper's G1
  // missions Or-opt up to 2 finds the optimum about twice as often in the same time. Node
  // profit instances (Tsiligirides, OPLib) keep segments of 3.
  search.or_opt_max = params.or_opt >= 0 ? params.or_opt : (edge_profits ? 2 : 3);
  // Spatial ruin: a clear gain on node-profit instances (OPLib pr226-gen1: 115 -> 124 of
  // 126 at 1 s), mixed on the paper's edge-profit missions (G2 better, G1 worse).
  search.spatial_ruin = params.spatial_ruin >= 0 ? params.spatial_ruin == 1 : !edge_profits;
  search.run_moves = params.run_moves >= 0 ? params.run_moves == 1 : edge_profits;
  return search;
}

/// The route the search starts from: the previous plan when it can be salvaged (warm),
/// else the quickest route; a result when there is nothing to search (no route fits).
struct Start {
  SearchRoute route;
  bool warm = false;
  std::optional<SolveResult> done;
};

Start start_route(const Mission& mission, const LegTable& table, const SolveOptions& options,
                  const StopCondition& stop, LocalSearch& ls) {
  Start s;
  if (options.warm_start) {
    if (const auto warm = salvage(mission, table, *options.warm_start)) {
      s.route.assign(table, warm->nodes, warm->modes);
      s.warm = ls.repair(s.route);
    }
  }
  if (s.warm) return s;
  const StartRoute quick = quickest_route(mission, table);
  SolveResult result;
  result.planner = "ils";
  if (quick.nodes.empty()) {
    result.status = SolveStatus::Infeasible;  // no route exists at all
    result.seconds = stop.elapsed();
    s.done = result;
    return s;
  }
  s.route.assign(table, quick.nodes, quick.modes);
  if (s.route.time() > table.budget()) {
    result.status = quick.quickest ? SolveStatus::Infeasible : SolveStatus::NoFeasible;
    result.route = s.route.to_route();
    result.seconds = stop.elapsed();
    s.done = result;
  }
  return s;
}

/// Runs every worker, worker 0 on this thread; rethrows the first worker's error.
void run_workers(std::vector<IlsWorker>& workers, bool keep_pools) {
  {
    std::vector<std::jthread> threads;
    threads.reserve(workers.size() - 1);
    for (std::size_t t = 1; t < workers.size(); ++t) {
      threads.emplace_back([&workers, t, keep_pools] { workers[t].run(keep_pools); });
    }
    workers[0].run(keep_pools);
  }
  for (const IlsWorker& w : workers) {
    if (w.error) std::rethrow_exception(w.error);
  }
}

/// The best route of all threads (ties: the lowest index), the iterations and the
/// convergence: entry k is minus the best weight any thread held after its k-th iteration.
void collect(const std::vector<IlsWorker>& workers, const SearchRoute& start,
             const Mission& mission, const LegTable& table, SolveResult& result,
             std::vector<Route>* elite) {
  std::size_t winner = 0;
  for (std::size_t t = 1; t < workers.size(); ++t) {
    if (better(workers[t].best, workers[winner].best)) winner = t;
  }
  const SearchRoute& best = workers[winner].best;
  if (best.time() > table.budget()) {
    throw InternalError(fmt::format("auto planner: best route takes {} s of {} s", best.time(),
                                    mission.time_available()));
  }
  result.route = best.to_route();
  if (elite != nullptr) {
    for (const IlsWorker& w : workers) {
      for (const SearchRoute& r : w.pool) elite->push_back(r.to_route());
    }
  }
  result.found_feasible = true;
  result.status = SolveStatus::Feasible;
  std::size_t longest = 0;
  for (const IlsWorker& w : workers) {
    result.iterations += w.iterations;
    longest = std::max(longest, w.history.size());
  }
  result.convergence.assign(longest, -best.weight());
  for (std::size_t k = 0; k < longest; ++k) {
    double top = start.weight();
    for (const IlsWorker& w : workers) {
      if (!w.history.empty()) top = std::max(top, w.history[std::min(k, w.history.size() - 1)]);
    }
    result.convergence[k] = -top;
  }
}

}  // namespace

SolveResult IteratedLocalSearch::solve(const Mission& mission, const StopCondition& stop,
                                       const SolveOptions& options, std::vector<Route>* elite) {
  if (elite != nullptr) elite->clear();
  const LegTable table(mission);
  // One ranking of the legs for both candidate lists (the longer one, cut for the other).
  const int insert_k =
      params_.neighbours > 0 ? params_.neighbours : automatic_neighbours(mission.size());
  const bool edge_profits = has_edge_profits(mission);
  const int reorder_k = params_.reorder_neighbours >= 0 ? params_.reorder_neighbours
                        : edge_profits                  ? 5
                                                        : 16;
  const bool by_profit = params_.rank >= 0 ? params_.rank == 1 : edge_profits;
  const bool insert_wider = insert_k <= 0 || (reorder_k > 0 && insert_k >= reorder_k);
  const NeighbourLists wider(mission, insert_wider ? insert_k : reorder_k);
  const NeighbourLists narrower(mission, wider, insert_wider ? reorder_k : insert_k);
  const NeighbourLists& neighbours = insert_wider ? wider : narrower;
  const NeighbourLists& reorder = insert_wider ? narrower : wider;
  const LocalSearchParams search_params = resolve_search_params(params_, edge_profits);
  // Fresh pool routes: likewise (G1 seed 3 9 -> 7 / 10 and G2 seed 1 233.9 -> 233.1 mean
  // at the targets' budgets with them; G1 seed 2 and G2 seeds 2, 3 a little better).
  const double fresh_noise =
      params_.fresh_noise >= 0.0 ? params_.fresh_noise : (edge_profits ? 0.0 : 1.0);
  // Acceptance of a worse route: on the paper's missions a loss of 1 % already leaves the
  // basin (G2 at 0.3 s: 10 / 4 / 2 of 50 hits with 0.01 / 0.03 / 0.05); with waypoint
  // scores, integral and few, 1 % is often less than one score, and 10 % is better (OPLib
  // n 100-400 at 1 s, mean gap with 0.01 / 0.1: gen1 -0.07 / -0.16 %, gen2 -0.33 / -0.46 %,
  // gen4 -0.21 / -0.18 %; kroC100-gen1 optimal in 6 / 10 of 10 seeds).
  const double accept = params_.accept >= 0.0 ? params_.accept : (edge_profits ? 0.01 : 0.1);
  LocalSearch ls(table, neighbours, reorder, search_params);
  // Without any limit a run stops when every thread has stalled, or at the time cap.
  StopCondition limits = stop;
  if (!stop.has_time_limit() && stop.max_iterations() < 0 && stop.stall_limit() < 0) {
    limits.with_stall_limit(params_.stall).with_time_limit(params_.default_time);
  }
  ls.set_clock(&limits);

  Start begin = start_route(mission, table, options, stop, ls);
  if (begin.done) return *begin.done;
  SearchRoute& start = begin.route;
  const SearchRoute base = start;  // before the local search: the seed of fresh routes
  ls.mark_all(start);
  ls.optimise(start);

  // With profits on edges the reordering moves look at each waypoint's few most profitable
  // legs (weight minus time at the start route's weight per second), not its nearest: G1
  // at 0.1 s of CPU, planner seeds 1-20 on 10 missions, 67 / 200 optima with the 16
  // nearest, 109 / 200 with the 5 most profitable (fewer moves tried, and the right ones).
  // On large graphs only the insertion lists' nearest legs are ranked (the most profitable
  // legs are short there), and not at all when the first local search used up the time.
  std::optional<NeighbourLists> profitable;
  if (by_profit && !limits.interrupted()) {
    const double rate = table.budget() > 0.0 ? start.weight() / table.budget() : 0.0;
    profitable.emplace(mission, table, reorder_k, rate, neighbours.full() ? nullptr : &neighbours);
  }
  std::atomic<bool> target_reached{false};
  const IlsSetup setup{table,
                       neighbours,
                       profitable ? *profitable : reorder,
                       search_params,
                       params_,
                       start,
                       base,
                       begin.warm,
                       fresh_noise,
                       accept,
                       limits,
                       options.seed,
                       options.verbose,
                       &target_reached};
  std::vector<IlsWorker> workers;
  const int threads = std::max(1, options.threads);
  workers.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) workers.emplace_back(setup, t);
  run_workers(workers, elite != nullptr);

  SolveResult result;
  result.planner = "ils";
  collect(workers, start, mission, table, result, elite);
  result.seconds = stop.elapsed();
  return result;
}

}  // namespace search

std::unique_ptr<Planner> make_iterated_local_search(const PlannerParams& params) {
  return std::make_unique<search::IteratedLocalSearch>(search::IlsParams::parse(params));
}

}  // namespace auvplan
