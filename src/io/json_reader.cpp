#include "auvplan/io/json_reader.hpp"

#include <cmath>
#include <fmt/format.h>

#include "auvplan/model/errors.hpp"

namespace auvplan {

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
      fail(path_ + "." + item.key(), "unknown key; expected one of: " + list);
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
  throw InputError(source, path, "expected a string or integer id, got " + json_type_name(v));
}

double JsonObject::number(const char* key) const { return json_number(at(key), source_, path(key)); }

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
