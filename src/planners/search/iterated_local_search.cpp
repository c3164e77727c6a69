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
#include "planners/search/crossover.hpp"
#include "planners/search/local_search.hpp"
#include "planners/search/neighbours.hpp"

namespace auvplan {
namespace search {
namespace {

// Longest convergence history kept per thread (entries beyond it are not recorded).
constexpr std::size_t kMaxHistory = 1U << 18U;

bool better(const SearchRoute& a, const SearchRoute& b) {
  return a.weight() > b.weight() + kWeightEps ||
         (a.weight() >= b.weight() - kWeightEps && a.time() < b.time() - kTimeEps);
}

struct Worker {
  SearchRoute best;
  std::vector<SearchRoute> pool;  // the elite routes at the end (asked for by tour merging)
  std::int64_t iterations = 0;
  std::vector<double> history;
  std::exception_ptr error;
};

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

SolveResult IteratedLocalSearch::solve(const Mission& mission, const StopCondition& stop,
                                       const SolveOptions& options, std::vector<Route>* elite) {
  if (elite != nullptr) elite->clear();
  const bool keep_pools = elite != nullptr;
  SolveResult result;
  result.planner = "ils";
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
  LocalSearchParams search_params = params_.search;
  // With profits on edges the order of the waypoints decides the weight, and moving segments
  // of three waypoints costs a third of the search time for little gain: on the paper's G1
  // missions Or-opt up to 2 finds the optimum about twice as often in the same time. Node
  // profit instances (Tsiligirides, OPLib) keep segments of 3.
  search_params.or_opt_max = params_.or_opt >= 0 ? params_.or_opt : (edge_profits ? 2 : 3);
  // Spatial ruin: a clear gain on node-profit instances (OPLib pr226-gen1: 115 -> 124 of
  // 126 at 1 s), mixed on the paper's edge-profit missions (G2 better, G1 worse).
  search_params.spatial_ruin =
      params_.spatial_ruin >= 0 ? params_.spatial_ruin == 1 : !edge_profits;
  search_params.run_moves = params_.run_moves >= 0 ? params_.run_moves == 1 : edge_profits;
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

  // Starting point: the previous plan when it can be salvaged, else the quickest route.
  SearchRoute start;
  bool have_start = false;  // true: warm-started
  if (options.warm_start) {
    if (const auto warm = salvage(mission, table, *options.warm_start)) {
      start.assign(table, warm->nodes, warm->modes);
      have_start = ls.repair(start);
    }
  }
  if (!have_start) {
    const StartRoute quick = quickest_route(mission, table);
    if (quick.nodes.empty()) {
      result.status = SolveStatus::Infeasible;  // no route exists at all
      result.seconds = stop.elapsed();
      return result;
    }
    start.assign(table, quick.nodes, quick.modes);
    if (start.time() > table.budget()) {
      result.status = quick.quickest ? SolveStatus::Infeasible : SolveStatus::NoFeasible;
      result.route = start.to_route();
      result.seconds = stop.elapsed();
      return result;
    }
  }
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
  const NeighbourLists& reorder_lists = profitable ? *profitable : reorder;
  const int threads = std::max(1, options.threads);
  std::vector<Worker> workers(static_cast<std::size_t>(threads));
  std::atomic<bool> target_reached{false};

  auto run = [&](int index) {
    Worker& w = workers[static_cast<std::size_t>(index)];
    try {
      LocalSearch search(table, neighbours, reorder_lists, search_params);
      search.set_clock(&limits);
      Rng rng = Rng::stream(options.seed, static_cast<std::uint64_t>(index));
      const auto pool_size = static_cast<std::size_t>(params_.pool);
      std::vector<SearchRoute> pool;
      pool.reserve(pool_size);
      pool.push_back(start);
      SearchRoute candidate = start;
      std::vector<NodeIndex> scratch;
      w.best = start;
      auto improve = [&](SearchRoute& r) {
        if (!search.repair(r)) return false;
        search.set_noise(&rng, params_.noise);
        search.optimise(r);
        search.release_tabu();
        search.set_noise(nullptr, 0.0);
        search.optimise(r);
        return true;
      };
      auto fresh = [&](SearchRoute& r) {
        // From a random anchor (pinned during the first search) the route grows in another
        // region than ratio insertion from the start alone would take it.
        if (rng.chance(params_.anchor) && (!search.force_random(r, rng) || !search.repair(r))) {
          r = base;
        }
        search.mark_all(r);
        search.set_noise(&rng, fresh_noise);
        search.optimise(r);
        search.release_tabu();
        search.set_noise(nullptr, 0.0);
        search.optimise(r);
      };
      auto duplicate = [&](const SearchRoute& r) {
        for (const SearchRoute& q : pool) {
          if (std::abs(q.weight() - r.weight()) <= kWeightEps &&
              std::abs(q.time() - r.time()) <= kTimeEps) {
            return true;
          }
        }
        return false;
      };
      std::int64_t idle = 0;
      for (std::int64_t it = 0;; ++it) {
        if (target_reached.load(std::memory_order_relaxed) ||
            limits.should_stop(it, idle, w.best.weight())) {
          // Stopping with no iterations counted means the target weight was reached (or
          // the run was cancelled): the other threads can stop too.
          if (limits.should_stop(0, 0, w.best.weight()) && !limits.time_is_up()) {
            target_reached.store(true, std::memory_order_relaxed);
          }
          break;
        }
        ++w.iterations;
        // A warm start is usually close to a good route: a short run gains more from
        // iterating on it than from filling the pool with perturbed copies of it first
        // (re-planning bench, 40 iterations: pool 1 98.75 %, 8 98.40 % of the reference).
        const std::size_t capacity =
            have_start && params_.warm_grow > 0
                ? std::min(pool_size, static_cast<std::size_t>(1 + it / params_.warm_grow))
                : pool_size;
        if (pool.size() < capacity) {
          // Fill the elite pool: every other member a perturbed copy of the start (warm: of
          // the best so far, the pool growing as the run goes), the others fresh routes built
          // from the bare start by noisy ratio insertion (diversity for the recombination).
          const SearchRoute& origin = have_start ? w.best : start;
          if (pool.size() % 2 == 1 && fresh_noise > 0.0) {
            candidate = base;
            fresh(candidate);
          } else {
            candidate = origin;
            search.perturb(candidate, rng);
            if (!improve(candidate)) candidate = origin;
          }
          if (duplicate(candidate)) {
            candidate = origin;
            search.perturb(candidate, rng);
            if (!improve(candidate)) candidate = origin;
          }
          pool.push_back(candidate);
        } else if (pool.size() >= 2 && rng.chance(params_.crossover)) {
          const std::size_t i = rng.below(pool.size());
          std::size_t j = rng.below(pool.size() - 1);
          if (j >= i) ++j;
          const bool child = crossover(table, pool[i], pool[j], rng, scratch, candidate);
          if (child) search.mark_all(candidate);
          if (!child || !improve(candidate)) {
            candidate = pool[i];
          }
          std::size_t worst = 0;
          for (std::size_t q = 1; q < pool.size(); ++q) {
            if (better(pool[worst], pool[q])) worst = q;
          }
          if (better(candidate, pool[worst]) && !duplicate(candidate)) pool[worst] = candidate;
        } else {
          const std::size_t i = rng.below(pool.size());
          candidate = pool[i];
          search.perturb(candidate, rng);
          if (!improve(candidate)) candidate = pool[i];
          const bool keep = !better(pool[i], candidate) ||
                            candidate.weight() >= pool[i].weight() * (1.0 - accept);
          if (keep && (pool.size() == 1 || !duplicate(candidate))) pool[i] = candidate;
        }
        if (better(candidate, w.best)) {
          w.best = candidate;
          idle = 0;
          if (options.verbose && index == 0) {
            fmt::print(stderr, "auto: iteration {} weight {:.4f} time {:.1f} ({:.3f} s)\n", it,
                       w.best.weight(), w.best.time(), limits.elapsed());
          }
        } else {
          ++idle;
        }
        if (idle > 0 && idle % params_.restart == 0) {
          // Bring the best back into the pool in place of the worst member.
          std::size_t worst = 0;
          for (std::size_t q = 1; q < pool.size(); ++q) {
            if (better(pool[worst], pool[q])) worst = q;
          }
          if (!duplicate(w.best)) pool[worst] = w.best;
          if (fresh_noise > 0.0 && pool.size() >= 3) {
            // And a fresh route in place of a random member other than the best.
            std::size_t q = rng.below(pool.size());
            if (!better(w.best, pool[q]) && !better(pool[q], w.best)) q = (q + 1) % pool.size();
            candidate = base;
            fresh(candidate);
            if (!duplicate(candidate)) pool[q] = candidate;
          }
        }
        if (w.history.size() < kMaxHistory) w.history.push_back(w.best.weight());
      }
      if (keep_pools) w.pool = std::move(pool);
    } catch (...) {
      w.error = std::current_exception();
    }
  };

  {
    std::vector<std::jthread> pool;
    pool.reserve(static_cast<std::size_t>(threads - 1));
    for (int t = 1; t < threads; ++t) pool.emplace_back(run, t);
    run(0);
  }
  for (const Worker& w : workers) {
    if (w.error) std::rethrow_exception(w.error);
  }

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
    for (const Worker& w : workers) {
      for (const SearchRoute& r : w.pool) elite->push_back(r.to_route());
    }
  }
  result.found_feasible = true;
  result.status = SolveStatus::Feasible;
  std::size_t longest = 0;
  for (const Worker& w : workers) {
    result.iterations += w.iterations;
    longest = std::max(longest, w.history.size());
  }
  // Entry k: minus the best weight any thread held after its k-th iteration.
  result.convergence.assign(longest, -best.weight());
  for (std::size_t k = 0; k < longest; ++k) {
    double top = start.weight();
    for (const Worker& w : workers) {
      if (!w.history.empty()) top = std::max(top, w.history[std::min(k, w.history.size() - 1)]);
    }
    result.convergence[k] = -top;
  }
  result.seconds = stop.elapsed();
  return result;
}

}  // namespace search

std::unique_ptr<Planner> make_iterated_local_search(const PlannerParams& params) {
  return std::make_unique<search::IteratedLocalSearch>(search::IlsParams::parse(params));
}

}  // namespace auvplan
