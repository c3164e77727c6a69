#include "max_flow.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace auvplan::exact {
namespace {

constexpr double kResidual = 1e-9;  // residual capacity below this is no arc

}  // namespace

void MaxFlow::reset(int n) {
  first_.assign(static_cast<std::size_t>(n), -1);
  head_.clear();
  cap_.clear();
  next_.clear();
}

void MaxFlow::add_edge(int a, int b, double c) {
  for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, a}}) {
    head_.push_back(v);
    cap_.push_back(c);
    next_.push_back(first_[static_cast<std::size_t>(u)]);
    first_[static_cast<std::size_t>(u)] = static_cast<int>(head_.size()) - 1;
  }
}

// The level graph from src; with `to_sink`, only as far as the sink's level (nodes no
// nearer the source than the sink lie on no shortest augmenting path).
bool MaxFlow::bfs(int src, int sink, bool to_sink) {
  std::fill(level_.begin(), level_.end(), -1);
  queue_.clear();
  queue_.push_back(src);
  level_[static_cast<std::size_t>(src)] = 0;
  for (std::size_t q = 0; q < queue_.size(); ++q) {
    const int u = queue_[q];
    for (int a = first_[static_cast<std::size_t>(u)]; a >= 0;
         a = next_[static_cast<std::size_t>(a)]) {
      const int v = head_[static_cast<std::size_t>(a)];
      if (res_[static_cast<std::size_t>(a)] > kResidual &&
          level_[static_cast<std::size_t>(v)] < 0) {
        level_[static_cast<std::size_t>(v)] = level_[static_cast<std::size_t>(u)] + 1;
        if (to_sink && v == sink) return true;
        queue_.push_back(v);
      }
    }
  }
  return level_[static_cast<std::size_t>(sink)] >= 0;
}

// One augmenting path along the level graph, by an iterative DFS that retreats from dead
// ends (marked so that this phase never enters them again).
double MaxFlow::augment(int src, int sink) {
  path_.clear();
  int u = src;
  while (true) {
    if (u == sink) {
      double f = std::numeric_limits<double>::infinity();
      for (const int a : path_) f = std::min(f, res_[static_cast<std::size_t>(a)]);
      for (const int a : path_) {
        res_[static_cast<std::size_t>(a)] -= f;
        res_[static_cast<std::size_t>(a ^ 1)] += f;
      }
      return f;
    }
    int& a = iter_[static_cast<std::size_t>(u)];
    while (a >= 0) {
      const int v = head_[static_cast<std::size_t>(a)];
      if (res_[static_cast<std::size_t>(a)] > kResidual &&
          level_[static_cast<std::size_t>(v)] == level_[static_cast<std::size_t>(u)] + 1) {
        break;
      }
      a = next_[static_cast<std::size_t>(a)];
    }
    if (a >= 0) {
      path_.push_back(a);
      u = head_[static_cast<std::size_t>(a)];
      continue;
    }
    level_[static_cast<std::size_t>(u)] = -2;
    if (path_.empty()) return 0.0;
    const int back = path_.back();
    path_.pop_back();
    u = head_[static_cast<std::size_t>(back ^ 1)];
    iter_[static_cast<std::size_t>(u)] =
        next_[static_cast<std::size_t>(iter_[static_cast<std::size_t>(u)])];
  }
}

double MaxFlow::run(int src, int sink, double limit) {
  res_ = cap_;
  level_.assign(first_.size(), -1);
  double total = 0.0;
  while (total < limit && bfs(src, sink, true)) {
    iter_ = first_;
    while (total < limit) {
      const double f = augment(src, sink);
      if (f <= 0.0) break;
      total += f;
    }
  }
  bfs(src, sink, false);  // the whole source side for the caller
  return total;
}

}  // namespace auvplan::exact
