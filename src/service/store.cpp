#include "auvplan/service/store.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sqlite3.h>
#include <unistd.h>

#include "auvplan/model/errors.hpp"

namespace auvplan::service {
namespace {

// Every message about the store names its file: a server may be given several.
std::string db_name(sqlite3* db) {
  const char* name = sqlite3_db_filename(db, "main");
  return name != nullptr ? name : "?";
}

// A prepared statement that finalizes itself; every error becomes an IoError.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int k, std::int64_t v) {
    if (sqlite3_bind_int64(stmt_, k, v) != SQLITE_OK) fail("bind");
    return *this;
  }
  Statement& bind(int k, const std::string& v) {
    if (sqlite3_bind_text(stmt_, k, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) !=
        SQLITE_OK) {
      fail("bind");
    }
    return *this;
  }
  Statement& bind_null(int k) {
    if (sqlite3_bind_null(stmt_, k) != SQLITE_OK) fail("bind");
    return *this;
  }
  /// True while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
  }
  std::int64_t integer(int c) const { return sqlite3_column_int64(stmt_, c); }
  bool is_null(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  std::string text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, c));
    return p == nullptr ? std::string()
                        : std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c)));
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw IoError(fmt::format("database \"{}\": {}: {}", db_name(db_), what, sqlite3_errmsg(db_)));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back when an exception leaves the scope.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { run("BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() {
    run("COMMIT");
    done_ = true;
  }

 private:
  void run(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err != nullptr ? err : "unknown error";
      sqlite3_free(err);
      throw IoError(fmt::format("database \"{}\": {}: {}", db_name(db_), sql, msg));
    }
  }
  sqlite3* db_;
  bool done_ = false;
};

constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

}  // namespace

Store::Store(const std::string& path) {
  // Created here, 0600, when missing: SQLite would make it (and then its -wal and -shm,
  // which take the database's mode) readable by everyone under the usual umask.
  if (const int fd =
          ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
      fd >= 0) {
    ::close(fd);
  }
  if (sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw IoError(fmt::format("cannot open database \"{}\": {}", path, msg));
  }
  sqlite3_busy_timeout(db_, 5000);
  try {
    // SQLite opens a write-protected file read-only without a word; every write would fail.
    if (sqlite3_db_readonly(db_, "main") == 1) {
      throw IoError(fmt::format("database \"{}\" is read-only; the service writes to it", path));
    }
    // WAL with synchronous=FULL: a commit is on disk before sqlite3_step returns.
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=FULL");
    exec("PRAGMA foreign_keys=ON");
    check_integrity();
    exec(
        "CREATE TABLE IF NOT EXISTS missions (id INTEGER PRIMARY KEY, name TEXT NOT NULL, "
        "created TEXT NOT NULL, mission_json TEXT NOT NULL, state_json TEXT NOT NULL, "
        "state_event_id INTEGER NOT NULL DEFAULT 0)");
    exec(
        "CREATE TABLE IF NOT EXISTS events (id INTEGER PRIMARY KEY, mission_id INTEGER NOT NULL "
        "REFERENCES missions(id), created TEXT NOT NULL, event_json TEXT NOT NULL)");
    exec(
        "CREATE TABLE IF NOT EXISTS plans (id INTEGER PRIMARY KEY, mission_id INTEGER NOT NULL "
        "REFERENCES missions(id), event_id INTEGER REFERENCES events(id), created TEXT NOT NULL, "
        "plan_json TEXT NOT NULL)");
    exec("CREATE INDEX IF NOT EXISTS events_by_mission ON events(mission_id, id)");
    exec("CREATE INDEX IF NOT EXISTS plans_by_mission ON plans(mission_id, id)");
    migrate();
    // A write that reaches the disk, so that a folder without write access (the -wal file)
    // or a full disk is refused at start rather than as a 500 on every later request.
    exec("BEGIN IMMEDIATE");
    exec("CREATE TABLE auvplan_write_check (x)");
    exec("DROP TABLE auvplan_write_check");
    exec("COMMIT");
    // Reads through a connection of their own: in WAL mode they see every committed write
    // and do not wait for a write's fsync (4-8 ms here), which on one connection held every
    // read of every mission behind it (bench/load_test.py --phase mixed).
    if (sqlite3_open_v2(path.c_str(), &reader_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX,
                        nullptr) != SQLITE_OK) {
      throw IoError(fmt::format("cannot open database \"{}\" for reading: {}", path,
                                reader_ != nullptr ? sqlite3_errmsg(reader_) : "out of memory"));
    }
    sqlite3_busy_timeout(reader_, 5000);
    if (sqlite3_exec(reader_, "PRAGMA query_only=1", nullptr, nullptr, nullptr) != SQLITE_OK) {
      throw IoError(fmt::format("database \"{}\": {}", path, sqlite3_errmsg(reader_)));
    }
  } catch (...) {
    sqlite3_close(reader_);
    sqlite3_close(db_);
    throw;
  }
}

Store::~Store() {
  sqlite3_close(reader_);
  sqlite3_close(db_);
}

void Store::check_integrity() {
  // quick_check reads every page (not the indexes' contents against the tables): damaged
  // pages in mid-file otherwise show up only when a query reaches them.
  Statement st(db_, "PRAGMA quick_check(5)");
  std::string problems;
  while (st.step()) {
    const std::string row = st.text(0);
    if (row == "ok") return;
    problems += (problems.empty() ? "" : "; ") + row;
  }
  throw IoError(
      fmt::format("database \"{}\" is damaged (PRAGMA quick_check: {}); restore it "
                  "from a backup",
                  db_name(db_), problems.empty() ? "no result" : problems));
}

// A database written before events became the record has no state_event_id: each of its
// states was rewritten on every event, so it is the state after the mission's latest event.
void Store::migrate() {
  auto has_column = [this] {
    Statement st(db_, "SELECT 1 FROM pragma_table_info('missions') WHERE name = 'state_event_id'");
    return st.step();
  };
  if (has_column()) return;
  Transaction tx(db_);
  if (has_column()) return;  // another process migrated it first
  exec("ALTER TABLE missions ADD COLUMN state_event_id INTEGER NOT NULL DEFAULT 0");
  exec(
      "UPDATE missions SET state_event_id = COALESCE((SELECT MAX(id) FROM events e WHERE "
      "e.mission_id = missions.id), 0)");
  tx.commit();
}

void Store::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err != nullptr ? err : "unknown error";
    sqlite3_free(err);
    throw IoError(fmt::format("database \"{}\": {} ({})", db_name(db_), msg, sql));
  }
}

std::int64_t Store::create_mission(const std::string& name, const std::string& mission_json,
                                   const std::string& state_json) {
  const std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement st(db_, fmt::format("INSERT INTO missions (name, created, mission_json, state_json) "
                                "VALUES (?1, {}, ?2, ?3)",
                                kNow)
                        .c_str());
  st.bind(1, name).bind(2, mission_json).bind(3, state_json).step();
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  stats_.bytes += static_cast<std::int64_t>(name.size() + mission_json.size() + state_json.size());
  tx.commit();
  return id;
}

namespace {
// The columns both mission queries start with; mission() appends the two JSON documents.
constexpr const char* kMissionColumns =
    "SELECT id, name, created, (SELECT COUNT(*) FROM events e WHERE e.mission_id = m.id), "
    "(SELECT COUNT(*) FROM plans p WHERE p.mission_id = m.id)";

MissionRecord mission_row(const Statement& st) {
  MissionRecord r;
  r.id = st.integer(0);
  r.name = st.text(1);
  r.created = st.text(2);
  r.events = st.integer(3);
  r.plans = st.integer(4);
  return r;
}
}  // namespace

std::vector<MissionRecord> Store::list_missions() {
  const std::lock_guard lock(reader_mutex_);
  Statement st(reader_, fmt::format("{} FROM missions m ORDER BY id", kMissionColumns).c_str());
  std::vector<MissionRecord> out;
  while (st.step()) out.push_back(mission_row(st));
  return out;
}

std::optional<MissionRecord> Store::mission(std::int64_t id) {
  const std::lock_guard lock(reader_mutex_);
  Statement st(reader_, fmt::format("{}, mission_json, state_json, state_event_id, (SELECT "
                                    "COALESCE(MAX(id), 0) FROM events e WHERE e.mission_id = m.id) "
                                    "FROM missions m WHERE id = ?1",
                                    kMissionColumns)
                            .c_str());
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  MissionRecord r = mission_row(st);
  r.mission_json = st.text(5);
  r.state_json = st.text(6);
  r.state_event_id = st.integer(7);
  r.last_event_id = st.integer(8);
  return r;
}

std::int64_t Store::add_plan(std::int64_t mission_id, const std::string& plan_json) {
  const std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement st(db_, fmt::format("INSERT INTO plans (mission_id, event_id, created, plan_json) "
                                "VALUES (?1, NULL, {}, ?2)",
                                kNow)
                        .c_str());
  st.bind(1, mission_id).bind(2, plan_json).step();
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  tx.commit();
  stats_.bytes += static_cast<std::int64_t>(plan_json.size());
  return id;
}

std::pair<std::int64_t, std::int64_t> Store::add_event(
    std::int64_t mission_id, const std::string& event_json,
    const std::optional<std::string>& snapshot, const std::optional<std::string>& plan_json) {
  const std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement ev(
      db_,
      fmt::format("INSERT INTO events (mission_id, created, event_json) VALUES (?1, {}, ?2)", kNow)
          .c_str());
  ev.bind(1, mission_id).bind(2, event_json).step();
  const std::int64_t event_id = sqlite3_last_insert_rowid(db_);
  std::int64_t bytes = static_cast<std::int64_t>(event_json.size());
  // Only now and then: rewriting the whole state on every event made an event's cost grow
  // with the mission's history.
  if (snapshot) {
    Statement up(db_, "UPDATE missions SET state_json = ?1, state_event_id = ?2 WHERE id = ?3");
    up.bind(1, *snapshot).bind(2, event_id).bind(3, mission_id).step();
    bytes += static_cast<std::int64_t>(snapshot->size());
  }
  std::int64_t plan_id = 0;
  if (plan_json) {
    Statement pl(db_, fmt::format("INSERT INTO plans (mission_id, event_id, created, plan_json) "
                                  "VALUES (?1, ?2, {}, ?3)",
                                  kNow)
                          .c_str());
    pl.bind(1, mission_id).bind(2, event_id).bind(3, *plan_json).step();
    plan_id = sqlite3_last_insert_rowid(db_);
    bytes += static_cast<std::int64_t>(plan_json->size());
  }
  tx.commit();
  stats_.bytes += bytes;
  stats_.snapshots += snapshot ? 1 : 0;
  return {event_id, plan_id};
}

void Store::write_snapshot(std::int64_t mission_id, const std::string& state_json,
                           std::int64_t event_id) {
  const std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement up(db_,
               "UPDATE missions SET state_json = ?1, state_event_id = ?2 WHERE id = ?3 AND "
               "state_event_id < ?2");
  up.bind(1, state_json).bind(2, event_id).bind(3, mission_id).step();
  const bool written = sqlite3_changes(db_) > 0;
  tx.commit();
  if (written) {
    stats_.bytes += static_cast<std::int64_t>(state_json.size());
    ++stats_.snapshots;
  }
}

namespace {
PlanRecord plan_row(const Statement& st) {
  PlanRecord p;
  p.id = st.integer(0);
  p.mission_id = st.integer(1);
  if (!st.is_null(2)) p.event_id = st.integer(2);
  p.created = st.text(3);
  p.plan_json = st.text(4);
  return p;
}
}  // namespace

std::optional<PlanRecord> Store::current_plan(std::int64_t mission_id) {
  const std::lock_guard lock(reader_mutex_);
  Statement st(
      reader_,
      "SELECT id, mission_id, event_id, created, plan_json FROM plans WHERE mission_id = ?1 "
      "ORDER BY id DESC LIMIT 1");
  st.bind(1, mission_id);
  if (!st.step()) return std::nullopt;
  return plan_row(st);
}

// A negative limit is SQLite's "no limit".
std::vector<EventRecord> Store::events(std::int64_t mission_id, std::int64_t after_id,
                                       std::int64_t limit) {
  const std::lock_guard lock(reader_mutex_);
  Statement st(reader_,
               "SELECT id, mission_id, created, event_json FROM events WHERE mission_id = ?1 AND "
               "id > ?2 ORDER BY id LIMIT ?3");
  st.bind(1, mission_id).bind(2, after_id).bind(3, limit);
  std::vector<EventRecord> out;
  while (st.step()) out.push_back({st.integer(0), st.integer(1), st.text(2), st.text(3)});
  return out;
}

std::vector<PlanRecord> Store::plans(std::int64_t mission_id, std::int64_t after_id,
                                     std::int64_t limit) {
  const std::lock_guard lock(reader_mutex_);
  Statement st(
      reader_,
      "SELECT id, mission_id, event_id, created, plan_json FROM plans WHERE mission_id = ?1 "
      "AND id > ?2 ORDER BY id LIMIT ?3");
  st.bind(1, mission_id).bind(2, after_id).bind(3, limit);
  std::vector<PlanRecord> out;
  while (st.step()) out.push_back(plan_row(st));
  return out;
}

Store::WriteStats Store::write_stats() {
  const std::lock_guard lock(mutex_);
  int current = 0;
  int highwater = 0;
  if (sqlite3_db_status(db_, SQLITE_DBSTATUS_CACHE_WRITE, &current, &highwater, 0) != SQLITE_OK) {
    throw IoError(fmt::format("database \"{}\": cannot read its write count", db_name(db_)));
  }
  WriteStats s = stats_;
  s.pages_written = current;
  return s;
}

}  // namespace auvplan::service
