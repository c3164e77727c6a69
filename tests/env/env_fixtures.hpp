#pragma once
// Shared helpers for the environment tests: a temp folder and small missions as JSON.

#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "auvplan/env/prepare.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/mission.hpp"

namespace auvplan::test {

/// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("auvplan_env_" + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// A two-waypoint local mission A(0,0) - B(dx,dy) at speed `speed`, plus `extra` keys.
inline nlohmann::json line_mission(double dx, double dy, double speed) {
  return {
      {"format", "auvplan-mission/1"},
      {"name", "line"},
      {"vehicle", {{"speed", speed}}},
      {"time_available", 1e6},
      {"start", "A"},
      {"destination", "A"},
      {"waypoints", {{{"id", "A"}, {"x", 0.0}, {"y", 0.0}}, {{"id", "B"}, {"x", dx}, {"y", dy}}}},
      {"edges", {{{"from", "A"}, {"to", "B"}, {"task", {{"priority", 1}, {"risk", 1}}}}}}};
}

/// Parses `doc` as if read from `source`, runs the environment step, builds the Mission.
inline Mission prepared(const nlohmann::json& doc, const std::string& source,
                        EnvironmentReport* report = nullptr) {
  MissionSpec spec = mission_spec_from_json(doc, source);
  EnvironmentReport r = prepare_environment(spec);
  if (report != nullptr) *report = r;
  return Mission(std::move(spec));
}

}  // namespace auvplan::test
