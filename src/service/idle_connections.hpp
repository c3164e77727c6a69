#pragma once
// Connections waiting for their next request, watched by one thread with poll() instead of
// each holding a worker: silent or idle clients cannot occupy the pool. A connection whose
// first byte arrives goes back to a worker; one silent until its deadline is closed.

#include <chrono>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace auvplan::service {

class IdleConnections {
 public:
  using Clock = std::chrono::steady_clock;
  /// `resume` gets a socket with bytes to read (or closed by its peer); it runs on the
  /// watching thread and must only hand the socket on.
  IdleConnections(std::function<void(int)> resume, std::size_t max_connections);
  ~IdleConnections();
  IdleConnections(const IdleConnections&) = delete;
  IdleConnections& operator=(const IdleConnections&) = delete;

  /// Watches `fd` until it is readable or `until` passes (then closes it). With
  /// max_connections watched already, the one idle longest is closed to make room (each
  /// holds a descriptor). After stop(), closes `fd` at once.
  void add(int fd, Clock::time_point until);
  /// Closes every watched socket and ends the thread; later add() calls close theirs.
  void stop();

 private:
  void loop();
  void wake();

  std::function<void(int)> resume_;
  std::size_t max_;
  std::mutex mutex_;
  std::vector<std::pair<int, Clock::time_point>> fds_;
  bool stopping_ = false;
  int wake_[2] = {-1, -1};
  std::thread thread_;
};

}  // namespace auvplan::service
