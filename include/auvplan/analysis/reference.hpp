#pragma once
// Reference values for benchmark instances, read from a CSV. Both shared layouts are read
// by their header: OPLib `instance,n,reference,status` and Tsiligirides
// `instance,budget,optimum,literature_best` (docs/benchmarks.md).

#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace auvplan {

struct ReferenceValue {
  std::string instance;  ///< the instance path as the CSV gives it (relative)
  double value = 0.0;    ///< the weight to compare against (optimum or best known)
  /// "optimal" / "best-known" as given; an `optimum` column without `status` is "optimal",
  /// a `reference` column without one is "reference".
  std::string status;
  std::optional<std::int64_t> n;          ///< the `n` column, when present
  std::optional<double> literature_best;  ///< the `literature_best` column, when present
  int line = 0;                           ///< CSV line, for messages
};

class ReferenceTable {
 public:
  ReferenceTable() = default;

  /// Parses CSV text; `base_dir` is the folder instance paths are relative to (the CSV's
  /// own folder when loaded from a file). InputError "<source>: line N: <column>: ..." on a
  /// missing column, a wrong field count, a non-numeric value or a duplicate instance.
  static ReferenceTable parse(const std::string& text, const std::string& source,
                              const std::string& base_dir = "");
  /// Reads and parses `path`; IoError when it cannot be read.
  static ReferenceTable load(const std::string& path);

  /// The entry whose instance path is `relative` (normalised, '/' separators), or null.
  const ReferenceValue* find(const std::string& relative) const;
  /// The entry for the file at `path`, matched relative to base_dir(), or null.
  const ReferenceValue* find_file(const std::string& path) const;

  const std::map<std::string, ReferenceValue>& entries() const noexcept { return entries_; }
  const std::string& base_dir() const noexcept { return base_dir_; }
  const std::string& source() const noexcept { return source_; }

 private:
  std::map<std::string, ReferenceValue> entries_;
  std::string base_dir_;
  std::string source_;
};

}  // namespace auvplan
