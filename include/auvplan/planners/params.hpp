#pragma once
// Parsing "key=value" planner parameters into typed fields with bounds.

#include <cstdint>
#include <set>
#include <string>

#include "auvplan/planners/planner.hpp"

namespace auvplan {

/// Reads parameters for one planner; each get_* consumes a key, finish() rejects leftovers.
class ParamReader {
 public:
  ParamReader(std::string planner, const PlannerParams& params)
      : planner_(std::move(planner)), params_(params) {}

  double get_double(const std::string& key, double fallback, double lo, double hi);
  std::int64_t get_int(const std::string& key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi);
  bool get_bool(const std::string& key, bool fallback);
  /// Throws InputError naming the first unknown key and the known ones.
  void finish() const;

 private:
  std::string planner_;
  const PlannerParams& params_;
  std::set<std::string> used_;
};

}  // namespace auvplan
