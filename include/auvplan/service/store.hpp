#pragma once
// The service's durable store: one SQLite file (WAL, synchronous=FULL), so whatever a
// reply acknowledges survives kill -9. Missions, their events and their plans. The events
// are the record: a mission's state is the fold of its events, and the state stored with
// the mission is a snapshot as of one event (state_event_id), rewritten only now and then
// (docs/api.md, "Events are the record"); each event commits with the plan made for it.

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
  std::string created;              ///< UTC, ISO 8601
  std::string mission_json;         ///< the auvplan-mission/1 text as posted
  std::string state_json;           ///< an auvplan-state/1 snapshot: the state after state_event_id
  std::int64_t state_event_id = 0;  ///< the last event the snapshot includes (0: none)
  std::int64_t last_event_id = 0;   ///< the mission's last event (0: none)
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
  /// One transaction: the event, the plan made for it (if any) and, when `snapshot` is given,
  /// the state after this event as the mission's new snapshot. Returns {event id, plan id
  /// or 0}.
  std::pair<std::int64_t, std::int64_t> add_event(std::int64_t mission_id,
                                                  const std::string& event_json,
                                                  const std::optional<std::string>& snapshot,
                                                  const std::optional<std::string>& plan_json);

  /// The state after event `event_id` as the mission's snapshot, unless the stored one is
  /// as recent already (snapshots only move forward).
  void write_snapshot(std::int64_t mission_id, const std::string& state_json,
                      std::int64_t event_id);

  std::optional<PlanRecord> current_plan(std::int64_t mission_id);
  /// The mission's events with an id above `after_id`, in order, `limit` at the most.
  std::vector<EventRecord> events(std::int64_t mission_id, std::int64_t after_id = 0,
                                  std::int64_t limit = -1);
  /// The mission's plans with an id above `after_id`, in order, `limit` at the most.
  std::vector<PlanRecord> plans(std::int64_t mission_id, std::int64_t after_id = 0,
                                std::int64_t limit = -1);

  /// What this connection has written since it opened: the cost of the write path, which
  /// must not grow with a mission's history.
  struct WriteStats {
    std::int64_t snapshots = 0;      ///< missions rows (re)written with a state
    std::int64_t bytes = 0;          ///< bytes of JSON text written (events, states, plans)
    std::int64_t pages_written = 0;  ///< database pages written to the WAL (SQLite's count)
  };
  WriteStats write_stats();

 private:
  void exec(const char* sql);
  void check_integrity();
  void migrate();
  WriteStats stats_;  // under mutex_
  sqlite3* db_ = nullptr;
  std::mutex mutex_;           // the writing connection, used by one request at a time
  sqlite3* reader_ = nullptr;  // the reads' connection (query_only)
  std::mutex reader_mutex_;
};

}  // namespace auvplan::service
