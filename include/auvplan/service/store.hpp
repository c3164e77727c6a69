#pragma once
// The service's durable store: one SQLite file (WAL, synchronous=FULL), so whatever a
// reply acknowledges survives kill -9. Missions, their events and their plans; each
// event is committed together with the state and plan it produced.

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace auvplan::service {

struct MissionRecord {
  std::int64_t id = 0;
  std::string name;
  std::string created;       ///< UTC, ISO 8601
  std::string mission_json;  ///< the auvplan-mission/1 text as posted
  std::string state_json;    ///< the current auvplan-state/1 document
  std::int64_t events = 0;
  std::int64_t plans = 0;
};

struct EventRecord {
  std::int64_t id = 0;
  std::int64_t mission_id = 0;
  std::string created;
  std::string event_json;
};

struct PlanRecord {
  std::int64_t id = 0;
  std::int64_t mission_id = 0;
  std::optional<std::int64_t> event_id;  ///< the event that triggered it, if any
  std::string created;
  std::string plan_json;
};

class Store {
 public:
  /// Opens (creating if needed, mode 0600) the database file; IoError naming the file when it
  /// cannot, when it is read-only or cannot be written, or when PRAGMA quick_check fails.
  explicit Store(const std::string& path);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  std::int64_t create_mission(const std::string& name, const std::string& mission_json,
                              const std::string& state_json);
  std::vector<MissionRecord> list_missions();  ///< without the JSON texts
  std::optional<MissionRecord> mission(std::int64_t id);

  /// One transaction: the plan and the mission's new state (a plan request).
  std::int64_t add_plan(std::int64_t mission_id, const std::string& plan_json);
  /// One transaction: the event, the state it leads to and the plan made for it (if any).
  /// Returns {event id, plan id or 0}.
  std::pair<std::int64_t, std::int64_t> add_event(std::int64_t mission_id,
                                                  const std::string& event_json,
                                                  const std::string& state_json,
                                                  const std::optional<std::string>& plan_json);

  std::optional<PlanRecord> current_plan(std::int64_t mission_id);
  std::vector<EventRecord> events(std::int64_t mission_id);
  std::vector<PlanRecord> plans(std::int64_t mission_id);

 private:
  void exec(const char* sql);
  void check_integrity();
  sqlite3* db_ = nullptr;
  std::mutex mutex_;  // one connection, used by one request at a time
};

}  // namespace auvplan::service
