#include "auvplan/service/service.hpp"

#include <fmt/format.h>
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <future>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "auvplan/io/json_reader.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/io/state_json.hpp"
#include "auvplan/load/load.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/model/mission_spec.hpp"
#include "auvplan/replan/events.hpp"
#include "auvplan/replan/replan.hpp"

namespace auvplan::service {

using nlohmann::json;

namespace {

struct HttpError {
  HttpError(int s, std::string m, std::string a = {})
      : status(s), message(std::move(m)), allow(std::move(a)) {}
  int status;
  std::string message;
  std::string allow;  // the Allow header of a 405 or an OPTIONS reply
};

// Replaced, not thrown: a request path or id may hold invalid UTF-8, echoed in a 404.
Response reply(int status, const json& body) {
  return {status, body.dump(-1, ' ', false, json::error_handler_t::replace), ""};
}
Response error(int status, const std::string& message) {
  return reply(status, json{{"error", message}});
}

// A history page's size unless the request says (limit=N), and the most it may ask for.
constexpr std::int64_t kHistoryPage = 100;
constexpr std::int64_t kHistoryPageMax = 10000;

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < path.size()) {
    while (i < path.size() && path[i] == '/') ++i;
    const std::size_t j = path.find('/', i);
    const std::size_t end = j == std::string::npos ? path.size() : j;
    if (end > i) out.push_back(path.substr(i, end - i));
    i = end;
  }
  return out;
}

std::int64_t parse_id(const std::string& s) {
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v <= 0) {
    throw HttpError{404, fmt::format("no mission \"{}\" (mission ids are positive integers)", s)};
  }
  return v;
}

// The one load pipeline, on a request body or a stored mission: auvplan-mission/1 only, and
// no environment section may name a file (the service reads none).
std::shared_ptr<const Mission> build_mission(const std::string& text, const std::string& source) {
  return std::make_shared<const Mission>(load_problem_text(
      text, source, LoadOptions{.mission_json_only = true, .refuse_files = true}));
}

json parse_body(const std::string& body, const std::string& source) {
  return parse_json_text(body, source);
}

}  // namespace

struct Service::Live {
  std::mutex mutex;
  bool loaded = false;
  std::atomic<std::size_t> bytes{0};  // the mission's matrices once loaded (set under mutex)
  std::uint64_t last_used = 0;        // under live_mutex_
  std::shared_ptr<const Mission> mission;
  struct State {
    MissionState state;
    std::int64_t event_id = 0;  // the last event it includes (0: none)
  };
  // Replaced, never changed in place (under mutex, and the pointer under state_mutex too),
  // so that a read of the state does not wait for a plan running on the mission.
  std::shared_ptr<const State> state;
  std::mutex state_mutex;
  std::optional<Route> plan;
  // What was posted since the stored snapshot (under mutex), for snapshot_due.
  std::size_t snapshot_bytes = 0;
  std::size_t events_since_snapshot = 0;
  std::size_t event_bytes_since_snapshot = 0;

  std::shared_ptr<const State> current_state() {
    const std::lock_guard lock(state_mutex);
    return state;
  }
  void publish(MissionState next, std::int64_t event_id) {
    auto p = std::make_shared<const State>(State{std::move(next), event_id});
    const std::lock_guard lock(state_mutex);
    state = std::move(p);
  }
};

bool snapshot_due(std::size_t events_since, std::size_t event_bytes_since,
                  std::size_t snapshot_bytes) {
  return events_since >= kSnapshotMinEvents && event_bytes_since >= snapshot_bytes;
}

namespace {

// Checked before the store opens: a bad default planner would only show up as a 400 on
// every later event, and SQLite opens an empty name as a private temporary database.
const ServiceOptions& checked(const ServiceOptions& o) {
  if (o.db.empty()) throw InputError("", "--db", "must name a database file");
  check_replan_planner(o.planner);
  return o;
}

}  // namespace

Service::Service(ServiceOptions options) : options_(checked(options)), store_(options_.db) {}
Service::~Service() = default;

std::shared_ptr<Service::Live> Service::live(std::int64_t id) {
  std::shared_ptr<Live> entry;
  {
    const std::lock_guard lock(live_mutex_);
    if (const auto it = live_.find(id); it != live_.end()) entry = it->second;
  }
  // Only missions that exist get an entry, so unknown ids cannot grow the map.
  if (!entry && !store_.mission(id)) throw HttpError{404, fmt::format("no mission {}", id)};
  Evicted evicted;
  {
    const std::lock_guard lock(live_mutex_);
    auto& slot = live_[id];
    if (!slot) slot = entry ? entry : std::make_shared<Live>();
    slot->last_used = ++use_clock_;
    entry = slot;
    evicted = evict_over_budget();
  }
  retire(std::move(evicted));
  return entry;
}

// Drops the least recently used missions nobody is using until the loaded ones fit the
// budget; a dropped mission is loaded again from the store on its next request. An entry
// only the map holds cannot be reached but through live_mutex_, so two requests never work
// on two copies of one mission. Under live_mutex_; the caller retires what it returns once
// it has released that lock.
Service::Evicted Service::evict_over_budget() {
  Evicted evicted;
  std::size_t total = 0;
  for (const auto& [id, e] : live_) total += e->bytes;
  while (total > options_.memory_budget) {
    auto victim = live_.end();
    for (auto it = live_.begin(); it != live_.end(); ++it) {
      if (it->second.use_count() == 1 && it->second->bytes > 0 &&
          (victim == live_.end() || it->second->last_used < victim->second->last_used)) {
        victim = it;
      }
    }
    if (victim == live_.end()) break;  // all in use: over budget until they finish
    total -= victim->second->bytes;
    evicted.emplace_back(victim->first, std::move(victim->second));
    live_.erase(victim);
  }
  return evicted;
}

// Stores the state of each mission dropped, when it has events the stored snapshot lacks,
// so that a read of it is answered from the store and its next load replays nothing; then
// frees them. Outside live_mutex_ (a write waits for the disk): a request for one of these
// missions meanwhile loads it from the store, whose snapshots only move forward.
void Service::retire(Evicted evicted) {
  if (evicted.empty()) return;
  for (const auto& [id, entry] : evicted) {
    const auto current = entry->current_state();
    if (!current || entry->events_since_snapshot == 0) continue;
    try {
      store_.write_snapshot(id, state_to_json(current->state).dump(), current->event_id);
    } catch (const IoError&) {
      // Not this request's write, and nothing is lost: the events are the record and the
      // next load replays them.
    }
  }
  evicted.clear();
  // The freed matrices go back to the kernel: `serve` keeps freed memory in the heap
  // (retain_freed_memory) and each worker thread has its own malloc arena, so without a
  // trim every arena would keep its own peak. Evictions are rare (only over the budget).
  malloc_trim(0);
}

std::size_t Service::loaded_missions() {
  const std::lock_guard lock(live_mutex_);
  std::size_t n = 0;
  for (const auto& [id, e] : live_) n += e->bytes > 0 ? 1 : 0;
  return n;
}

// Loads a mission's live state from the store on first use (also after a restart or an
// eviction): its snapshot, then the events after it through apply_event, as post_event
// applied them, so the state rebuilt is the state that was live.
void Service::load(Live& entry, std::int64_t id) {
  if (entry.loaded) return;
  const auto rec = store_.mission(id);
  if (!rec) throw HttpError{404, fmt::format("no mission {}", id)};
  entry.mission = build_mission(rec->mission_json, fmt::format("mission {}", id));
  MissionState state = state_from_json(json::parse(rec->state_json), "stored state");
  std::int64_t event_id = rec->state_event_id;
  entry.snapshot_bytes = rec->state_json.size();
  entry.events_since_snapshot = 0;
  entry.event_bytes_since_snapshot = 0;
  for (const auto& e : store_.events(id, rec->state_event_id)) {
    const std::string source = fmt::format("stored event {}", e.id);
    try {
      apply_event(state, event_from_json(json::parse(e.event_json), source), *entry.mission,
                  source);
    } catch (const InputError& err) {
      // It applied when it was posted: the store, not this request, is wrong (a 500).
      throw IoError(
          fmt::format("mission {}: the stored events do not rebuild its state "
                      "(snapshot at event {}): {}",
                      id, rec->state_event_id, err.what()));
    }
    event_id = e.id;
    ++entry.events_since_snapshot;
    entry.event_bytes_since_snapshot += e.event_json.size();
  }
  entry.publish(std::move(state), event_id);
  if (const auto p = store_.current_plan(id)) {
    entry.plan = route_from_json(json::parse(p->plan_json)["plan"], *entry.mission, "stored plan");
  }
  entry.loaded = true;
  const double n = static_cast<double>(entry.mission->size());
  entry.bytes = static_cast<std::size_t>(kMatrixBytesPerPair * n * n) + 1;
  // Room for this one is made now, not at the next request.
  Evicted evicted;
  {
    const std::lock_guard lock(live_mutex_);
    evicted = evict_over_budget();
  }
  retire(std::move(evicted));
}

Response Service::handle(const std::string& raw_method, const std::string& path,
                         const std::string& body, const std::string& query) {
  // HEAD is GET without the body (the HTTP layer drops it); OPTIONS names the methods.
  const std::string method = raw_method == "HEAD" ? "GET" : raw_method;
  try {
    const auto parts = split_path(path);
    auto allow = [&](const std::string& allowed) {
      std::string header;
      bool found = false;
      for (std::size_t i = 0; i < allowed.size();) {
        const std::size_t j = std::min(allowed.find(' ', i), allowed.size());
        const std::string m = allowed.substr(i, j - i);
        found = found || m == method;
        header += (header.empty() ? "" : ", ") + m + (m == "GET" ? ", HEAD" : "");
        i = j + 1;
      }
      header += ", OPTIONS";
      if (method == "OPTIONS") throw HttpError{204, "", header};
      if (!found) {
        throw HttpError{
            405, fmt::format("method {} not allowed on {}; allowed: {}", raw_method, path, header),
            header};
      }
    };
    if (parts.size() == 1 && parts[0] == "health") {
      allow("GET");
      return reply(200, json{{"status", "ok"}});
    }
    if (parts.empty() || parts[0] != "missions") {
      throw HttpError{404, fmt::format("no such resource \"{}\"; see docs/api.md", path)};
    }
    if (parts.size() == 1) {
      allow("GET POST");
      return method == "POST" ? create_mission(body) : list_missions();
    }
    const std::int64_t id = parse_id(parts[1]);
    if (parts.size() == 2) {
      allow("GET");
      return get_mission(id);
    }
    if (parts.size() == 3 && parts[2] == "plan") {
      allow("GET POST");
      return method == "POST" ? plan(id, body) : current_plan(id);
    }
    if (parts.size() == 3 && parts[2] == "events") {
      allow("POST GET");
      if (method == "GET") return history(id, query);
      return post_event(id, body);
    }
    if (parts.size() == 3 && parts[2] == "state") {
      allow("GET");
      return get_state(id);
    }
    if (parts.size() == 3 && parts[2] == "history") {
      allow("GET");
      return history(id, query);
    }
    throw HttpError{404, fmt::format("no such resource \"{}\"; see docs/api.md", path)};
  } catch (const HttpError& e) {
    Response r = e.status == 204 ? Response{204, "", ""} : error(e.status, e.message);
    r.allow = e.allow;
    return r;
  } catch (const InputError& e) {
    return error(400, e.what());
  } catch (const IoError& e) {
    return error(500, std::string("storage: ") + e.what());
  } catch (const std::bad_alloc&) {
    // The server, not the request, is short; a smaller mission (or a larger machine) fits.
    return error(503, fmt::format("not enough memory for this request (a mission's matrices "
                                  "take {:.0f} bytes per ordered pair of waypoints: {:.0f} MB "
                                  "at 4000)",
                                  kMatrixBytesPerPair, kMatrixBytesPerPair * 4000 * 4000 / 1e6));
  } catch (const std::exception& e) {
    return error(500, std::string("internal error: ") + e.what());
  }
}

Response Service::create_mission(const std::string& body) {
  if (body.empty())
    throw InputError("request body", "", "empty; expected an auvplan-mission/1 document");
  const auto mission = build_mission(body, "request body");
  MissionState state;
  state.visited = {mission->spec().start};
  const std::int64_t id = store_.create_mission(mission->name(), body, state_to_json(state).dump());
  return reply(201, json{{"id", id},
                         {"name", mission->name()},
                         {"waypoints", mission->size()},
                         {"edges", mission->edges().size()},
                         {"plan", fmt::format("/missions/{}/plan", id)},
                         {"events", fmt::format("/missions/{}/events", id)}});
}

Response Service::list_missions() {
  json out = json::array();
  for (const auto& m : store_.list_missions()) {
    out.push_back({{"id", m.id},
                   {"name", m.name},
                   {"created", m.created},
                   {"events", m.events},
                   {"plans", m.plans}});
  }
  return reply(200, json{{"missions", out}});
}

// The state as of the mission's last event: the live one when the mission is loaded, the
// stored snapshot when it is current, else the mission is loaded (snapshot + later events).
std::pair<std::int64_t, json> Service::state_of(std::int64_t id, const MissionRecord& rec) {
  std::shared_ptr<Live> entry;
  {
    const std::lock_guard lock(live_mutex_);
    if (const auto it = live_.find(id); it != live_.end()) entry = it->second;
  }
  if (const auto current = entry ? entry->current_state() : nullptr) {
    return {current->event_id, state_to_json(current->state)};
  }
  // Without building the mission's matrices when the snapshot is all there is.
  if (rec.state_event_id == rec.last_event_id) {
    return {rec.state_event_id, json::parse(rec.state_json)};
  }
  entry = live(id);
  const std::lock_guard lock(entry->mutex);
  load(*entry, id);
  const auto current = entry->current_state();
  return {current->event_id, state_to_json(current->state)};
}

Response Service::get_mission(std::int64_t id) {
  const auto m = store_.mission(id);
  if (!m) throw HttpError{404, fmt::format("no mission {}", id)};
  auto [event_id, state] = state_of(id, *m);
  Response r = reply(200, json{{"id", m->id},
                               {"name", m->name},
                               {"created", m->created},
                               {"events", m->events},
                               {"plans", m->plans},
                               {"state", std::move(state)}});
  // The mission goes in as stored, JSON that parsed when it was posted: parsing and dumping
  // it again was nearly all of the reply's time (a G1 mission is 170 KB).
  r.body.pop_back();
  r.body += R"(,"mission":)";
  r.body += m->mission_json;
  r.body += '}';
  return r;
}

Response Service::get_state(std::int64_t id) {
  const auto m = store_.mission(id);
  if (!m) throw HttpError{404, fmt::format("no mission {}", id)};
  auto [event_id, state] = state_of(id, *m);
  return reply(200, json{{"mission", id}, {"event_id", event_id}, {"state", std::move(state)}});
}

namespace {

struct PlanRequest {
  std::string planner;
  double time_limit = 0.0;
  std::uint64_t seed = 1;
  PlannerParams params;
};

PlanRequest parse_plan_request(const json& doc, const ServiceOptions& o,
                               const std::string& source) {
  PlanRequest r{o.planner, o.plan_time_limit, o.seed, {}};
  if (doc.is_null()) return r;
  const JsonObject root(doc, source, "$");
  root.allow_only({"planner", "time_limit", "seed", "params"});
  if (root.has("planner")) r.planner = root.string("planner");
  if (root.has("time_limit")) {
    r.time_limit = root.number("time_limit");
    if (!(r.time_limit > 0.0) || r.time_limit > o.plan_time_limit) {
      root.fail("$.time_limit",
                fmt::format("must be in (0, {}] s (the server's --plan-time-limit), got {}",
                            o.plan_time_limit, r.time_limit));
    }
  }
  if (root.has("seed")) {
    const json& s = root.at("seed");
    if (!s.is_number_unsigned()) root.fail("$.seed", "expected a non-negative integer");
    r.seed = s.get<std::uint64_t>();
  }
  if (root.has("params")) {
    const JsonObject p = root.object("params");
    for (const auto& item : p.json().items()) {
      if (item.value().is_string()) {
        r.params[item.key()] = item.value().get<std::string>();
      } else if (item.value().is_number() || item.value().is_boolean()) {
        r.params[item.key()] = item.value().dump();
      } else {
        p.fail(p.path(item.key().c_str()), "expected a string, number or boolean");
      }
    }
  }
  // Checked here, so that the message names the request's fields, not the CLI's flags.
  try {
    check_replan_planner(r.planner, r.params);
  } catch (const PlannerOptionError& e) {
    if (e.key().empty()) root.fail(root.path("planner"), e.problem());
    root.fail(root.path("params") + "." + e.key(),
              fmt::format("{} (planner {})", e.problem(), e.planner()));
  }
  return r;
}

}  // namespace

namespace {

// What an event reply says of the state: a fixed number of fields, whatever the history
// (the whole state is at GET /missions/{id}/state).
json state_summary(const MissionState& s, const Mission& mission) {
  json out = {{"elapsed", s.elapsed}};
  if (s.at) out["at"] = *s.at;
  if (s.on_edge) {
    out["on_edge"] = {
        {"from", s.on_edge->from}, {"to", s.on_edge->to}, {"fraction", s.on_edge->fraction}};
  }
  const double budget = s.time_available.value_or(mission.spec().time_available);
  out["time_available"] = budget;
  out["time_left"] = s.time_remaining.value_or(budget - s.elapsed);
  if (s.destination) out["destination"] = *s.destination;
  out["counts"] = {{"visited", s.visited.size()},     {"done", s.done.size()},
                   {"cancelled", s.cancelled.size()}, {"added", s.added.size()},
                   {"changed", s.changed.size()},     {"closed", s.closed.size()},
                   {"slower", s.slower.size()}};
  return out;
}

// The nice value of planning threads. A plan is CPU-bound for its whole time limit, and the
// limit is wall-clock, so a plan ends on time whatever its share of the CPU; at nice 0 the
// plans of many clients took both cores and the reads and events queued behind them for the
// CPU (bench/load_test.py --phase mixed). At +10 a thread at nice 0 gets about 9 times the
// CPU share of each planning thread, and the planners still take all the CPU left over.
constexpr int kPlanNice = 10;

json run_replan(const Mission& mission, const MissionState& state,
                const std::optional<Route>& previous, const PlanRequest& req, int threads) {
  // A thread of its own, since an unprivileged thread cannot take its priority back; the
  // planner's own threads (--threads) inherit the nice value. The reply is made here, at
  // nice 0: past its time limit a plan's remaining work is not left to wait for the CPU.
  const ReplanResult r = std::async(std::launch::async, [&] {
                           ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), kPlanNice);
                           ReplanOptions ro;
                           ro.planner = req.planner;
                           ro.params = req.params;
                           ro.solve.seed = req.seed;
                           ro.solve.threads = threads;
                           StopCondition stop;
                           stop.with_time_limit(req.time_limit);
                           return replan(mission, state, previous, stop, ro);
                         }).get();
  return replan_result_to_json(r, req.seed);
}

}  // namespace

// Plans outside the mission's mutex, from the state published when the request arrived, so
// that the mission's events do not wait for the planning time (a plan request could hold
// them for up to --plan-time-limit each). An event applied meanwhile makes the plan stale:
// it is made once more from the newer state, outside the mutex again. A second stale plan
// (a busy mission) is returned as the plan of the state it was made from (state_event_id)
// but neither stored nor made current, since the events' own re-plans are newer; planning a
// third time under the mutex held the mission's events behind it.
Response Service::plan(std::int64_t id, const std::string& body) {
  const auto entry = live(id);
  const json doc = body.empty() ? json() : parse_body(body, "request body");
  const PlanRequest req = parse_plan_request(doc, options_, "request body");
  for (int attempt = 1;; ++attempt) {
    std::unique_lock lock(entry->mutex);
    load(*entry, id);
    const std::shared_ptr<const Mission> mission = entry->mission;
    const std::shared_ptr<const Live::State> state = entry->state;
    const std::optional<Route> previous = entry->plan;
    lock.unlock();
    const json plan = run_replan(*mission, state->state, previous, req, options_.threads);
    lock.lock();
    const bool stale = entry->state != state;
    if (stale && attempt == 1) continue;
    if (stale) {
      return reply(200, json{{"mission", id},
                             {"plan_id", nullptr},
                             {"state_event_id", state->event_id},
                             {"stale", true},
                             {"plan", plan}});
    }
    const std::int64_t plan_id = store_.add_plan(id, json{{"plan", plan}}.dump());
    entry->plan = route_from_json(plan, *mission, "plan");
    return reply(200, json{{"mission", id},
                           {"plan_id", plan_id},
                           {"state_event_id", state->event_id},
                           {"plan", plan}});
  }
}

Response Service::post_event(std::int64_t id, const std::string& body) {
  const auto entry = live(id);
  const std::lock_guard lock(entry->mutex);
  load(*entry, id);
  if (body.empty()) throw InputError("request body", "", "empty; expected an event object");
  const json doc = parse_body(body, "request body");
  // "replan": false records the event without planning (e.g. a burst of position fixes).
  bool do_plan = true;
  json event = doc;
  if (doc.is_object() && doc.contains("replan")) {
    if (!doc["replan"].is_boolean())
      throw InputError("request body", "$.replan", "expected true or false");
    do_plan = doc["replan"].get<bool>();
    event.erase("replan");
  }
  // A copy: a refused event leaves the state as it was.
  MissionState next = entry->state->state;
  next.source = "request body";
  apply_event(next, event_from_json(event, "request body"), *entry->mission, "request body");
  // Resolving checks every id of the new state against the mission before anything is stored.
  std::optional<json> plan;
  if (do_plan) {
    plan = run_replan(*entry->mission, next, entry->plan,
                      PlanRequest{options_.planner, options_.plan_time_limit, options_.seed, {}},
                      options_.threads);
  } else {
    resolve_state(*entry->mission, next, entry->plan);
  }
  // The event is stored as posted (less "replan"); the state only as a snapshot now and then.
  const std::string event_text = event.dump();
  const std::size_t events_since = entry->events_since_snapshot + 1;
  const std::size_t bytes_since = entry->event_bytes_since_snapshot + event_text.size();
  std::optional<std::string> snapshot;
  if (snapshot_due(events_since, bytes_since, entry->snapshot_bytes)) {
    snapshot = state_to_json(next).dump();
  }
  const auto [event_id, plan_id] = store_.add_event(
      id, event_text, snapshot,
      plan ? std::optional<std::string>(json{{"plan", *plan}}.dump()) : std::nullopt);
  if (snapshot) {
    entry->snapshot_bytes = snapshot->size();
    entry->events_since_snapshot = 0;
    entry->event_bytes_since_snapshot = 0;
  } else {
    entry->events_since_snapshot = events_since;
    entry->event_bytes_since_snapshot = bytes_since;
  }
  json out = {
      {"mission", id}, {"event_id", event_id}, {"summary", state_summary(next, *entry->mission)}};
  entry->publish(std::move(next), event_id);
  if (plan) entry->plan = route_from_json(*plan, *entry->mission, "plan");
  if (plan) {
    out["plan_id"] = plan_id;
    out["plan"] = *plan;
  }
  return reply(201, out);
}

Response Service::current_plan(std::int64_t id) {
  if (!store_.mission(id)) throw HttpError{404, fmt::format("no mission {}", id)};
  const auto p = store_.current_plan(id);
  if (!p)
    throw HttpError{404, fmt::format("mission {} has no plan yet; POST /missions/{}/plan", id, id)};
  json doc = json::parse(p->plan_json);
  return reply(200, json{{"mission", id},
                         {"plan_id", p->id},
                         {"event_id", p->event_id ? json(*p->event_id) : json(nullptr)},
                         {"created", p->created},
                         {"plan", doc["plan"]}});
}

namespace {

// The history's page: the events and plans after the given ids, `limit` of each at the most.
struct HistoryPage {
  std::int64_t after_event = 0;
  std::int64_t after_plan = 0;
  std::int64_t limit = kHistoryPage;
};

HistoryPage parse_history_query(const std::string& query) {
  HistoryPage page;
  for (std::size_t i = 0; i < query.size();) {
    const std::size_t end = std::min(query.find('&', i), query.size());
    const std::string item = query.substr(i, end - i);
    i = end + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string text = eq == std::string::npos ? "" : item.substr(eq + 1);
    std::int64_t v = -1;
    const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    const bool number = ec == std::errc() && p == text.data() + text.size() && v >= 0;
    if (key == "after_event" && number) {
      page.after_event = v;
    } else if (key == "after_plan" && number) {
      page.after_plan = v;
    } else if (key == "limit" && number && v >= 1 && v <= kHistoryPageMax) {
      page.limit = v;
    } else {
      throw HttpError{400,
                      fmt::format("query \"{}\": expected after_event=N, after_plan=N (N >= 0) "
                                  "or limit=N (1 to {})",
                                  item, kHistoryPageMax)};
    }
  }
  return page;
}

}  // namespace

// A page at a time: the whole history of a busy mission grows without bound (thousands of
// events and plans), and each reply was parsed and written whole.
Response Service::history(std::int64_t id, const std::string& query) {
  const HistoryPage page = parse_history_query(query);
  if (!store_.mission(id)) throw HttpError{404, fmt::format("no mission {}", id)};
  json events = json::array();
  std::int64_t last_event = page.after_event;
  const auto event_rows = store_.events(id, page.after_event, page.limit);
  for (const auto& e : event_rows) {
    events.push_back({{"id", e.id}, {"created", e.created}, {"event", json::parse(e.event_json)}});
    last_event = e.id;
  }
  json plans = json::array();
  std::int64_t last_plan = page.after_plan;
  const auto plan_rows = store_.plans(id, page.after_plan, page.limit);
  for (const auto& p : plan_rows) {
    const json doc = json::parse(p.plan_json);
    const json& plan = doc["plan"];
    plans.push_back({{"id", p.id},
                     {"event_id", p.event_id ? json(*p.event_id) : json(nullptr)},
                     {"created", p.created},
                     {"route", plan["route"]},
                     {"replan", plan["replan"]}});
    last_plan = p.id;
  }
  const bool complete = static_cast<std::int64_t>(event_rows.size()) < page.limit &&
                        static_cast<std::int64_t>(plan_rows.size()) < page.limit;
  json out = {{"mission", id}, {"events", events}, {"plans", plans}, {"complete", complete}};
  if (!complete) {
    out["next"] = fmt::format("/missions/{}/history?after_event={}&after_plan={}&limit={}", id,
                              last_event, last_plan, page.limit);
  }
  return reply(200, out);
}

}  // namespace auvplan::service
