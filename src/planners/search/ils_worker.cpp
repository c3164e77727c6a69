#include "planners/search/ils_worker.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "planners/search/crossover.hpp"

namespace auvplan::search {
namespace {

// Longest convergence history kept per thread (entries beyond it are not recorded).
constexpr std::size_t kMaxHistory = 1U << 18U;

}  // namespace

bool better(const SearchRoute& a, const SearchRoute& b) {
  return a.weight() > b.weight() + kWeightEps ||
         (a.weight() >= b.weight() - kWeightEps && a.time() < b.time() - kTimeEps);
}

IlsWorker::IlsWorker(const IlsSetup& setup, int index)
    : setup_(setup),
      index_(index),
      search_(setup.table, setup.neighbours, setup.reorder, setup.search),
      rng_(Rng::stream(setup.seed, static_cast<std::uint64_t>(index))),
      pool_size_(static_cast<std::size_t>(setup.params.pool)) {}

void IlsWorker::run(bool keep_pool) noexcept {
  try {
    search_.set_clock(&setup_.limits);
    pool.reserve(pool_size_);
    pool.push_back(setup_.start);
    candidate_ = setup_.start;
    best = setup_.start;
    for (std::int64_t it = 0; !stop(it); ++it) {
      ++iterations;
      step(it);
      if (history.size() < kMaxHistory) history.push_back(best.weight());
    }
    if (!keep_pool) pool.clear();
  } catch (...) {
    error = std::current_exception();
  }
}

bool IlsWorker::stop(std::int64_t it) {
  const StopCondition& limits = setup_.limits;
  if (!setup_.target_reached->load(std::memory_order_relaxed) &&
      !limits.should_stop(it, idle_, best.weight())) {
    return false;
  }
  // Stopping with no iterations counted means the target weight was reached (or the run
  // was cancelled): the other threads can stop too.
  if (limits.should_stop(0, 0, best.weight()) && !limits.time_is_up()) {
    setup_.target_reached->store(true, std::memory_order_relaxed);
  }
  return true;
}

void IlsWorker::step(std::int64_t it) {
  const IlsParams& params = setup_.params;
  // A warm start is usually close to a good route: a short run gains more from iterating
  // on it than from filling the pool with perturbed copies of it first (re-planning bench,
  // 40 iterations: pool 1 98.75 %, 8 98.40 % of the reference).
  const std::size_t capacity =
      setup_.warm && params.warm_grow > 0
          ? std::min(pool_size_, static_cast<std::size_t>(1 + it / params.warm_grow))
          : pool_size_;
  if (pool.size() < capacity) {
    grow_pool();
  } else if (pool.size() >= 2 && rng_.chance(params.crossover)) {
    recombine();
  } else {
    perturb_member();
  }
  if (better(candidate_, best)) {
    best = candidate_;
    idle_ = 0;
    if (setup_.verbose && index_ == 0) {
      fmt::print(stderr, "auto: iteration {} weight {:.4f} time {:.1f} ({:.3f} s)\n", it,
                 best.weight(), best.time(), setup_.limits.elapsed());
    }
  } else {
    ++idle_;
  }
  if (idle_ > 0 && idle_ % params.restart == 0) restart();
}

void IlsWorker::grow_pool() {
  // Every other member a perturbed copy of the start (warm: of the best so far, the pool
  // growing as the run goes), the others fresh routes built from the bare start by noisy
  // ratio insertion (diversity for the recombination).
  const SearchRoute& origin = setup_.warm ? best : setup_.start;
  if (pool.size() % 2 == 1 && setup_.fresh_noise > 0.0) {
    candidate_ = setup_.base;
    fresh(candidate_);
  } else {
    candidate_ = origin;
    search_.perturb(candidate_, rng_);
    if (!improve(candidate_)) candidate_ = origin;
  }
  if (duplicate(candidate_)) {
    candidate_ = origin;
    search_.perturb(candidate_, rng_);
    if (!improve(candidate_)) candidate_ = origin;
  }
  pool.push_back(candidate_);
}

void IlsWorker::recombine() {
  const std::size_t i = rng_.below(pool.size());
  std::size_t j = rng_.below(pool.size() - 1);
  if (j >= i) ++j;
  const bool child = crossover(setup_.table, pool[i], pool[j], rng_, scratch_, candidate_);
  if (child) search_.mark_all(candidate_);
  if (!child || !improve(candidate_)) candidate_ = pool[i];
  const std::size_t w = worst();
  if (better(candidate_, pool[w]) && !duplicate(candidate_)) pool[w] = candidate_;
}

void IlsWorker::perturb_member() {
  const std::size_t i = rng_.below(pool.size());
  candidate_ = pool[i];
  search_.perturb(candidate_, rng_);
  if (!improve(candidate_)) candidate_ = pool[i];
  const bool keep = !better(pool[i], candidate_) ||
                    candidate_.weight() >= pool[i].weight() * (1.0 - setup_.accept);
  if (keep && (pool.size() == 1 || !duplicate(candidate_))) pool[i] = candidate_;
}

void IlsWorker::restart() {
  const std::size_t w = worst();
  if (!duplicate(best)) pool[w] = best;
  if (setup_.fresh_noise > 0.0 && pool.size() >= 3) {
    // And a fresh route in place of a random member other than the best.
    std::size_t q = rng_.below(pool.size());
    if (!better(best, pool[q]) && !better(pool[q], best)) q = (q + 1) % pool.size();
    candidate_ = setup_.base;
    fresh(candidate_);
    if (!duplicate(candidate_)) pool[q] = candidate_;
  }
}

bool IlsWorker::improve(SearchRoute& r) {
  if (!search_.repair(r)) return false;
  search_.set_noise(&rng_, setup_.params.noise);
  search_.optimise(r);
  search_.release_tabu();
  search_.set_noise(nullptr, 0.0);
  search_.optimise(r);
  return true;
}

void IlsWorker::fresh(SearchRoute& r) {
  // From a random anchor (pinned during the first search) the route grows in another
  // region than ratio insertion from the start alone would take it.
  if (rng_.chance(setup_.params.anchor) && (!search_.force_random(r, rng_) || !search_.repair(r))) {
    r = setup_.base;
  }
  search_.mark_all(r);
  search_.set_noise(&rng_, setup_.fresh_noise);
  search_.optimise(r);
  search_.release_tabu();
  search_.set_noise(nullptr, 0.0);
  search_.optimise(r);
}

bool IlsWorker::duplicate(const SearchRoute& r) const {
  for (const SearchRoute& q : pool) {
    if (std::abs(q.weight() - r.weight()) <= kWeightEps &&
        std::abs(q.time() - r.time()) <= kTimeEps) {
      return true;
    }
  }
  return false;
}

std::size_t IlsWorker::worst() const {
  std::size_t w = 0;
  for (std::size_t q = 1; q < pool.size(); ++q) {
    if (better(pool[w], pool[q])) w = q;
  }
  return w;
}

}  // namespace auvplan::search
