#include "idle_connections.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>

namespace auvplan::service {

namespace {
void close_socket(int fd) {
  ::shutdown(fd, SHUT_RDWR);
  ::close(fd);
}
}  // namespace

IdleConnections::IdleConnections(std::function<void(int)> resume, std::size_t max_connections)
    : resume_(std::move(resume)), max_(std::max<std::size_t>(max_connections, 1)) {
  if (::pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("pipe2 failed");
  thread_ = std::thread([this] { loop(); });
}

IdleConnections::~IdleConnections() {
  stop();
  ::close(wake_[0]);
  ::close(wake_[1]);
}

void IdleConnections::wake() {
  const char c = 0;
  (void)!::write(wake_[1], &c, 1);
}

void IdleConnections::add(int fd, Clock::time_point until) {
  {
    const std::lock_guard lock(mutex_);
    if (!stopping_) {
      // The first entry was added first, so it has been idle longest.
      if (fds_.size() >= max_) {
        close_socket(fds_.front().first);
        fds_.erase(fds_.begin());
      }
      fds_.emplace_back(fd, until);
      wake();
      return;
    }
  }
  close_socket(fd);
}

void IdleConnections::stop() {
  {
    const std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    wake();
  }
  thread_.join();
  for (const auto& [fd, until] : fds_) close_socket(fd);
  fds_.clear();
}

void IdleConnections::loop() {
  std::vector<pollfd> polled;
  for (;;) {
    auto next = Clock::now() + std::chrono::seconds(1);
    {
      const std::lock_guard lock(mutex_);
      if (stopping_) return;
      polled.assign(1, pollfd{wake_[0], POLLIN, 0});
      for (const auto& [fd, until] : fds_) {
        polled.push_back(pollfd{fd, POLLIN, 0});
        next = std::min(next, until);
      }
    }
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now());
    ::poll(polled.data(), polled.size(),
           static_cast<int>(std::max<long long>(wait.count(), 0) + 1));
    char drain[64];
    while (::read(wake_[0], drain, sizeof drain) > 0) {
    }
    const auto now = Clock::now();
    const std::lock_guard lock(mutex_);
    if (stopping_) return;
    // Only this thread removes entries, so every polled socket is still in fds_.
    for (std::size_t k = 1; k < polled.size(); ++k) {
      const int fd = polled[k].fd;
      const auto it =
          std::find_if(fds_.begin(), fds_.end(), [fd](const auto& e) { return e.first == fd; });
      if (it == fds_.end()) continue;
      if (polled[k].revents != 0) {
        fds_.erase(it);
        resume_(fd);
      } else if (it->second <= now) {
        fds_.erase(it);
        close_socket(fd);
      }
    }
  }
}

}  // namespace auvplan::service
