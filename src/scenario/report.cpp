#include "auvplan/scenario/report.hpp"

#include <algorithm>

namespace auvplan {

std::string TextTable::render(const std::string& indent) const {
  std::vector<std::size_t> width(header_.size(), 0);
  auto measure = [&width](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size() && c < width.size(); ++c) {
      width[c] = std::max(width[c], cells[c].size());
    }
  };
  measure(header_);
  for (const auto& r : rows_) measure(r);
  std::size_t total = 0;
  for (std::size_t w : width) total += w;
  total += 2 * (width.empty() ? 0 : width.size() - 1);

  auto line = [&](const std::vector<std::string>& cells) {
    std::string out = indent;
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < cells.size() ? cells[c] : std::string();
      const std::string pad(width[c] - std::min(width[c], cell.size()), ' ');
      if (c > 0) out += "  ";
      out += c == 0 ? cell + pad : pad + cell;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + "\n";
  };
  std::string out = line(header_);
  out += indent + std::string(total, '-') + "\n";
  for (const auto& r : rows_) {
    out += r.empty() ? indent + std::string(total, '-') + "\n" : line(r);
  }
  return out;
}

}  // namespace auvplan
