#pragma once
// Plain-text tables for the terminal reports of `auvplan demo` and `auvplan experiment`
// (the library formats, the CLI prints).

#include <string>
#include <vector>

namespace auvplan {

/// Columns sized to their widest cell; the first column left-aligned, the others right.
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}
  /// A row with fewer cells than the header is padded with empty cells.
  void add_row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  /// A full-width rule between groups of rows.
  void add_rule() { rows_.emplace_back(); }
  /// The table, every line starting with `indent` and ending with '\n'.
  std::string render(const std::string& indent = "  ") const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace auvplan
