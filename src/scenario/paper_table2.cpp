// The paper's Table II, as printed, to set measured numbers beside.

#include "auvplan/scenario/experiments.hpp"

namespace auvplan {
namespace {

constexpr PaperTable2Column kColumns[] = {
    {"G1", "pso", 8.4, 0.033, 25200, 23166, 56515, 38, 16, 0.0, "yes"},
    {"G1", "ga", 4.5, 0.023, 25200, 24176, 61294, 52, 19, 0.0, "yes"},
    {"G2", "pso", 18.5, 0.036, 25200, 25232, 678532, 49, 18, 0.0043, "slightly late"},
    {"G2", "ga", 12.53, 0.0193, 25200, 22605, 61027, 58, 23, 0.0, "yes"},
};

}  // namespace

std::span<const PaperTable2Column> paper_table2() { return kColumns; }

const PaperTable2Column* paper_table2_column(std::string_view scenario, std::string_view planner) {
  for (const auto& c : kColumns) {
    if (scenario == c.scenario && planner == c.planner) return &c;
  }
  return nullptr;
}

}  // namespace auvplan
