#include "auvplan/planners/merge/tour_merging_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/rng.hpp"
#include "auvplan/planners/exact/exact_planner.hpp"
#include "auvplan/planners/merge/union_mission.hpp"
#include "auvplan/planners/params.hpp"

namespace auvplan {
namespace merge {
namespace {

// Appends a stage's convergence (minus its best weight per iteration) to the whole run's,
// which never increases.
void append_convergence(std::vector<double>& into, const std::vector<double>& stage) {
  for (const double c : stage) {
    into.push_back(into.empty() ? c : std::min(into.back(), c));
  }
}

// The better of two routes of `mission` (weight, then time), as the ILS ranks them.
bool better(const ValidationReport& a, const ValidationReport& b) {
  return a.weight > b.weight + 1e-9 ||
         (a.weight >= b.weight - 1e-9 && a.travel_time < b.travel_time - 1e-9);
}

// The weight per second of the time available a route collects: the exchange rate at which
// edges are ranked for widening, as the search ranks its reordering candidates.
double worth_per_second(const ValidationReport& best, const Mission& mission) {
  return mission.time_available() > 0.0 ? best.weight / mission.time_available() : 0.0;
}

// A chain of merges: the exact planner (own tree, no `auto` start of its own) on the union
// of `routes`, widened by `first_widen` edges a waypoint (0: the union itself), warm-started
// with `start`; then, while each merge proves its union's optimum before `stop` ends, on the
// union widened by `widen` edges a waypoint (after a first widened one: twice as many).
struct MergeChain {
  std::optional<Route> route;  ///< the best route a merge found, when better than `start`
  ValidationReport report;     ///< its report (the start's when no merge beat it)
  bool proven = false;         ///< a merge of every edge of the mission proved its optimum
  int merges = 0;
  std::vector<std::string> log;  ///< one line a merge, for --verbose
};

// The search on the union while a merge's root loop leaves the other cores idle: from the
// chain's best route, until the exact planner asks for its route (at the root loop's end)
// or the merge ends.
class SearchBesideRoot {
 public:
  SearchBesideRoot(search::IteratedLocalSearch& ils, const Mission& sub, const Route& from,
                   const StopCondition& stop, std::uint64_t seed) {
    const double seconds = stop.has_time_limit() ? std::max(0.0, stop.remaining()) : 1.0;
    thread_ = std::jthread([this, &ils, &sub, from, &stop, seconds, seed] {
      try {
        StopCondition own = stop.on_this_thread(seconds);
        own.with_cancel_flag(&cancel_);
        SolveOptions o;
        o.seed = seed;
        o.warm_start = from;
        const SolveResult r = ils.solve(sub, own, o);
        if (r.found_feasible) route_ = r.route;
      } catch (...) {
        failed_ = std::current_exception();
      }
    });
  }
  SearchBesideRoot(const SearchBesideRoot&) = delete;
  SearchBesideRoot& operator=(const SearchBesideRoot&) = delete;
  ~SearchBesideRoot() { stop(); }
  /// Stops the search and returns its best route (once; nullopt afterwards).
  std::optional<Route> take() {
    stop();
    if (failed_) std::rethrow_exception(std::exchange(failed_, nullptr));
    return std::exchange(route_, std::nullopt);
  }

 private:
  void stop() {
    cancel_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  std::atomic<bool> cancel_{false};
  std::optional<Route> route_;
  std::exception_ptr failed_;
  std::jthread thread_;
};

// What a merge searches (the `price` key's values 0, 1, 2).
enum class Pricing {
  None = 0,     ///< the union alone
  Mission = 1,  ///< the whole mission from the union: a proof is the mission's
  Union = 2,    ///< the union and the edges its root LP prices in
};

// How a chain of merges runs.
struct ChainPlan {
  int first_widen = 0;   ///< the first union widened by this many edges a waypoint (0: none)
  int widen = 0;         ///< then by this many, doubling while proven (0: no widening)
  bool own_tree = true;  ///< the exact planner's own tree (else CBC's)
  Pricing price = Pricing::None;
  int threads = 1;  ///< the own tree's threads
  /// The ILS that searches the union beside each root loop (with threads >= 2), or none.
  search::IteratedLocalSearch* beside_root = nullptr;
  std::string label;  ///< the start of its --verbose lines
};

MergeChain merge_chain(const Mission& mission, const std::vector<Route>& routes, const Route& start,
                       const ValidationReport& start_report, const ChainPlan& plan,
                       const StopCondition& stop, const SolveOptions& options) {
  MergeChain chain;
  chain.report = start_report;
  ExactParams params;
  params.warm_start = false;
  params.own_tree = plan.own_tree;
  ExactPlanner exact(params);
  SolveOptions o = options;
  o.verbose = false;
  o.threads = plan.threads;
  std::size_t edges = 0;
  for (int w = plan.first_widen; !stop.interrupted(); w = w == 0 ? plan.widen : 2 * w) {
    const double built_from = stop.elapsed();
    const std::vector<EdgeIndex> extra =
        w == 0 ? std::vector<EdgeIndex>{}
               : profitable_edges(mission, w, worth_per_second(chain.report, mission));
    const Mission sub = union_mission(mission, routes, extra);
    if (w > plan.first_widen && sub.edges().size() == edges) break;  // nothing new
    edges = sub.edges().size();
    const bool priced = plan.price != Pricing::None;
    ExactRequest request;
    request.core_only = plan.price == Pricing::Union;
    if (priced) {
      request.core_edges = travelled_edges(mission, routes);
      std::vector<EdgeIndex>& core = request.core_edges;
      core.insert(core.end(), extra.begin(), extra.end());
      std::sort(core.begin(), core.end());
      core.erase(std::unique(core.begin(), core.end()), core.end());
    }
    const double built = stop.elapsed();
    o.warm_start = chain.route ? *chain.route : start;
    std::optional<SearchBesideRoot> beside;
    if (plan.beside_root != nullptr && plan.threads >= 2) {
      beside.emplace(*plan.beside_root, sub, *o.warm_start, stop,
                     options.seed + static_cast<std::uint64_t>(chain.merges));
      request.root_incumbent = [&beside] { return beside->take(); };
    }
    const SolveResult merged = exact.solve(priced ? mission : sub, stop, o, request);
    if (beside) beside->take();  // stopped, if the merge never asked
    ++chain.merges;
    if (merged.found_feasible) {
      const ValidationReport report = validate(mission, merged.route);
      if (report.ok() && better(report, chain.report)) {
        chain.report = report;
        chain.route = merged.route;
      }
    }
    const bool optimal = merged.status == SolveStatus::Optimal;
    chain.proven = optimal && (plan.price == Pricing::Mission || edges == mission.edges().size());
    if (options.verbose) {
      chain.log.push_back(fmt::format(
          "auto: {}{}{} routes on {} of {} edges{} (built in {:.1f} ms): {} {:.4f} in {:.1f} "
          "ms ({:.3f} s){}",
          plan.label,
          w == 0 ? std::string("merged ")
                 : fmt::format("widened by {} edges a waypoint, merged ", w),
          routes.size(), edges, mission.edges().size(),
          plan.price == Pricing::Mission ? ", the rest priced"
                                         : (plan.price == Pricing::Union ? ", priced" : ""),
          1e3 * (built - built_from), to_string(merged.status), chain.report.weight,
          1e3 * (stop.elapsed() - built), stop.elapsed(),
          chain.proven ? ": the mission's optimum" : ""));
    }
    if (!optimal || chain.proven || plan.widen == 0) break;
  }
  return chain;
}

// A result of the search alone, reported as the planner the user asked for.
SolveResult as_auto(SolveResult result) {
  result.planner = "auto";
  return result;
}

}  // namespace

const ParamTable<TourMergingParams>& tour_merging_param_table() {
  using P = TourMergingParams;
  static const ParamTable<P> table =
      ParamTable<P>("auto")
          .integer("merge", &P::merge, -1, 1,
                   "tour merging: 1 on, 0 off (the search alone); -1: on for missions it suits")
          .integer("starts", &P::starts, 2, 64, "independent searches before the merge")
          .real("start_share", &P::start_share, -1.0, 0.9,
                "least share of the budget the starts take, in [0.01, 0.9] (-1: automatic)",
                ParamLevel::Advanced)
          .real("merge_share", &P::merge_share, 0.01, 1.0, "most of the budget the merge takes",
                ParamLevel::Advanced)
          .integer("widen", &P::widen, 0, 100000,
                   "edges a waypoint a proven union is widened by, then twice as many (0: none)",
                   ParamLevel::Advanced)
          .boolean("own_tree", &P::own_tree,
                   "the merges' tree: the exact planner's own tree (else CBC's)",
                   ParamLevel::Advanced)
          .boolean("side", &P::side,
                   "with tree off and two threads, a second chain of merges beside the first",
                   ParamLevel::Advanced)
          .boolean("shared_tree", &P::shared_tree,
                   "with two or more threads, the merges' tree on all of them",
                   ParamLevel::Advanced)
          .integer("first_widen", &P::first_widen, -1, 100000,
                   "the first merge's union widened by this many edges a waypoint (-1: automatic)",
                   ParamLevel::Advanced)
          .boolean("root_search", &P::root_search,
                   "the search runs on the union beside a merge's root loop (two or more threads)",
                   ParamLevel::Advanced)
          .integer("price", &P::price, -1, 2,
                   "merges priced: 0 on the union alone, 1 on the mission, 2 on the union and the "
                   "edges that raise its LP (-1: automatic)",
                   ParamLevel::Advanced)
          .include(
              search::ils_param_table(), [](auto& p) -> auto& { return p.search; })
          .check([](const P& p) {
            if (p.start_share != -1.0 && p.start_share < 0.01) {
              throw PlannerOptionError(
                  "auto", "start_share",
                  fmt::format("must be -1 (automatic) or in [0.01, 0.9], got {}", p.start_share));
            }
          });
  return table;
}

TourMergingParams TourMergingParams::parse(const PlannerParams& params) {
  return tour_merging_param_table().parse(params);
}

StartPlan plan_starts(std::size_t edges, double budget, const TourMergingParams& params,
                      int least_count, int threads) {
  const double share = params.starts_share(threads);
  // A start shorter than a few first local searches returns the start route barely
  // searched: fewer starts then, each of at least kStartSecondsPerEdge per edge.
  const double n = static_cast<double>(edges);
  const double fit = share * budget / (kStartSecondsPerEdge * n);
  StartPlan plan;
  plan.count = std::max(
      least_count,
      static_cast<int>(std::clamp(std::floor(fit), 0.0, static_cast<double>(params.starts))));
  if (plan.count == 0) return plan;
  const double least = share * budget / plan.count;
  const double most = std::max(least, kMaxStartShare * budget / plan.count);
  plan.slice = std::clamp(kStartWantedSecondsPerEdge * n, least, most);
  return plan;
}

double TourMergingPlanner::budget(const StopCondition& stop) const {
  return stop.has_time_limit() ? stop.time_limit() : params_.search.default_time;
}

bool TourMergingPlanner::merges(const Mission& mission, const StopCondition& stop,
                                const SolveOptions& options) const {
  if (params_.merge == 0 || stop.max_iterations() >= 0) return false;
  if (params_.merge == 1) return true;
  // Without a time limit but with a stall limit the ILS alone decides when to stop.
  if (!stop.has_time_limit() && stop.stall_limit() >= 0) return false;
  // Too little time to merge anything:
  if (plan_starts(mission.edges().size(), budget(stop), params_, 0, options.threads).count < 2) {
    return false;
  }
  return !options.warm_start && mission.size() <= kMaxAutoMergeWaypoints &&
         search::has_edge_profits(mission);
}

SolveResult TourMergingPlanner::solve(const Mission& mission, const StopCondition& stop,
                                      const SolveOptions& options) {
  if (!merges(mission, stop, options)) return as_auto(ils_.solve(mission, stop, options));

  const double budget = this->budget(stop);
  auto until = [&](double seconds) {
    StopCondition s = stop;
    s.with_time_limit(std::min(budget, seconds));
    return s;
  };
  // Each stage's own seed, from the run's seed (the same for any thread count).
  auto stage_seed = [&](int stage) {
    Rng rng = Rng::stream(options.seed, static_cast<std::uint64_t>(stage));
    return rng();
  };

  SolveResult result;
  result.planner = "auto";
  std::vector<Route> routes;  // every start's elite pool and best route
  std::vector<Route> elite;
  std::optional<ValidationReport> best_report;
  auto consider = [&](const Route& route) {
    const ValidationReport report = validate(mission, route);
    if (!report.ok()) return;
    if (!best_report || better(report, *best_report)) {
      best_report = report;
      result.route = route;
    }
  };

  // 1. Independent short runs: the same start route, different random streams.
  // At least two starts: merge=1 forces them.
  const StartPlan plan = plan_starts(mission.edges().size(), budget, params_, 2, options.threads);
  const int starts = plan.count;
  const double slice = plan.slice;
  for (int k = 0; k < starts; ++k) {
    SolveOptions o = options;
    o.seed = stage_seed(k);
    o.verbose = false;
    const SolveResult run = ils_.solve(mission, until(stop.elapsed() + slice), o, &elite);
    result.iterations += run.iterations;
    append_convergence(result.convergence, run.convergence);
    if (!run.found_feasible) {
      // No route fits (proven or not): every start would say the same.
      if (k == 0) return as_auto(run);
      continue;
    }
    consider(run.route);
    routes.insert(routes.end(), elite.begin(), elite.end());
    routes.push_back(run.route);
    if (stop.should_stop(0, 0, best_report->weight)) break;
  }
  if (!best_report)
    return as_auto(ils_.solve(mission, stop, options));  // cannot happen: k = 0 returned
  const double after_starts = best_report->weight;

  // 2. The merge: the exact planner on the union of the routes' edges, warm-started with
  // the best of them, then on wider unions while it proves them. With a second thread, a
  // second chain beside it starts from the first widened union: the unions that lack the
  // optimum mostly lack a few of their waypoints' most profitable edges.
  bool proven = false;  // the mission's optimum proven: a merge had all its edges
  if (!stop.interrupted() && !stop.should_stop(0, 0, best_report->weight)) {
    // At most `merge_share` of the budget, and at most kMergeShareOfRest of what the starts
    // left: a union too hard to solve in it still leaves the search time to improve on them.
    const double rest = budget - stop.elapsed();
    const double merge_end =
        stop.elapsed() + std::min(params_.merge_share * budget, kMergeShareOfRest * rest);
    // Both threads in one tree, or a tree on each of two chains.
    const bool one_tree = params_.shared_tree && params_.own_tree && options.threads >= 2;
    const bool side = !one_tree && params_.side && params_.widen > 0 && options.threads >= 2;
    const Pricing priced =
        params_.price >= 0
            ? static_cast<Pricing>(params_.price)
            : (merge_end - stop.elapsed() >=
                       kPricedMergeSecondsPerEdge * static_cast<double>(mission.edges().size())
                   ? Pricing::Mission
                   : Pricing::Union);
    // The one tree of two threads proves a wider first union in the time (G2, 0.3 s: 142 /
    // 200 optima widened by 5, 128 by none; with the merges priced on their unions, by 3
    // better still: kFirstWiden; docs/planner-auto.md).
    const ChainPlan plan{.first_widen = params_.first_widen >= 0
                                            ? params_.first_widen
                                            : (one_tree ? std::min(params_.widen, kFirstWiden) : 0),
                         .widen = params_.widen,
                         .own_tree = params_.own_tree,
                         .price = priced,
                         .threads = one_tree ? options.threads : 1,
                         .beside_root = one_tree && params_.root_search ? &ils_ : nullptr,
                         .label = fmt::format("{} starts {:.4f}; ", starts, after_starts)};
    MergeChain second;
    std::exception_ptr second_failed;  // rethrown here: an escaping exception would terminate
    std::jthread beside;
    if (side) {
      const double seconds = merge_end - stop.elapsed();
      beside = std::jthread([&, seconds] {
        try {
          const StopCondition own = stop.on_this_thread(seconds);
          const ChainPlan wide{.first_widen = params_.widen,
                               .widen = params_.widen,
                               .own_tree = params_.own_tree,
                               .price = priced,
                               .label = "beside: "};
          second = merge_chain(mission, routes, result.route, *best_report, wide, own, options);
        } catch (...) {
          second_failed = std::current_exception();
        }
      });
    }
    const MergeChain first =
        merge_chain(mission, routes, result.route, *best_report, plan, until(merge_end), options);
    if (beside.joinable()) beside.join();
    if (second_failed) std::rethrow_exception(second_failed);
    for (const MergeChain* chain : {&first, &std::as_const(second)}) {
      if (chain->route) consider(*chain->route);
      if (chain->merges > 0) append_convergence(result.convergence, {-best_report->weight});
      proven = proven || chain->proven;
      for (const std::string& line : chain->log) std::cerr << line << '\n';
    }
  }

  // 3. The search again from the merged route for whatever time is left.
  if (!proven && !stop.interrupted() && stop.elapsed() < budget &&
      !stop.should_stop(0, 0, best_report->weight)) {
    SolveOptions o = options;
    o.seed = stage_seed(starts);
    o.warm_start = result.route;
    StopCondition rest = until(budget);
    // Given no limit, the search may also end as the ILS alone would: when it stalls.
    if (!stop.has_time_limit()) rest.with_stall_limit(params_.search.stall);
    const SolveResult run = ils_.solve(mission, rest, o);
    result.iterations += run.iterations;
    append_convergence(result.convergence, run.convergence);
    if (run.found_feasible) consider(run.route);
  }

  result.found_feasible = true;
  result.status = proven ? SolveStatus::Optimal : SolveStatus::Feasible;
  if (proven) result.bound = best_report->weight;
  result.seconds = stop.elapsed();
  return result;
}

}  // namespace merge

std::unique_ptr<Planner> make_tour_merging_planner(const PlannerParams& params) {
  return std::make_unique<merge::TourMergingPlanner>(merge::TourMergingParams::parse(params));
}

}  // namespace auvplan
