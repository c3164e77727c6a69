// OPLib / TSPLIB-style orienteering instances ("TYPE : OP"). The reader is strict: every
// header and section it knows is checked, and each error names the line and the field,
// because a silently misread benchmark instance produces plausible but wrong gaps. A
// well-formed header line with a keyword it does not know carries nothing the instance
// needs (files in the wild add "TSPSOL : 1211" and the like): skipped, with a note.

#include "auvplan/io/oplib.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <string_view>
#include <vector>

#include "auvplan/model/errors.hpp"
#include "io/text_fields.hpp"

namespace auvplan {
namespace {

using text::parse_integer;
using text::parse_number;
using text::split_ws;
using text::trim;

// Mission's own limit; checked here too, before an n*n matrix is allocated.
constexpr auto kMaxDimension = static_cast<std::int64_t>(kMaxWaypoints);

double nint(double x) { return std::floor(x + 0.5); }

// TSPLIB GEO coordinates are DDD.MM (degrees, then minutes as the fraction).
double geo_radians(double x) {
  constexpr double kPi = 3.141592;  // TSPLIB's value, not M_PI: the distances depend on it
  const double deg = std::trunc(x);
  const double min = x - deg;
  return kPi * (deg + 5.0 * min / 3.0) / 180.0;
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

struct DataLine {
  int number = 0;
  std::vector<std::string_view> tokens;
};

struct Section {
  int line = 0;  ///< where its keyword is
  std::vector<DataLine> lines;
};

struct HeaderValue {
  int line = 0;
  std::string value;
};

enum class MatrixFormat { Full, UpperRow, LowerRow, UpperDiagRow, LowerDiagRow };

const std::map<std::string, EdgeWeightType>& weight_types() {
  static const std::map<std::string, EdgeWeightType> m = {
      {"EUC_2D", EdgeWeightType::Euc2d},     {"CEIL_2D", EdgeWeightType::Ceil2d},
      {"ATT", EdgeWeightType::Att},          {"GEO", EdgeWeightType::Geo},
      {"MAN_2D", EdgeWeightType::Man2d},     {"MAX_2D", EdgeWeightType::Max2d},
      {"EXPLICIT", EdgeWeightType::Explicit}};
  return m;
}

// Column-wise formats of a symmetric matrix equal the transposed row-wise ones.
const std::map<std::string, MatrixFormat>& matrix_formats() {
  static const std::map<std::string, MatrixFormat> m = {
      {"FULL_MATRIX", MatrixFormat::Full},
      {"UPPER_ROW", MatrixFormat::UpperRow},
      {"LOWER_ROW", MatrixFormat::LowerRow},
      {"UPPER_DIAG_ROW", MatrixFormat::UpperDiagRow},
      {"LOWER_DIAG_ROW", MatrixFormat::LowerDiagRow},
      {"UPPER_COL", MatrixFormat::LowerRow},
      {"LOWER_COL", MatrixFormat::UpperRow},
      {"UPPER_DIAG_COL", MatrixFormat::LowerDiagRow},
      {"LOWER_DIAG_COL", MatrixFormat::UpperDiagRow}};
  return m;
}

template <class Map>
std::string known_keys(const Map& m) {
  std::string out;
  for (const auto& [k, v] : m) out += (out.empty() ? "" : ", ") + k;
  return out;
}

const std::vector<std::string>& header_keywords() {
  static const std::vector<std::string> k = {"NAME",
                                             "TYPE",
                                             "COMMENT",
                                             "DIMENSION",
                                             "COST_LIMIT",
                                             "EDGE_WEIGHT_TYPE",
                                             "EDGE_WEIGHT_FORMAT",
                                             "NODE_COORD_TYPE",
                                             "DISPLAY_DATA_TYPE"};
  return k;
}

const std::vector<std::string>& section_keywords() {
  static const std::vector<std::string> k = {"NODE_COORD_SECTION", "NODE_SCORE_SECTION",
                                             "DEPOT_SECTION", "EDGE_WEIGHT_SECTION",
                                             "DISPLAY_DATA_SECTION"};
  return k;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

class OplibReader {
 public:
  OplibReader(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  MissionSpec read() {
    scan();
    interpret_header();
    return build();
  }
  std::vector<std::string>& notes() { return notes_; }

 private:
  [[noreturn]] void fail(int line, std::string_view field, const std::string& problem) const {
    if (line <= 0) throw InputError(source_, std::string(field), problem);
    throw InputError(source_, fmt::format("line {}: {}", line, field), problem);
  }

  // Pass 1: split into header values and raw section lines, checking keywords.
  void scan() {
    std::string_view rest(text_);
    int number = 0;
    Section* current = nullptr;
    std::string current_name;
    while (!rest.empty()) {
      const auto nl = rest.find('\n');
      const std::string_view raw = rest.substr(0, nl);
      rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
      ++number;
      const std::string_view line = trim(raw);
      if (line.empty()) continue;
      if (std::isalpha(static_cast<unsigned char>(line[0])) == 0) {
        if (current == nullptr) {
          fail(number, "data",
               fmt::format("unexpected data \"{}\" outside a section",
                           std::string(line.substr(0, 40))));
        }
        current->lines.push_back({number, split_ws(line)});
        continue;
      }
      std::size_t k = 0;
      while (k < line.size() &&
             (std::isalnum(static_cast<unsigned char>(line[k])) != 0 || line[k] == '_')) {
        ++k;
      }
      const std::string keyword = upper(line.substr(0, k));
      std::string_view value = trim(line.substr(k));
      const bool had_colon = !value.empty() && value[0] == ':';
      if (had_colon) value = trim(value.substr(1));
      current = nullptr;
      if (keyword == "EOF") return;
      if (contains(section_keywords(), keyword)) {
        if (!value.empty()) {
          fail(number, keyword,
               fmt::format("unexpected text \"{}\" after the section keyword", std::string(value)));
        }
        if (const auto it = sections_.find(keyword); it != sections_.end()) {
          fail(number, keyword, fmt::format("given twice (first on line {})", it->second.line));
        }
        current = &sections_[keyword];
        current->line = number;
        continue;
      }
      const bool known = contains(header_keywords(), keyword);
      if (!had_colon) {
        fail(number, keyword,
             known ? "expected \"" + keyword + " : value\""
                   : "expected \"" + keyword +
                         " : value\" (a header line), a TSPLIB section keyword or EOF");
      }
      if (value.empty()) fail(number, keyword, "expected a value after ':'");
      if (!known) {
        // Files in the wild carry keywords beyond the spec's list (OPLib's "TSPSOL : 1211",
        // CVRP's "CAPACITY"): kept as a note, never read.
        notes_.push_back(fmt::format("{}: line {}: header {} : {} is not an OP keyword; ignored",
                                     source_, number, keyword, one_line(std::string(value))));
        continue;
      }
      if (keyword == "COMMENT") {
        comment_ += (comment_.empty() ? "" : "\n") + std::string(value);
        continue;
      }
      if (const auto it = header_.find(keyword); it != header_.end()) {
        fail(number, keyword, fmt::format("given twice (first on line {})", it->second.line));
      }
      header_[keyword] = {number, std::string(value)};
    }
  }

  const HeaderValue* header(const std::string& key) const {
    const auto it = header_.find(key);
    return it == header_.end() ? nullptr : &it->second;
  }
  const HeaderValue& required(const std::string& key) const {
    const HeaderValue* h = header(key);
    if (h == nullptr) fail(0, key, "missing (required in an OP instance)");
    return *h;
  }
  const Section* section(const std::string& key) const {
    const auto it = sections_.find(key);
    return it == sections_.end() ? nullptr : &it->second;
  }

  void interpret_header() {
    if (const HeaderValue* t = header("TYPE")) {
      if (upper(t->value) != "OP") {
        fail(t->line, "TYPE", fmt::format("expected OP, got \"{}\"", t->value));
      }
    } else {
      fail(0, "TYPE", "missing (expected \"TYPE : OP\")");
    }
    const HeaderValue& dim = required("DIMENSION");
    const auto d = parse_integer(dim.value);
    if (!d || *d <= 0) {
      fail(dim.line, "DIMENSION",
           fmt::format("expected a positive integer, got \"{}\"", dim.value));
    }
    if (*d < 2 || *d > kMaxDimension) {
      fail(dim.line, "DIMENSION", fmt::format("expected 2 to {} nodes, got {}", kMaxDimension, *d));
    }
    n_ = static_cast<std::size_t>(*d);

    const HeaderValue& limit = required("COST_LIMIT");
    const auto c = parse_number(limit.value);
    if (!c || !(*c > 0.0)) {
      fail(limit.line, "COST_LIMIT",
           fmt::format("expected a positive number, got \"{}\"", limit.value));
    }
    cost_limit_ = *c;

    const HeaderValue& type = required("EDGE_WEIGHT_TYPE");
    const auto wt = weight_types().find(upper(type.value));
    if (wt == weight_types().end()) {
      fail(type.line, "EDGE_WEIGHT_TYPE",
           fmt::format("expected one of {}, got \"{}\"", known_keys(weight_types()), type.value));
    }
    weight_type_ = wt->second;

    const HeaderValue* format = header("EDGE_WEIGHT_FORMAT");
    if (weight_type_ == EdgeWeightType::Explicit) {
      if (format == nullptr) fail(0, "EDGE_WEIGHT_FORMAT", "missing (required with EXPLICIT)");
      const auto mf = matrix_formats().find(upper(format->value));
      if (mf == matrix_formats().end()) {
        fail(format->line, "EDGE_WEIGHT_FORMAT",
             fmt::format("expected one of {}, got \"{}\"", known_keys(matrix_formats()),
                         format->value));
      }
      matrix_format_ = mf->second;
      if (section("EDGE_WEIGHT_SECTION") == nullptr) {
        fail(0, "EDGE_WEIGHT_SECTION", "missing (required with EDGE_WEIGHT_TYPE EXPLICIT)");
      }
    } else {
      if (format != nullptr && upper(format->value) != "FUNCTION") {
        fail(format->line, "EDGE_WEIGHT_FORMAT",
             fmt::format("\"{}\" needs EDGE_WEIGHT_TYPE EXPLICIT, got {}", format->value,
                         type.value));
      }
      if (const Section* s = section("EDGE_WEIGHT_SECTION")) {
        fail(s->line, "EDGE_WEIGHT_SECTION", "only allowed with EDGE_WEIGHT_TYPE EXPLICIT");
      }
      if (section("NODE_COORD_SECTION") == nullptr) {
        fail(0, "NODE_COORD_SECTION",
             "missing (required with EDGE_WEIGHT_TYPE " + type.value + ")");
      }
    }
    if (const HeaderValue* ct = header("NODE_COORD_TYPE")) {
      const std::string v = upper(ct->value);
      if (v != "TWOD_COORDS" && v != "NO_COORDS") {
        fail(ct->line, "NODE_COORD_TYPE",
             fmt::format("expected TWOD_COORDS or NO_COORDS, got \"{}\"", ct->value));
      }
    }
    if (const HeaderValue* dt = header("DISPLAY_DATA_TYPE")) {
      const std::string v = upper(dt->value);
      if (v != "COORD_DISPLAY" && v != "TWOD_DISPLAY" && v != "NO_DISPLAY") {
        fail(dt->line, "DISPLAY_DATA_TYPE",
             fmt::format("expected COORD_DISPLAY, TWOD_DISPLAY or NO_DISPLAY, got \"{}\"",
                         dt->value));
      }
    }
    if (section("NODE_SCORE_SECTION") == nullptr) fail(0, "NODE_SCORE_SECTION", "missing");
    if (section("DEPOT_SECTION") == nullptr) fail(0, "DEPOT_SECTION", "missing");
  }

  std::size_t node_number(const DataLine& l, std::string_view tok, const std::string& field,
                          std::vector<int>& seen) const {
    const auto v = parse_integer(tok);
    if (!v) {
      fail(l.number, field, fmt::format("expected a node number, got \"{}\"", std::string(tok)));
    }
    if (*v < 1 || *v > static_cast<std::int64_t>(n_)) {
      fail(l.number, field, fmt::format("node {} is outside 1..{} (DIMENSION)", *v, n_));
    }
    const auto i = static_cast<std::size_t>(*v - 1);
    if (seen[i] != 0) {
      fail(l.number, field, fmt::format("node {} given twice (first on line {})", *v, seen[i]));
    }
    seen[i] = l.number;
    return i;
  }

  double value(const DataLine& l, std::string_view tok, const std::string& field,
               const char* what) const {
    const auto v = parse_number(tok);
    if (!v) {
      fail(l.number, field, fmt::format("expected {}, got \"{}\"", what, std::string(tok)));
    }
    return *v;
  }

  double coordinate(const DataLine& l, std::string_view tok, const std::string& field) const {
    const double v = value(l, tok, field, "a coordinate");
    if (const auto problem = text::coordinate_problem(v)) fail(l.number, field, *problem);
    return v;
  }

  void check_all_given(const std::string& name, const Section& s,
                       const std::vector<int>& seen) const {
    for (std::size_t i = 0; i < n_; ++i) {
      if (seen[i] == 0) {
        fail(s.line, name, fmt::format("node {} missing (DIMENSION is {})", i + 1, n_));
      }
    }
  }

  // "node x y" records: NODE_COORD_SECTION or DISPLAY_DATA_SECTION.
  void read_points(const std::string& name, std::vector<double>& xs,
                   std::vector<double>& ys) const {
    const Section& s = *section(name);
    std::vector<int> seen(n_, 0);
    xs.assign(n_, 0.0);
    ys.assign(n_, 0.0);
    for (const DataLine& l : s.lines) {
      if (l.tokens.size() != 3) {
        fail(l.number, name, fmt::format("expected \"node x y\", got {} values", l.tokens.size()));
      }
      const std::size_t i = node_number(l, l.tokens[0], name, seen);
      xs[i] = coordinate(l, l.tokens[1], name);
      ys[i] = coordinate(l, l.tokens[2], name);
    }
    check_all_given(name, s, seen);
  }

  void read_scores() {
    const std::string name = "NODE_SCORE_SECTION";
    const Section& s = *section(name);
    std::vector<int> seen(n_, 0);
    scores_.assign(n_, 0.0);
    for (const DataLine& l : s.lines) {
      if (l.tokens.size() != 2) {
        fail(l.number, name,
             fmt::format("expected \"node score\", got {} values", l.tokens.size()));
      }
      const std::size_t i = node_number(l, l.tokens[0], name, seen);
      const double v = value(l, l.tokens[1], name, "a score");
      if (v < 0.0) fail(l.number, name, fmt::format("score of node {} is negative: {}", i + 1, v));
      if (v > kMaxTaskWeight) {
        fail(l.number, name,
             fmt::format("score of node {} is {}, at most {:g}", i + 1, v, kMaxTaskWeight));
      }
      scores_[i] = v;
    }
    check_all_given(name, s, seen);
  }

  void read_depot() {
    const std::string name = "DEPOT_SECTION";
    const Section& s = *section(name);
    std::vector<std::size_t> depots;
    bool terminated = false;
    std::vector<int> seen(n_, 0);
    for (const DataLine& l : s.lines) {
      for (const std::string_view tok : l.tokens) {
        if (terminated) {
          fail(l.number, name,
               fmt::format("unexpected \"{}\" after the closing -1", std::string(tok)));
        }
        if (tok == "-1") {
          terminated = true;
          continue;
        }
        depots.push_back(node_number(l, tok, name, seen));
      }
    }
    if (!terminated) fail(s.line, name, "not terminated by -1");
    if (depots.empty()) fail(s.line, name, "no depot given");
    if (depots.size() > 1) {
      fail(s.line, name, fmt::format("an OP instance has one depot, got {}", depots.size()));
    }
    depot_ = depots[0];
  }

  void read_matrix() {
    const std::string name = "EDGE_WEIGHT_SECTION";
    const Section& s = *section(name);
    std::size_t expected = 0;
    switch (matrix_format_) {
      case MatrixFormat::Full:
        expected = n_ * n_;
        break;
      case MatrixFormat::UpperRow:
      case MatrixFormat::LowerRow:
        expected = n_ * (n_ - 1) / 2;
        break;
      case MatrixFormat::UpperDiagRow:
      case MatrixFormat::LowerDiagRow:
        expected = n_ * (n_ + 1) / 2;
        break;
    }
    std::vector<double> w;
    w.reserve(expected);
    for (const DataLine& l : s.lines) {
      for (const std::string_view tok : l.tokens) {
        const double v = value(l, tok, name, "an edge weight");
        if (v < 0.0) fail(l.number, name, fmt::format("negative edge weight {}", v));
        if (w.size() == expected) {
          fail(l.number, name,
               fmt::format("more than the {} weights {} with DIMENSION {} takes", expected,
                           header("EDGE_WEIGHT_FORMAT")->value, n_));
        }
        w.push_back(v);
      }
    }
    if (w.size() != expected) {
      fail(s.line, name,
           fmt::format("expected {} weights for {} with DIMENSION {}, got {}", expected,
                       header("EDGE_WEIGHT_FORMAT")->value, n_, w.size()));
    }
    matrix_.assign(n_ * n_, 0.0);
    std::size_t k = 0;
    auto put = [&](std::size_t i, std::size_t j) {
      const double v = w[k++];
      if (i == j) return;  // diagonals are given but never used
      matrix_[i * n_ + j] = v;
      matrix_[j * n_ + i] = v;
    };
    switch (matrix_format_) {
      case MatrixFormat::Full:
        for (std::size_t i = 0; i < n_; ++i) {
          for (std::size_t j = 0; j < n_; ++j) {
            const double v = w[i * n_ + j];
            const double t = w[j * n_ + i];
            if (i != j && v != t) {
              fail(s.line, name,
                   fmt::format("FULL_MATRIX is not symmetric: w({},{}) = {} but w({},{}) = {}",
                               i + 1, j + 1, v, j + 1, i + 1, t));
            }
            if (i != j) matrix_[i * n_ + j] = v;
          }
        }
        break;
      case MatrixFormat::UpperRow:
        for (std::size_t i = 0; i < n_; ++i)
          for (std::size_t j = i + 1; j < n_; ++j) put(i, j);
        break;
      case MatrixFormat::LowerRow:
        for (std::size_t i = 0; i < n_; ++i)
          for (std::size_t j = 0; j < i; ++j) put(i, j);
        break;
      case MatrixFormat::UpperDiagRow:
        for (std::size_t i = 0; i < n_; ++i)
          for (std::size_t j = i; j < n_; ++j) put(i, j);
        break;
      case MatrixFormat::LowerDiagRow:
        for (std::size_t i = 0; i < n_; ++i)
          for (std::size_t j = 0; j <= i; ++j) put(i, j);
        break;
    }
  }

  MissionSpec build() {
    std::vector<double> xs(n_, 0.0);
    std::vector<double> ys(n_, 0.0);
    if (section("NODE_COORD_SECTION") != nullptr) read_points("NODE_COORD_SECTION", xs, ys);
    read_scores();
    read_depot();
    if (weight_type_ == EdgeWeightType::Explicit) {
      read_matrix();
      // Explicit instances may carry coordinates for drawing only.
      if (section("NODE_COORD_SECTION") == nullptr && section("DISPLAY_DATA_SECTION") != nullptr) {
        read_points("DISPLAY_DATA_SECTION", xs, ys);
      }
    } else {
      matrix_.assign(n_ * n_, 0.0);
      for (std::size_t i = 0; i < n_; ++i) {
        for (std::size_t j = i + 1; j < n_; ++j) {
          const double d = tsplib_distance(weight_type_, xs[i], ys[i], xs[j], ys[j]);
          matrix_[i * n_ + j] = d;
          matrix_[j * n_ + i] = d;
        }
      }
    }

    MissionSpec spec;
    spec.source = source_;
    if (const HeaderValue* name = header("NAME")) {
      spec.name = one_line(name->value);  // JSON outputs need valid UTF-8
    } else {
      spec.name = one_line(std::filesystem::path(source_).stem().string());
    }
    spec.description = one_line(comment_);
    spec.speed = 1.0;
    spec.time_available = cost_limit_;
    spec.start = std::to_string(depot_ + 1);
    spec.destination = spec.start;
    spec.waypoints.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      WaypointSpec& w = spec.waypoints[i];
      w.id = std::to_string(i + 1);
      w.numeric_id = true;
      w.x = xs[i];
      w.y = ys[i];
      if (scores_[i] > 0.0) w.task = TaskSpec{"", scores_[i], 1.0, 0.0};
    }
    spec.edges.reserve(n_ * (n_ - 1) / 2);
    for (std::size_t i = 0; i < n_; ++i) {
      for (std::size_t j = i + 1; j < n_; ++j) {
        spec.edges.push_back({spec.waypoints[i].id, spec.waypoints[j].id, std::nullopt});
      }
    }
    spec.distance_matrix = std::move(matrix_);
    spec.waypoints_path = "NODE_SCORE_SECTION";
    spec.edges_path = "edges";
    return spec;
  }

  const std::string& text_;
  const std::string& source_;
  std::map<std::string, HeaderValue> header_;
  std::map<std::string, Section> sections_;
  std::string comment_;
  std::vector<std::string> notes_;
  std::size_t n_ = 0;
  double cost_limit_ = 0.0;
  EdgeWeightType weight_type_ = EdgeWeightType::Euc2d;
  MatrixFormat matrix_format_ = MatrixFormat::Full;
  std::vector<double> scores_;
  std::size_t depot_ = 0;
  std::vector<double> matrix_;
};

}  // namespace

double tsplib_distance(EdgeWeightType type, double xi, double yi, double xj, double yj) {
  const double dx = xi - xj;
  const double dy = yi - yj;
  switch (type) {
    case EdgeWeightType::Euc2d:
      return nint(std::sqrt(dx * dx + dy * dy));
    case EdgeWeightType::Ceil2d:
      return std::ceil(std::sqrt(dx * dx + dy * dy));
    case EdgeWeightType::Att: {
      const double r = std::sqrt((dx * dx + dy * dy) / 10.0);
      const double t = nint(r);
      return t < r ? t + 1.0 : t;
    }
    case EdgeWeightType::Geo: {
      constexpr double kRrr = 6378.388;
      const double lat_i = geo_radians(xi);
      const double lon_i = geo_radians(yi);
      const double lat_j = geo_radians(xj);
      const double lon_j = geo_radians(yj);
      const double q1 = std::cos(lon_i - lon_j);
      const double q2 = std::cos(lat_i - lat_j);
      const double q3 = std::cos(lat_i + lat_j);
      // Clamped: round-off can push the argument a hair past 1 for coincident nodes.
      const double c = std::clamp(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3), -1.0, 1.0);
      return std::trunc(kRrr * std::acos(c) + 1.0);
    }
    case EdgeWeightType::Man2d:
      return nint(std::abs(dx) + std::abs(dy));
    case EdgeWeightType::Max2d:
      return std::max(nint(std::abs(dx)), nint(std::abs(dy)));
    case EdgeWeightType::Explicit:
      break;
  }
  throw InternalError("tsplib_distance: EXPLICIT weights come from the matrix, not coordinates");
}

MissionSpec oplib_spec_from_text(const std::string& text, const std::string& source,
                                 std::vector<std::string>* notes) {
  OplibReader reader(text, source);
  MissionSpec spec = reader.read();
  if (notes != nullptr) {
    for (auto& n : reader.notes()) notes->push_back(std::move(n));
  }
  return spec;
}

}  // namespace auvplan
