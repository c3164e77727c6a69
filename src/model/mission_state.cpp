#include "auvplan/model/mission_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "auvplan/model/errors.hpp"

namespace auvplan {

double budget_from_remaining(double elapsed, double remaining, const std::string& source,
                             const std::string& path) {
  const double total = elapsed + remaining;
  if (!std::isfinite(total)) {
    throw InputError(
        source, path,
        fmt::format("{} s left after {} s elapsed is not a finite budget", remaining, elapsed));
  }
  return std::max(total, 1e-9);
}

}  // namespace auvplan
