#include "auvplan/analysis/reference.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <vector>

#include "auvplan/io/files.hpp"
#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

// A reference weight at most (1e308 printed as 309 digits in the tables).
constexpr double kMaxReference = 1e15;

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t b = 0;
  while (true) {
    const auto comma = line.find(',', b);
    out.push_back(trim(line.substr(b, comma == std::string_view::npos ? comma : comma - b)));
    if (comma == std::string_view::npos) return out;
    b = comma + 1;
  }
}

std::string normalise(const std::string& relative) {
  return fs::path(relative).lexically_normal().generic_string();
}

}  // namespace

ReferenceTable ReferenceTable::parse(const std::string& text, const std::string& source,
                                     const std::string& base_dir) {
  auto fail = [&](int line, const std::string& column, const std::string& problem) {
    throw InputError(source, line > 0 ? fmt::format("line {}: {}", line, column) : column, problem);
  };
  ReferenceTable table;
  table.source_ = source;
  table.base_dir_ = base_dir;

  std::vector<std::string> columns;
  int col_instance = -1;
  int col_value = -1;
  int col_status = -1;
  int col_n = -1;
  int col_literature = -1;
  bool optimum_column = false;

  std::string_view rest(text);
  int line = 0;
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    const std::string_view raw = trim(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++line;
    if (raw.empty() || raw[0] == '#') continue;
    const auto fields = split_fields(raw);
    if (columns.empty()) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        const std::string name(fields[k]);
        const int c = static_cast<int>(k);
        if (name == "instance") col_instance = c;
        if (name == "reference" && col_value < 0) col_value = c;
        if (name == "optimum" && col_value < 0) {
          col_value = c;
          optimum_column = true;
        }
        if (name == "status") col_status = c;
        if (name == "n") col_n = c;
        if (name == "literature_best") col_literature = c;
        columns.push_back(name);
      }
      if (col_instance < 0) fail(line, "header", "no \"instance\" column");
      if (col_value < 0) fail(line, "header", "no \"reference\" or \"optimum\" column");
      continue;
    }
    if (fields.size() != columns.size()) {
      fail(line, "row",
           fmt::format("expected {} fields ({}), got {}", columns.size(), fmt::join(columns, ","),
                       fields.size()));
    }
    auto number = [&](int c) {
      const std::string_view f = fields[static_cast<std::size_t>(c)];
      double v = 0.0;
      const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || ec != std::errc() || p != f.data() + f.size() || !std::isfinite(v)) {
        fail(line, columns[static_cast<std::size_t>(c)],
             fmt::format("expected a number, got \"{}\"", std::string(f)));
      }
      return v;
    };
    ReferenceValue r;
    r.line = line;
    r.instance = std::string(fields[static_cast<std::size_t>(col_instance)]);
    if (r.instance.empty()) fail(line, "instance", "empty instance path");
    r.value = number(col_value);
    if (!(r.value >= 0.0 && r.value <= kMaxReference)) {
      fail(line, columns[static_cast<std::size_t>(col_value)],
           fmt::format("must be in [0, {:g}], got {}", kMaxReference, r.value));
    }
    if (col_status >= 0) r.status = std::string(fields[static_cast<std::size_t>(col_status)]);
    if (r.status.empty()) r.status = optimum_column ? "optimal" : "reference";
    if (col_n >= 0) {
      const double n = number(col_n);
      // Bounded before the cast (1e300 to int64 is undefined behaviour).
      if (!(n >= 1.0 && n <= 1e9) || n != std::floor(n)) {
        fail(line, "n", fmt::format("expected a positive integer up to 1e9, got {}", n));
      }
      r.n = static_cast<std::int64_t>(n);
    }
    if (col_literature >= 0 && !fields[static_cast<std::size_t>(col_literature)].empty()) {
      r.literature_best = number(col_literature);
      if (!(*r.literature_best >= 0.0 && *r.literature_best <= kMaxReference)) {
        fail(line, columns[static_cast<std::size_t>(col_literature)],
             fmt::format("must be in [0, {:g}], got {}", kMaxReference, *r.literature_best));
      }
    }
    const std::string key = normalise(r.instance);
    if (const auto it = table.entries_.find(key); it != table.entries_.end()) {
      fail(line, "instance",
           fmt::format("\"{}\" listed twice (first on line {})", r.instance, it->second.line));
    }
    table.entries_.emplace(key, std::move(r));
  }
  if (columns.empty()) fail(0, "header", "the file is empty; expected a header line");
  return table;
}

ReferenceTable ReferenceTable::load(const std::string& path) {
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  return parse(read_text_file(path), path, dir.lexically_normal().string());
}

const ReferenceValue* ReferenceTable::find(const std::string& relative) const {
  const auto it = entries_.find(normalise(relative));
  return it == entries_.end() ? nullptr : &it->second;
}

const ReferenceValue* ReferenceTable::find_file(const std::string& path) const {
  if (base_dir_.empty()) return nullptr;
  const fs::path rel = fs::absolute(fs::path(path))
                           .lexically_normal()
                           .lexically_relative(fs::path(base_dir_).lexically_normal());
  if (rel.empty() || *rel.begin() == "..") return nullptr;
  return find(rel.generic_string());
}

}  // namespace auvplan
