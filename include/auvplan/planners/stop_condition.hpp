#pragma once
// When a planner must stop: composable limits (time OR iterations OR stall OR a target
// value OR an external cancel flag), the same for every planner.

#include <pthread.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <limits>

namespace auvplan {

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// No limits yet; the clock starts now.
  StopCondition() : started_(Clock::now()) {}

  StopCondition& with_time_limit(double seconds) {
    time_limit_ = seconds;
    return *this;
  }
  StopCondition& with_max_iterations(std::int64_t n) {
    max_iterations_ = n;
    return *this;
  }
  /// Stop after `n` iterations without improvement of the best value.
  StopCondition& with_stall_limit(std::int64_t n) {
    stall_limit_ = n;
    return *this;
  }
  /// Stop once a route of weight >= target is found (e.g. a known optimum in benchmarks).
  StopCondition& with_target_weight(double w) {
    target_weight_ = w;
    return *this;
  }
  StopCondition& with_cancel_flag(const std::atomic<bool>* flag) {
    cancel_ = flag;
    return *this;
  }

  /// Time limits count the CPU seconds of the calling thread from now, instead of wall
  /// time: benchmarks on a loaded machine then measure the planner, not the load. (Other
  /// threads of a multi-threaded planner run alongside; they are not added.) Falls back to
  /// wall time when the thread has no CPU clock.
  StopCondition& with_cpu_clock() {
    cpu_clock_ = pthread_getcpuclockid(pthread_self(), &cpu_clock_id_) == 0;
    started_cpu_ = cpu_seconds();
    return *this;
  }
  bool cpu_clock() const noexcept { return cpu_clock_; }

  /// A condition for work the calling thread does on another's behalf: the same cancel flag
  /// and target weight, no iteration or stall limit, `seconds` from now on a clock of the
  /// same kind, this thread's own CPU clock when this one counts CPU time (another thread's
  /// CPU clock stops while that thread waits).
  StopCondition on_this_thread(double seconds) const {
    StopCondition s;
    s.with_time_limit(seconds);
    s.target_weight_ = target_weight_;
    s.cancel_ = cancel_;
    if (cpu_clock_) s.with_cpu_clock();
    return s;
  }

  /// Restart the clock (when a planner's own set-up must not count).
  void restart_clock() {
    started_ = Clock::now();
    started_cpu_ = cpu_seconds();
  }

  double elapsed() const { return cpu_clock_ ? cpu_seconds() - started_cpu_ : wall_seconds(); }
  /// Seconds left before the time limit (+infinity without one).
  double remaining() const {
    return time_limit_ == kNone ? std::numeric_limits<double>::infinity() : time_limit_ - elapsed();
  }

  /// The question every planner asks once per iteration.
  bool should_stop(std::int64_t iteration, std::int64_t iterations_since_improvement = 0,
                   double best_weight = -std::numeric_limits<double>::infinity()) const {
    if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) return true;
    if (max_iterations_ >= 0 && iteration >= max_iterations_) return true;
    if (stall_limit_ >= 0 && iterations_since_improvement >= stall_limit_) return true;
    if (best_weight >= target_weight_) return true;
    return time_is_up();
  }
  bool time_is_up() const {
    if (time_limit_ == kNone) return false;
    // A thread's CPU seconds never exceed the wall seconds since the same moment, so the CPU
    // clock (a system call, unlike the wall clock) is read only once the wall clock has
    // passed the limit: the search checks the time often (G1, 0.5 s: 3100 iterations
    // with a CPU clock read each time, 4700 so).
    if (cpu_clock_ && wall_seconds() < time_limit_) return false;
    return elapsed() >= time_limit_;
  }
  /// Within an iteration: cancelled or out of time (the iteration and stall limits and the
  /// target are judged between iterations, so that a limit of 0 still gets the first
  /// local search of a route).
  bool interrupted() const {
    return (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) || time_is_up();
  }

  double time_limit() const noexcept { return time_limit_; }                ///< negative: none
  std::int64_t max_iterations() const noexcept { return max_iterations_; }  ///< -1: none
  std::int64_t stall_limit() const noexcept { return stall_limit_; }        ///< -1: none
  bool has_time_limit() const noexcept { return time_limit_ != kNone; }

 private:
  static constexpr double kNone = -1.0;
  double wall_seconds() const {
    return std::chrono::duration<double>(Clock::now() - started_).count();
  }
  double cpu_seconds() const {
    timespec t{};
    if (!cpu_clock_ || clock_gettime(cpu_clock_id_, &t) != 0) return 0.0;
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }

  Clock::time_point started_;
  bool cpu_clock_ = false;
  clockid_t cpu_clock_id_{};
  double started_cpu_ = 0.0;
  double time_limit_ = kNone;
  std::int64_t max_iterations_ = -1;
  std::int64_t stall_limit_ = -1;
  double target_weight_ = std::numeric_limits<double>::infinity();
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace auvplan
