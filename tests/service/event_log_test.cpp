// Events are the record: a POST event writes its event row only, the mission's state is
// stored as a snapshot now and then, and a mission loaded again (restart, eviction) is
// rebuilt from its snapshot plus the events after it. Through Service::handle (no socket)
// on a real SQLite file; the database is also read directly with sqlite3.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/state_json.hpp"
#include "auvplan/model/mission.hpp"
#include "auvplan/replan/events.hpp"
#include "auvplan/service/service.hpp"
#include "replan/fixtures.hpp"

namespace auvplan::service {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "auvplan-events-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() { fs::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const char* name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

ServiceOptions options(const std::string& db) {
  ServiceOptions o;
  o.db = db;
  o.planner = "repair";
  o.plan_time_limit = 0.2;
  return o;
}

json call(Service& s, const std::string& method, const std::string& path, const std::string& body,
          int expect) {
  const Response r = s.handle(method, path, body);
  EXPECT_EQ(r.status, expect) << method << " " << path << " " << body << ": " << r.body;
  return r.body.empty() ? json() : json::parse(r.body);
}

std::int64_t create_square(Service& s) {
  return call(s, "POST", "/missions", mission_spec_to_json(testing::square_spec()).dump(),
              201)["id"]
      .get<std::int64_t>();
}

// Event k of a history whose state grows with every event (changed, slower): the state
// after a few thousand of them is tens of KB. The vehicle goes from A to D first (a waypoint
// is visited once). `growing` false: time reports only after that, so that the state stays
// far smaller than 64 events.
json event(int k, bool growing) {
  const double elapsed = 0.01 * k;
  if (k == 0) return {{"type", "position"}, {"elapsed", elapsed}, {"at", "D"}};
  if (!growing) return {{"type", "time"}, {"elapsed", elapsed}, {"time_available", 5000 + k}};
  switch (k % 4) {
    case 0:
      return {{"type", "task_changed"}, {"elapsed", elapsed}, {"task", "ac"}, {"risk", 1 + k % 7}};
    case 1:
      return {{"type", "task_changed"}, {"elapsed", elapsed}, {"task", "ab"}, {"priority", k % 9}};
    case 2:
      return {{"type", "edge_slower"}, {"elapsed", elapsed}, {"edge", {"D", "C"}}, {"factor", 1}};
    default:
      return {{"type", "time"}, {"elapsed", elapsed}, {"time_available", 5000 + k}};
  }
}

void post_events(Service& s, std::int64_t id, int from, int to, bool growing) {
  for (int k = from; k < to; ++k) {
    json e = event(k, growing);
    e["replan"] = false;
    call(s, "POST", fmt::format("/missions/{}/events", id), e.dump(), 201);
  }
}

// The state those events lead to, folded here from the initial state through apply_event.
json folded_state(int count, bool growing) {
  const Mission mission(testing::square_spec());
  MissionState state;
  state.visited = {mission.spec().start};
  for (int k = 0; k < count; ++k) {
    apply_event(state, event_from_json(event(k, growing), "test"), mission, "test");
  }
  return state_to_json(state);
}

json state_of(Service& s, std::int64_t id) {
  return call(s, "GET", fmt::format("/missions/{}/state", id), "", 200)["state"];
}

// Direct reads of the database file, beside the service's own connection.
class Db {
 public:
  explicit Db(const std::string& path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("sqlite3_open");
    sqlite3_busy_timeout(db_, 5000);
  }
  ~Db() { sqlite3_close(db_); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err != nullptr ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error(sql + ": " + msg);
    }
  }
  std::int64_t integer(const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      throw std::runtime_error(sql + ": " + sqlite3_errmsg(db_));
    }
    const std::int64_t v = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int64(st, 0) : -1;
    sqlite3_finalize(st);
    return v;
  }

 private:
  sqlite3* db_ = nullptr;
};

// Counts every write of a missions row, whoever makes it, in a table of the same file.
void count_mission_writes(Db& db) {
  db.exec("CREATE TABLE mission_writes (n INTEGER NOT NULL)");
  db.exec("INSERT INTO mission_writes VALUES (0)");
  db.exec(
      "CREATE TRIGGER count_mission_writes AFTER UPDATE ON missions BEGIN UPDATE mission_writes "
      "SET n = n + 1; END");
}

constexpr int kN = 3 * static_cast<int>(kSnapshotMinEvents) + 37;  // not a multiple of K

TEST(EventLog, MissionRowWrittenOnlyAtSnapshots) {
  const TempDir dir;
  const std::string path = dir.file("events.db");
  Service service(options(path));
  const std::int64_t id = create_square(service);
  Db db(path);
  count_mission_writes(db);
  post_events(service, id, 0, kN, false);

  // One write per kSnapshotMinEvents events (this state is far smaller than 64 events), not
  // one per event; the snapshot is the state after the last multiple of K.
  EXPECT_EQ(db.integer("SELECT n FROM mission_writes"), kN / kSnapshotMinEvents);
  EXPECT_EQ(service.write_stats().snapshots, kN / kSnapshotMinEvents);
  const std::int64_t last = db.integer("SELECT MAX(id) FROM events");
  EXPECT_EQ(last, kN);
  EXPECT_EQ(db.integer(fmt::format("SELECT state_event_id FROM missions WHERE id = {}", id)),
            (kN / kSnapshotMinEvents) * kSnapshotMinEvents);
  // Every event is stored as posted, in order.
  EXPECT_EQ(db.integer("SELECT COUNT(*) FROM events"), kN);
}

TEST(EventLog, RestartRebuildsTheLiveState) {
  const TempDir dir;
  const std::string path = dir.file("events.db");
  json live;
  json mission_view;
  std::int64_t id = 0;
  {
    Service service(options(path));
    id = create_square(service);
    post_events(service, id, 0, kN, true);
    live = state_of(service, id);
    mission_view = call(service, "GET", fmt::format("/missions/{}", id), "", 200)["state"];
  }
  EXPECT_EQ(live, folded_state(kN, true));
  EXPECT_EQ(mission_view, live);
  {
    // The snapshot is older than the last event: the restart has events to replay.
    Db db(path);
    EXPECT_LT(db.integer(fmt::format("SELECT state_event_id FROM missions WHERE id = {}", id)),
              db.integer("SELECT MAX(id) FROM events"));
  }
  Service restarted(options(path));
  EXPECT_EQ(call(restarted, "GET", fmt::format("/missions/{}", id), "", 200)["state"], live);
  EXPECT_EQ(state_of(restarted, id), live);
  // And it goes on from there as the live one would have.
  post_events(restarted, id, kN, kN + 5, true);
  EXPECT_EQ(state_of(restarted, id), folded_state(kN + 5, true));
}

TEST(EventLog, ReloadAfterEvictionRebuildsTheLiveState) {
  const TempDir dir;
  const std::string path = dir.file("events.db");
  ServiceOptions o = options(path);
  o.memory_budget = 1;  // room for no mission: each one loaded drops the others
  Service service(o);
  const std::int64_t first = create_square(service);
  const std::int64_t second = create_square(service);
  post_events(service, first, 0, kN, true);
  const json live = state_of(service, first);
  ASSERT_EQ(live, folded_state(kN, true));
  Db db(path);
  const std::string snapshot_at =
      fmt::format("SELECT state_event_id FROM missions WHERE id = {}", first);
  ASSERT_LT(db.integer(snapshot_at), db.integer("SELECT MAX(id) FROM events"));

  post_events(service, second, 0, 1, true);  // loads the second, evicts the first
  ASSERT_EQ(service.loaded_missions(), 1U);
  // Dropped with its state stored, so reading it needs no load and a load replays nothing.
  EXPECT_EQ(db.integer(snapshot_at), kN);
  EXPECT_EQ(state_of(service, first), live);
  EXPECT_EQ(call(service, "GET", fmt::format("/missions/{}", first), "", 200)["state"], live);
  EXPECT_EQ(service.loaded_missions(), 1U);

  post_events(service, first, kN, kN + 3, true);  // loaded again, the second dropped
  EXPECT_EQ(state_of(service, first), folded_state(kN + 3, true));
  post_events(service, second, 1, 2, true);  // and the first dropped again
  // Event ids are the database's: the second's event took kN + 1.
  EXPECT_EQ(db.integer(snapshot_at), kN + 4);
  EXPECT_EQ(state_of(service, first), folded_state(kN + 3, true));
}

// What one event costs the store, in SQLite's own count of pages written and in bytes,
// must not depend on how many events came before it.
TEST(EventLog, EventCostDoesNotGrowWithHistory) {
  const TempDir dir;
  Service service(options(dir.file("events.db")));
  const std::int64_t id = create_square(service);
  constexpr int kEvents = 3000;
  constexpr int kWindow = 500;
  // Over the first and the last kWindow events: pages written per event, snapshots included,
  // and the most an event without a snapshot wrote.
  double early_pages = 0.0;
  double late_pages = 0.0;
  std::int64_t late_max = 0;
  std::int64_t late_bytes = 0;
  std::int64_t late_event_bytes = 0;
  for (int k = 0; k < kEvents; ++k) {
    json e = event(k, true);
    e["replan"] = false;
    const Store::WriteStats before = service.write_stats();
    call(service, "POST", fmt::format("/missions/{}/events", id), e.dump(), 201);
    const Store::WriteStats after = service.write_stats();
    const std::int64_t pages = after.pages_written - before.pages_written;
    if (k < kWindow) early_pages += static_cast<double>(pages) / kWindow;
    if (k < kEvents - kWindow) continue;
    late_pages += static_cast<double>(pages) / kWindow;
    if (after.snapshots == before.snapshots) late_max = std::max(late_max, pages);
    late_bytes += after.bytes - before.bytes;
    late_event_bytes += static_cast<std::int64_t>(e.dump().size());
  }
  // Rewriting the state would take this many pages (its text overflows into pages of its own).
  const std::int64_t state_pages = static_cast<std::int64_t>(state_of(service, id).dump().size()) /
                                   Db(dir.file("events.db")).integer("PRAGMA page_size");
  ASSERT_GE(state_pages, 8);
  // An event row and its index entry (2 pages; a few more when a b-tree page splits), the
  // same late as early; a snapshot now and then adds little.
  EXPECT_LE(late_pages, early_pages + 0.5) << "early " << early_pages;
  EXPECT_LT(late_max, state_pages);
  // Snapshots included, the last events wrote about what they were, not their state.
  EXPECT_LE(late_bytes, 3 * late_event_bytes) << "events " << late_event_bytes;
}

// A database from before events were the record: its state was rewritten on every event,
// so it counts as a snapshot at the mission's latest event (not replayed on top of it).
TEST(EventLog, OldDatabaseMigrates) {
  const TempDir dir;
  const std::string path = dir.file("old.db");
  constexpr int kOld = 10;
  const std::string mission = mission_spec_to_json(testing::square_spec()).dump();
  {
    Db db(path);
    db.exec(
        "CREATE TABLE missions (id INTEGER PRIMARY KEY, name TEXT NOT NULL, created TEXT NOT "
        "NULL, mission_json TEXT NOT NULL, state_json TEXT NOT NULL)");
    db.exec(
        "CREATE TABLE events (id INTEGER PRIMARY KEY, mission_id INTEGER NOT NULL REFERENCES "
        "missions(id), created TEXT NOT NULL, event_json TEXT NOT NULL)");
    db.exec(
        "CREATE TABLE plans (id INTEGER PRIMARY KEY, mission_id INTEGER NOT NULL REFERENCES "
        "missions(id), event_id INTEGER REFERENCES events(id), created TEXT NOT NULL, plan_json "
        "TEXT NOT NULL)");
    std::string escaped;  // an SQL string literal's body
    for (const char c : mission) escaped += c == '\'' ? std::string("''") : std::string(1, c);
    db.exec(fmt::format("INSERT INTO missions VALUES (1, 'square', 'then', '{}', '{}')", escaped,
                        folded_state(kOld, true).dump()));
    db.exec(fmt::format("INSERT INTO missions VALUES (2, 'square', 'then', '{}', '{}')", escaped,
                        folded_state(0, true).dump()));
    for (int k = 0; k < kOld; ++k) {
      db.exec(
          fmt::format("INSERT INTO events (mission_id, created, event_json) VALUES "
                      "(1, 'then', '{}')",
                      event(k, true).dump()));
    }
  }
  Service service(options(path));
  {
    Db db(path);
    EXPECT_EQ(db.integer("SELECT state_event_id FROM missions WHERE id = 1"), kOld);
    EXPECT_EQ(db.integer("SELECT state_event_id FROM missions WHERE id = 2"), 0);
  }
  EXPECT_EQ(state_of(service, 1), folded_state(kOld, true));
  post_events(service, 1, kOld, kOld + 2, true);
  EXPECT_EQ(state_of(service, 1), folded_state(kOld + 2, true));
  EXPECT_EQ(state_of(service, 2), folded_state(0, true));
}

// A snapshot that already includes the events after its state_event_id (as an older
// version writing to a migrated database would leave it) is a damaged store, not a bad
// request: the replay's refusal is a 500 naming the mission.
TEST(EventLog, EventsThatDoNotReplayAreAStorageError) {
  const TempDir dir;
  const std::string path = dir.file("events.db");
  {
    Service service(options(path));
    const std::int64_t id = create_square(service);
    call(service, "POST", fmt::format("/missions/{}/events", id),
         R"({"type": "edge_closed", "edge": ["A", "D"], "replan": false})", 201);
    const json closed = state_of(service, id);
    ASSERT_EQ(closed["closed"].size(), 1U);
    Db db(path);
    db.exec(fmt::format("UPDATE missions SET state_json = '{}', state_event_id = 0 WHERE id = {}",
                        closed.dump(), id));
  }
  Service restarted(options(path));
  const Response r = restarted.handle("GET", "/missions/1/state", "");
  EXPECT_EQ(r.status, 500) << r.body;
  EXPECT_NE(r.body.find("mission 1: the stored events do not rebuild its state"), std::string::npos)
      << r.body;
}

TEST(EventLog, EventReplyIsASummary) {
  const TempDir dir;
  Service service(options(dir.file("events.db")));
  const std::int64_t id = create_square(service);
  post_events(service, id, 0, 400, true);
  const json reply = call(
      service, "POST", fmt::format("/missions/{}/events", id),
      R"({"type": "position", "elapsed": 10, "edge": {"from": "D", "to": "C", "fraction": 0.25},
               "replan": false})",
      201);
  EXPECT_FALSE(reply.contains("state"));
  const json& s = reply["summary"];
  EXPECT_EQ(s["on_edge"], json({{"from", "D"}, {"to", "C"}, {"fraction", 0.25}}));
  EXPECT_DOUBLE_EQ(s["elapsed"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(s["time_left"].get<double>(), 5000 + 399 - 10.0);
  const json full = state_of(service, id);
  EXPECT_EQ(s["counts"]["visited"], full["visited"].size());
  EXPECT_EQ(s["counts"]["changed"], full["changed"].size());
  EXPECT_EQ(s["counts"]["slower"], full["slower"].size());
  // The reply does not grow with the history; the state it summarises does.
  EXPECT_LT(reply.dump().size(), 400U);
  EXPECT_GT(full.dump().size(), 5000U);
  const json got = call(service, "GET", fmt::format("/missions/{}/state", id), "", 200);
  EXPECT_EQ(got["event_id"], reply["event_id"]);
}

}  // namespace
}  // namespace auvplan::service
