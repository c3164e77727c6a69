#include "own_tree.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "auvplan/eval/validator.hpp"
#include "auvplan/model/errors.hpp"
#include "clp_bridge.hpp"
#include "dense_lp.hpp"
#include "lp_rounding.hpp"

namespace auvplan::exact {
namespace {

constexpr int kMinTreeCuts = 30;    // tree cuts kept in the LP before the slack ones leave
constexpr double kIntegral = 1e-6;  // a column this close to 0 or 1 is integral
// Re-solves with new cuts a node at a fractional point: more rounds tighten a node's bound
// but cost more than the nodes they save (G1 union seed 8, CLP node LPs: 1 round 0.25 s,
// 3: 0.33 s, 25: 0.38 s, none: 0.36 s with 2.5x the nodes).
constexpr int kCutRounds = 1;
// Re-solves at an integral point whose cuts do not change the LP (numerical trouble): then
// the node is left unresolved, its bound kept, rather than looping.
constexpr int kIntegralRounds = 100;
// A worker between plunges takes, among the open nodes whose bound is within this share of
// the gap (best bound - best route) below the best bound, the one nearest its last node:
// G2 tour merging at 0.3 s on two threads, missions 3, 6, 10, runs back to back: 68 / 120
// optima against 60 (0: the best bound alone), 0.2: 58 / 80 against 49, 0.5: 38 / 80
// against 55 for 0.2; the other G2 missions and G1 at 0.1 s unchanged.
constexpr double kNearShare = 0.1;

struct Fix {
  int column = 0;
  double value = 0.0;
  bool operator==(const Fix&) const = default;
};

// An open node: the fixings from the root, its parent's LP bound, and how far its last
// fixing moved the parent's value of that column (for the pseudo-costs).
struct OpenNode {
  double bound = kInfinity;
  std::vector<Fix> fixes;
  double moved = 0.0;
};

// Pseudo-costs: the mean loss of LP bound per unit a branch moves a column, down and up.
class PseudoCosts {
 public:
  explicit PseudoCosts(int columns)
      : sum_(2 * static_cast<std::size_t>(columns), 0.0),
        count_(2 * static_cast<std::size_t>(columns), 0) {}
  void record(const Fix& fix, double moved, double loss) {
    if (moved < kTiny) return;
    const std::size_t k = slot(fix.column, fix.value > 0.5);
    sum_[k] += std::max(0.0, loss) / moved;
    ++count_[k];
    total_ += std::max(0.0, loss) / moved;
    ++records_;
  }
  /// The product score of branching on a column at value v (larger is better).
  double score(int column, double v) const {
    const double down = estimate(slot(column, false)) * v;
    const double up = estimate(slot(column, true)) * (1.0 - v);
    return std::max(down, kTiny) * std::max(up, kTiny);
  }

 private:
  static constexpr double kTiny = 1e-6;
  static std::size_t slot(int column, bool up) {
    return 2 * static_cast<std::size_t>(column) + (up ? 1 : 0);
  }
  double estimate(std::size_t k) const {
    if (count_[k] > 0) return sum_[k] / count_[k];
    return records_ > 0 ? total_ / static_cast<double>(records_) : 1.0;
  }
  std::vector<double> sum_;
  std::vector<int> count_;
  double total_ = 0.0;
  std::int64_t records_ = 0;
};

// The node LPs: the dense dual simplex when it can, CLP's when it cannot (a singular basis or
// a solve out of iterations: then CLP re-solves and the dense LP restarts from its basis).
// Both hold the same bounds and rows throughout.
class NodeLp {
 public:
  enum class Result { Optimal, Infeasible, Unsure };

  NodeLp(OsiClpSolverInterface& solver, bool dense)
      : solver_(solver), use_dense_(dense && solver.getNumRows() <= kDenseRows) {
    if (use_dense_) reload();
  }

  void set_bounds(int column, double lower, double upper) {
    solver_.setColBounds(column, lower, upper);
    if (dense_) dense_->set_column_bounds(column, lower, upper);
  }
  void add_rows(const std::vector<SparseRow>& rows) {
    exact::add_rows(solver_, rows);
    if (dense_) dense_->add_rows(rows);
  }
  int rows() const { return solver_.getNumRows(); }
  /// Removes the rows from `first` on that are slack at the current solution.
  void purge_slack_rows(int first) {
    slack_.clear();
    const int m = rows();
    const double* lower = solver_.getRowLower();
    const double* upper = solver_.getRowUpper();
    for (int r = first; r < m; ++r) {
      const double a = activity(r);
      if (a >= upper[r] - 1e-6 || a <= lower[r] + 1e-6) continue;
      if (dense_ && !dense_->row_basic(r)) continue;
      slack_.push_back(r);
    }
    if (slack_.empty()) return;
    solver_.deleteRows(static_cast<int>(slack_.size()), slack_.data());
    if (dense_ && !dense_->delete_rows(slack_)) dense_.reset();  // CLP until the next reload
  }

  Result solve() {
    if (use_dense_ && !dense_) reload();
    if (dense_) {
      from_dense_ = true;
      switch (dense_->solve(kDenseIterations)) {
        case DenseLp::Status::Optimal:
          return Result::Optimal;
        case DenseLp::Status::Infeasible:
          return Result::Infeasible;
        case DenseLp::Status::Failed:
          ++fallbacks_;
          dense_.reset();
          break;
      }
    }
    from_dense_ = false;
    solver_.resolve();
    if (solver_.isProvenOptimal()) {
      if (use_dense_) reload();
      return Result::Optimal;
    }
    if (solver_.isProvenPrimalInfeasible() || solver_.isProvenDualInfeasible()) {
      return Result::Infeasible;
    }
    return Result::Unsure;
  }
  double objective() const { return from_dense_ ? dense_->objective() : solver_.getObjValue(); }
  const double* solution() const {
    return from_dense_ ? dense_->solution() : solver_.getColSolution();
  }
  const double* reduced_costs() const {
    return from_dense_ ? dense_->reduced_costs() : solver_.getReducedCost();
  }
  std::int64_t fallbacks() const noexcept { return fallbacks_; }
  bool dense() const noexcept { return use_dense_; }

 private:
  static constexpr std::int64_t kDenseIterations = 5000;
  // Root LPs of up to this many rows (G2 unions: 190-230 with their root cuts) run on the
  // dense LP: on G2 mission 10's union (353 edges, 191 rows) 1.10 ms a node (19 us a pivot,
  // no start-up cost a solve) against CLP's 1.56 ms. Beyond this the inverse (m^2 doubles)
  // outgrows the cache.
  static constexpr int kDenseRows = 300;

  double activity(int r) const {
    return from_dense_ ? dense_->row_activity(r) : solver_.getRowActivity()[r];
  }
  // The dense LP from CLP's LP and its current basis.
  void reload() {
    from_dense_ = false;
    dense_ = dense_copy(solver_);
  }

  OsiClpSolverInterface& solver_;
  bool use_dense_ = false;
  bool from_dense_ = false;
  std::unique_ptr<DenseLp> dense_;
  std::vector<int> slack_;
  std::int64_t fallbacks_ = 0;
};

// The open nodes and the best route, shared by the tree's workers (one a thread). A
// worker plunges on its own (its node's nearer child next) and takes the best-bound open
// node between plunges; the search ends when no node is open and no worker holds one.
struct SharedTree {
  SharedTree(SearchState& s, double step_) : state(s), step(step_), best(s.best_weight) {}
  SearchState& state;  // the best route (state.best, best_weight), the killed candidates
  const double step;
  std::mutex mutex;
  std::condition_variable wake;
  std::vector<OpenNode> open;
  int busy = 1;  // workers holding a node: the first one holds the root
  std::atomic<bool> stopped{false};
  std::atomic<std::int64_t> nodes{0};
  std::atomic<double> best;    // state.best_weight, for reads without the lock
  double unsure = -kInfinity;  // bound of nodes whose LP ended neither optimal nor infeasible

  double pruned_at() const {
    const double b = best.load(std::memory_order_relaxed);
    return b + step + 1e-9 * std::max(1.0, std::abs(b));
  }
  bool offer(Route route) {
    const OpModel& model = *state.model;
    if (route.nodes.empty() || !validate(model.mission(), route).ok()) return false;
    const std::vector<double> v = model.encode(route);
    if (v.empty()) return false;
    const double w = model.weight_of(v.data());
    const std::lock_guard lock(mutex);
    if (w <= state.best_weight) return false;
    state.best_weight = w;
    state.best = std::move(route);
    best.store(w, std::memory_order_relaxed);
    return true;
  }
  void kill(double objective) {
    const std::lock_guard lock(mutex);
    if (objective <= state.best_weight) return;
    ++state.rejected;
    state.killed_bound = std::max(state.killed_bound, objective);
  }
  void give_up(double bound) {
    const std::lock_guard lock(mutex);
    unsure = std::max(unsure, bound);
  }
  void push(OpenNode node) {
    {
      const std::lock_guard lock(mutex);
      open.push_back(std::move(node));
    }
    wake.notify_one();
  }
  /// The open node a worker takes next, having held one (`held`) or not: the best-bound
  /// node, or among the nodes within kNearShare of the gap below its bound the one nearest
  /// in the tree to the worker's last node (`last`: the longest common prefix of fixings),
  /// whose LP is the fewest pivots from the basis the worker holds. nullopt when the search
  /// is over (no node open, no worker busy) or stopped.
  std::optional<OpenNode> take(bool held, const std::vector<Fix>& last) {
    std::unique_lock lock(mutex);
    if (held) --busy;
    if (busy == 0 && open.empty()) wake.notify_all();
    wake.wait(lock, [&] { return stopped.load() || !open.empty() || busy == 0; });
    if (stopped.load() || open.empty()) return std::nullopt;
    std::size_t pick = 0;
    for (std::size_t k = 1; k < open.size(); ++k) {
      if (open[k].bound > open[pick].bound) pick = k;
    }
    if (state.best_weight > -kInfinity && !last.empty()) {
      const double floor = open[pick].bound - kNearShare * (open[pick].bound - state.best_weight);
      auto common = [&](const std::vector<Fix>& fixes) {
        return static_cast<std::size_t>(
            std::mismatch(fixes.begin(), fixes.end(), last.begin(), last.end()).first -
            fixes.begin());
      };
      std::size_t nearest = common(open[pick].fixes);
      for (std::size_t k = 0; k < open.size(); ++k) {
        if (open[k].bound < floor) continue;
        const std::size_t c = common(open[k].fixes);
        if (c > nearest || (c == nearest && open[k].bound > open[pick].bound)) {
          nearest = c;
          pick = k;
        }
      }
    }
    OpenNode node = std::move(open[pick]);
    open[pick] = std::move(open.back());
    open.pop_back();
    ++busy;
    return node;
  }
  /// Stops every worker; `node`, unsearched, stays open (its bound is the search's bound).
  void stop_with(OpenNode node) {
    {
      const std::lock_guard lock(mutex);
      open.push_back(std::move(node));
    }
    stop_all();
  }
  void stop_all() {
    {
      const std::lock_guard lock(mutex);
      stopped.store(true);
    }
    wake.notify_all();
  }
};

struct WorkerCounts {
  std::int64_t cuts = 0;
  std::int64_t fallbacks = 0;
  bool dense = false;
};

// One worker of the tree on its own LP (`solver`: the root LP, or a copy of it) and its
// own separator (in `local`, a copy of the search state but for the best route).
class Worker {
 public:
  Worker(SharedTree& tree, OsiClpSolverInterface& solver, SearchState& local, bool y_first,
         bool dense)
      : tree_(tree),
        local_(local),
        model_(*local.model),
        stop_(*local.stop),
        y_first_(y_first),
        ncols_(local.lp_columns()),
        lo0_(solver.getColLower(), solver.getColLower() + ncols_),
        hi0_(solver.getColUpper(), solver.getColUpper() + ncols_),
        is_node_(static_cast<std::size_t>(ncols_), 0),
        base_rows_(solver.getNumRows()),
        lp_(solver, dense),
        costs_(ncols_),
        // The rounding on the core's edges (all of them unless pricing or the root's reduced
        // costs left some out: on a whole G2 mission it would otherwise try all 4886).
        rounding_(model_, local.core_edges()),
        have_lo_(lo0_),
        have_hi_(hi0_),
        want_lo_(lo0_),
        want_hi_(hi0_) {
    for (int k = 0; k < ncols_; ++k) {
      const Column& c =
          model_.columns()[static_cast<std::size_t>(local.core[static_cast<std::size_t>(k)])];
      is_node_[static_cast<std::size_t>(k)] = c.kind == ColumnKind::Node ? 1 : 0;
    }
  }

  // Searches from `plunge` (the root for the first worker, nothing for the others), then
  // from the tree's open nodes until none is left or the search stops.
  WorkerCounts run(std::optional<OpenNode> plunge) {
    bool held = plunge.has_value();
    std::vector<Fix> last_fixes;
    for (;;) {
      OpenNode node;
      if (plunge) {
        node = std::move(*plunge);
        plunge.reset();
      } else {
        std::optional<OpenNode> next = tree_.take(held, last_fixes);
        held = next.has_value();
        if (!next) break;
        node = std::move(*next);
      }
      if (node.bound <= pruned_at()) continue;
      last_fixes = node.fixes;
      // The node counts before the stop is asked, so that workers never pass a node limit.
      const std::int64_t before = tree_.nodes.fetch_add(1);
      if (tree_.stopped.load() || stop_.should_stop(local_.node_offset + before, 0,
                                                    tree_.best.load(std::memory_order_relaxed))) {
        tree_.nodes.fetch_sub(1);
        tree_.stop_with(std::move(node));
        break;
      }
      apply_bounds(node);
      double objective = 0.0;
      bool integral = false;
      const NodeEnd end = cut_node(node, objective, integral);
      if (end == NodeEnd::Stopped) break;
      if (end == NodeEnd::Pruned) continue;
      plunge = settle(std::move(node), objective, integral);
    }
    if (held) {
      // Stopped while holding a node (it is open again): no longer busy.
      const std::lock_guard lock(tree_.mutex);
      --tree_.busy;
    }
    for (const int c : applied_) {
      lp_.set_bounds(c, lo0_[static_cast<std::size_t>(c)], hi0_[static_cast<std::size_t>(c)]);
    }
    counts_.fallbacks = lp_.fallbacks();
    counts_.dense = lp_.dense();
    return counts_;
  }

 private:
  enum class NodeEnd { Solved, Pruned, Stopped };

  double pruned_at() const { return tree_.pruned_at(); }
  bool should_stop() const {
    return tree_.stopped.load(std::memory_order_relaxed) ||
           stop_.should_stop(local_.node_offset + tree_.nodes.load(std::memory_order_relaxed), 0,
                             tree_.best.load(std::memory_order_relaxed));
  }

  // The node's bounds: only those that differ from the LP's change.
  void apply_bounds(const OpenNode& node) {
    for (const int c : applied_) {
      want_lo_[static_cast<std::size_t>(c)] = lo0_[static_cast<std::size_t>(c)];
      want_hi_[static_cast<std::size_t>(c)] = hi0_[static_cast<std::size_t>(c)];
    }
    changed_.assign(applied_.begin(), applied_.end());
    applied_.clear();
    for (const Fix& f : node.fixes) {
      want_lo_[static_cast<std::size_t>(f.column)] = f.value;
      want_hi_[static_cast<std::size_t>(f.column)] = f.value;
      applied_.push_back(f.column);
      changed_.push_back(f.column);
    }
    for (const int c : changed_) {
      const auto cu = static_cast<std::size_t>(c);
      if (have_lo_[cu] == want_lo_[cu] && have_hi_[cu] == want_hi_[cu]) continue;
      have_lo_[cu] = want_lo_[cu];
      have_hi_[cu] = want_hi_[cu];
      lp_.set_bounds(c, want_lo_[cu], want_hi_[cu]);
    }
  }

  // The node's LP, cut until no cut is violated (an integral point always, a fractional
  // one for kCutRounds re-solves at most). Solved: `objective` and `integral` are the LP's.
  NodeEnd cut_node(const OpenNode& node, double& objective, bool& integral) {
    for (int round = 0;; ++round) {
      const NodeLp::Result result = lp_.solve();
      if (result != NodeLp::Result::Optimal) {
        if (result == NodeLp::Result::Unsure) tree_.give_up(node.bound);
        return NodeEnd::Pruned;
      }
      objective = -lp_.objective();
      if (round == 0 && !node.fixes.empty() && node.bound < kInfinity) {
        costs_.record(node.fixes.back(), node.moved, node.bound - objective);
      }
      if (objective <= pruned_at()) return NodeEnd::Pruned;
      const double* x = lp_.solution();
      integral =
          std::all_of(x, x + ncols_, [](double v) { return v < kIntegral || v > 1.0 - kIntegral; });
      if (!integral && round >= kCutRounds) return NodeEnd::Solved;
      cuts_.clear();
      if (local_.separator.separate(local_.expand(x, full_), cuts_) == 0) return NodeEnd::Solved;
      if (round >= kIntegralRounds) {
        tree_.give_up(node.bound);
        return NodeEnd::Pruned;
      }
      for (SparseRow& r : cuts_) local_.to_lp(r);
      lp_.add_rows(cuts_);
      counts_.cuts += static_cast<std::int64_t>(cuts_.size());
      if (should_stop()) {
        tree_.give_up(node.bound);
        tree_.stop_all();
        return NodeEnd::Stopped;
      }
    }
  }

  // Reduced-cost fixing for the node's subtree: a column whose reduced cost alone takes
  // the bound to the best route (+ step) keeps its value below this node.
  void fix_by_reduced_costs(OpenNode& node, double objective) {
    if (tree_.best.load(std::memory_order_relaxed) <= -kInfinity) return;
    const double gap = objective - pruned_at();
    const double* rc = lp_.reduced_costs();
    for (int k = 0; k < ncols_; ++k) {
      if (have_lo_[static_cast<std::size_t>(k)] == have_hi_[static_cast<std::size_t>(k)]) continue;
      if (xs_[static_cast<std::size_t>(k)] < kIntegral && rc[k] > gap) {
        node.fixes.push_back({k, 0.0});
      } else if (xs_[static_cast<std::size_t>(k)] > 1.0 - kIntegral && -rc[k] > gap) {
        node.fixes.push_back({k, 1.0});
      }
    }
  }

  // The fractional waypoint (y_first) or column of the best pseudo-cost score; -1: none.
  int branch_column(const double* x) const {
    int column = -1;
    double best_score = -1.0;
    for (int pass = y_first_ ? 0 : 1; pass < 2 && column < 0; ++pass) {
      for (int k = 0; k < ncols_; ++k) {
        if (pass == 0 && is_node_[static_cast<std::size_t>(k)] == 0) continue;
        if (x[k] < kIntegral || x[k] > 1.0 - kIntegral) continue;
        const double score = costs_.score(k, x[k]);
        if (score > best_score) {
          best_score = score;
          column = k;
        }
      }
    }
    return column;
  }

  // After the node's LP: an integral point is offered as a route; a fractional one is
  // rounded, then branched on, the nearer value first, which the worker plunges into.
  std::optional<OpenNode> settle(OpenNode node, double objective, bool integral) {
    xs_.assign(lp_.solution(), lp_.solution() + ncols_);
    fix_by_reduced_costs(node, objective);
    // The tree's cuts that are slack at a node's LP solution leave when there are more than
    // kMinTreeCuts: every re-solve drags them along (a G1 union on CLP: 0.5 ms a re-solve
    // with 90 rows, 3.7 ms with 785).
    if (lp_.rows() - base_rows_ > kMinTreeCuts) lp_.purge_slack_rows(base_rows_);
    const double* x = xs_.data();
    const double* xf = local_.expand(x, full_);
    if (integral) {
      // No cut is violated, so this is a route (the separator cuts off every other
      // integral point); one that is not is a killed candidate, as in CBC's guard.
      if (!tree_.offer(model_.extract_route(xf))) tree_.kill(objective);
      return std::nullopt;
    }
    // The rounding, throttled like CBC's heuristic after many calls without a better route.
    const std::int64_t interval = 1 + std::min<std::int64_t>(199, local_.heuristic_fails / 10);
    if (++local_.heuristic_ticks % interval == 0) {
      const bool better = tree_.offer(rounding_.round(xf));
      local_.heuristic_fails = better ? 0 : local_.heuristic_fails + 1;
      if (better && objective <= pruned_at()) return std::nullopt;
    }
    const int column = branch_column(x);
    if (column < 0) return std::nullopt;  // cannot happen: not integral
    const double v = x[column];
    const double nearer = v >= 0.5 ? 1.0 : 0.0;
    OpenNode other{objective, node.fixes, nearer > 0.5 ? v : 1.0 - v};
    other.fixes.push_back({column, 1.0 - nearer});
    tree_.push(std::move(other));
    node.fixes.push_back({column, nearer});
    node.bound = objective;
    node.moved = nearer > 0.5 ? 1.0 - v : v;
    return node;
  }

  SharedTree& tree_;
  SearchState& local_;
  const OpModel& model_;
  const StopCondition& stop_;
  const bool y_first_;
  const int ncols_;
  const std::vector<double> lo0_;  // the LP's column bounds at the root
  const std::vector<double> hi0_;
  std::vector<std::uint8_t> is_node_;  // by LP column: a waypoint's
  const int base_rows_;
  NodeLp lp_;
  PseudoCosts costs_;
  LpRounding rounding_;
  WorkerCounts counts_;
  std::vector<SparseRow> cuts_;
  std::vector<double> full_;
  std::vector<int> applied_;  // columns whose bounds the current node changed
  std::vector<int> changed_;  // scratch, per node: columns whose bounds may differ
  std::vector<double> xs_;    // scratch, per node: its LP solution
  std::vector<double> have_lo_, have_hi_, want_lo_, want_hi_;
};

WorkerCounts run_worker(SharedTree& tree, OsiClpSolverInterface& solver, SearchState& local,
                        std::optional<OpenNode> plunge, bool y_first, bool dense) {
  Worker worker(tree, solver, local, y_first, dense);
  return worker.run(std::move(plunge));
}

}  // namespace

OwnTreeOutcome own_tree_search(OsiClpSolverInterface& solver, SearchState& state, double step,
                               bool y_first, bool dense, int threads) {
  // Exact (Gomory-Hu) blossoms cost more than they save in a tree, as in CBC's first search.
  state.separator.set_exact_blossoms(false);
  SharedTree tree(state, step);
  // The root, bounded by the LP as it stands (its cuts so far: a relaxation even when the
  // root loop was cut short).
  OpenNode root;
  if (solver.isProvenOptimal()) root.bound = -solver.getObjValue();

  // The other workers' LPs and separators: copies of the root's, made before any worker
  // changes them.
  const int helpers = std::max(0, threads - 1);
  std::vector<std::unique_ptr<OsiClpSolverInterface>> lps;
  std::vector<std::unique_ptr<SearchState>> locals;
  for (int k = 0; k < helpers; ++k) {
    lps.emplace_back(dynamic_cast<OsiClpSolverInterface*>(solver.clone()));
    if (!lps.back()) throw InternalError("own tree: a copy of the LP is not a CLP LP");
    locals.push_back(std::make_unique<SearchState>(state));
  }
  std::vector<WorkerCounts> counts(static_cast<std::size_t>(helpers) + 1);
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(helpers) + 1);
  {
    std::vector<std::jthread> workers;
    for (int k = 0; k < helpers; ++k) {
      workers.emplace_back([&, k] {
        try {
          counts[static_cast<std::size_t>(k) + 1] =
              run_worker(tree, *lps[static_cast<std::size_t>(k)],
                         *locals[static_cast<std::size_t>(k)], std::nullopt, y_first, dense);
        } catch (...) {
          failed[static_cast<std::size_t>(k) + 1] = std::current_exception();
          tree.stop_all();
        }
      });
    }
    try {
      counts[0] = run_worker(tree, solver, state, std::move(root), y_first, dense);
    } catch (...) {
      failed[0] = std::current_exception();
      tree.stop_all();
    }
  }
  for (const std::exception_ptr& e : failed) {
    if (e) std::rethrow_exception(e);
  }

  OwnTreeOutcome out;
  out.nodes = tree.nodes.load();
  for (const WorkerCounts& c : counts) {
    state.cuts += c.cuts;
    out.fallbacks += c.fallbacks;
  }
  out.dense = counts[0].dense;
  out.finished = !tree.stopped.load() && tree.unsure == -kInfinity;
  out.bound = std::max(state.best_weight, tree.unsure);
  for (const OpenNode& n : tree.open) {
    if (n.bound > tree.pruned_at()) out.bound = std::max(out.bound, n.bound);
  }
  return out;
}

}  // namespace auvplan::exact
