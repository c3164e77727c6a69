#include "auvplan/io/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <vector>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

// Levenshtein distance, for "did you mean" on misspelt keys (keys are short).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string closest_key(const std::string& key, std::initializer_list<const char*> known) {
  if (key.size() > 64) return {};
  std::string best;
  std::size_t best_distance = 3;  // at most two edits away
  for (const char* k : known) {
    const std::size_t d = edit_distance(key, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best;
}

std::string json_type_name(const nlohmann::json& v) {
  if (v.is_number()) return "number";
  return v.type_name();
}

JsonObject::JsonObject(const nlohmann::json& value, std::string source, std::string path)
    : value_(value), source_(std::move(source)), path_(std::move(path)) {
  if (!value_.is_object()) fail(path_, "expected an object, got " + json_type_name(value_));
}

void JsonObject::fail(const std::string& at_path, const std::string& problem) const {
  throw InputError(source_, at_path, problem);
}

void JsonObject::allow_only(std::initializer_list<const char*> allowed) const {
  for (const auto& item : value_.items()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || item.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      const std::string guess = closest_key(item.key(), allowed);
      fail(path_ + "." + item.key(), guess.empty() ? "unknown key; expected one of: " + list
                                                   : "unknown key; did you mean \"" + guess +
                                                         "\"? (expected one of: " + list + ")");
    }
  }
}

bool JsonObject::has(const char* key) const { return value_.contains(key); }

const nlohmann::json& JsonObject::at(const char* key) const {
  const auto it = value_.find(key);
  if (it == value_.end()) fail(path(key), "missing required key");
  return *it;
}

double json_number(const nlohmann::json& v, const std::string& source, const std::string& path) {
  if (!v.is_number()) throw InputError(source, path, "expected a number, got " + json_type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(source, path, "expected a finite number");
  return d;
}

std::string json_id(const nlohmann::json& v, const std::string& source, const std::string& path,
                    bool* numeric) {
  if (numeric != nullptr) *numeric = false;
  if (v.is_string()) {
    auto s = v.get<std::string>();
    if (s.empty()) throw InputError(source, path, "an id must not be empty");
    return s;
  }
  if (v.is_number_integer()) {
    if (numeric != nullptr) *numeric = true;
    return v.is_number_unsigned() ? std::to_string(v.get<std::uint64_t>())
                                  : std::to_string(v.get<std::int64_t>());
  }
  if (v.is_number_float()) {
    throw InputError(source, path,
                     "expected a string or integer id, got the non-integer number " + v.dump());
  }
  throw InputError(source, path, "expected a string or integer id, got " + json_type_name(v));
}

double JsonObject::number(const char* key) const {
  return json_number(at(key), source_, path(key));
}

std::optional<double> JsonObject::optional_number(const char* key) const {
  if (!has(key)) return std::nullopt;
  return number(key);
}

double JsonObject::number_or(const char* key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

std::string JsonObject::string(const char* key) const {
  const auto& v = at(key);
  if (!v.is_string()) fail(path(key), "expected a string, got " + json_type_name(v));
  return v.get<std::string>();
}

std::optional<std::string> JsonObject::optional_string(const char* key) const {
  if (!has(key)) return std::nullopt;
  return string(key);
}

bool JsonObject::boolean_or(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const auto& v = at(key);
  if (!v.is_boolean()) fail(path(key), "expected true or false, got " + json_type_name(v));
  return v.get<bool>();
}

JsonObject JsonObject::object(const char* key) const { return {at(key), source_, path(key)}; }

const nlohmann::json& JsonObject::array(const char* key) const {
  const auto& v = at(key);
  if (!v.is_array()) fail(path(key), "expected an array, got " + json_type_name(v));
  return v;
}

}  // namespace auvplan

namespace auvplan {

nlohmann::json id_json(const std::string& id, bool numeric) {
  if (numeric) {
    std::int64_t s = 0;
    const char* end = id.data() + id.size();
    if (auto [p, ec] = std::from_chars(id.data(), end, s); ec == std::errc{} && p == end) {
      return nlohmann::json(s);
    }
    std::uint64_t u = 0;
    if (auto [p, ec] = std::from_chars(id.data(), end, u); ec == std::errc{} && p == end) {
      return nlohmann::json(u);
    }
  }
  return nlohmann::json(id);
}

}  // namespace auvplan
