#pragma once
// Strict, path-aware access to a JSON document: every type error, missing key, bad value
// and unknown (misspelt) key becomes an InputError naming the source and the JSON path.

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace auvplan {

class JsonObject {
 public:
  /// `value` must be an object (else InputError at `path`).
  JsonObject(const nlohmann::json& value, std::string source, std::string path);

  /// Throws on any key not in `allowed`, naming it and the allowed ones.
  void allow_only(std::initializer_list<const char*> allowed) const;

  bool has(const char* key) const;
  const nlohmann::json& at(const char* key) const;  ///< required: InputError when missing
  std::string path(const char* key) const { return path_ + "." + key; }

  double number(const char* key) const;
  std::optional<double> optional_number(const char* key) const;
  double number_or(const char* key, double fallback) const;
  std::string string(const char* key) const;
  std::optional<std::string> optional_string(const char* key) const;
  bool boolean_or(const char* key, bool fallback) const;
  JsonObject object(const char* key) const;
  const nlohmann::json& array(const char* key) const;  ///< required, must be an array

  const std::string& source() const noexcept { return source_; }
  const std::string& path() const noexcept { return path_; }
  const nlohmann::json& json() const noexcept { return value_; }

  [[noreturn]] void fail(const std::string& at_path, const std::string& problem) const;

 private:
  const nlohmann::json& value_;
  std::string source_;
  std::string path_;
};

/// A number at `path` (finite; integers accepted), else InputError.
double json_number(const nlohmann::json& v, const std::string& source, const std::string& path);
/// A waypoint-style id: a non-empty string or an integer (kept as its decimal text).
std::string json_id(const nlohmann::json& v, const std::string& source, const std::string& path,
                    bool* numeric = nullptr);
/// The entry of `known` at most two edits from `key` (the likeliest intended spelling), or
/// "" when none is that close.
std::string closest_key(const std::string& key, std::initializer_list<const char*> known);
/// Id as the JSON value the file gave: an integer when `numeric` (any int64/uint64 text),
/// else a string.
nlohmann::json id_json(const std::string& id, bool numeric);
/// The JSON type name for messages ("string", "number", ...).
std::string json_type_name(const nlohmann::json& v);

}  // namespace auvplan
