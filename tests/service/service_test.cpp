// The service end to end over loopback: a real server on an ephemeral 127.0.0.1 port, real
// HTTP requests, a real SQLite file in a temporary directory.

#include "auvplan/service/service.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "auvplan/eval/validator.hpp"
#include "auvplan/io/mission_json.hpp"
#include "auvplan/io/route_json.hpp"
#include "auvplan/model/errors.hpp"
#include "replan/fixtures.hpp"
#include "support/child_process.hpp"

extern char** environ;

namespace auvplan::service {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

fs::path temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "auvplan-service-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

std::string square_json() { return mission_spec_to_json(testing::square_spec()).dump(); }
std::string random_json(std::uint64_t seed) {
  return mission_spec_to_json(testing::random_spec(seed, 30, 0.5, 0.7, 9000)).dump();
}

class Loopback : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = temp_dir();
    ServiceOptions o;
    o.db = (dir_ / "service.db").string();
    o.port = 0;
    o.host = "127.0.0.1";
    o.plan_time_limit = 0.2;
    o.max_body = 64 * 1024;
    o.planner = "repair";
    service_ = std::make_unique<Service>(o);
    server_ = std::make_unique<HttpServer>(*service_);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
    server_->wait_until_ready();
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
    server_.reset();
    service_.reset();
    fs::remove_all(dir_);
  }
  httplib::Client client() const { return httplib::Client("127.0.0.1", port_); }
  json post(const std::string& path, const std::string& body, int expect) {
    auto res = client().Post(path.c_str(), body, "application/json");
    EXPECT_TRUE(res) << path;
    if (!res) return json();
    EXPECT_EQ(res->status, expect) << path << " " << res->body;
    return json::parse(res->body);
  }
  json get(const std::string& path, int expect) {
    auto res = client().Get(path.c_str());
    EXPECT_TRUE(res) << path;
    if (!res) return json();
    EXPECT_EQ(res->status, expect) << path << " " << res->body;
    return json::parse(res->body);
  }

  // Sends one raw request line (any bytes) and checks the status and that the body is JSON.
  void expect_raw_status(const std::string& request_line, int status) const {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port_));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    const std::string request = request_line + "\r\nHost: x\r\nConnection: close\r\n\r\n";
    ASSERT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
    std::string reply;
    char buffer[4096];
    for (ssize_t got; (got = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) {
      reply.append(buffer, static_cast<std::size_t>(got));
    }
    ::close(fd);
    SCOPED_TRACE(request_line);
    ASSERT_EQ(reply.rfind(fmt::format("HTTP/1.1 {} ", status), 0), 0U) << reply;
    const auto body = reply.find("\r\n\r\n");
    ASSERT_NE(body, std::string::npos) << reply;
    EXPECT_TRUE(json::parse(reply.substr(body + 4)).contains("error")) << reply;
  }

  fs::path dir_;
  std::unique_ptr<Service> service_;
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  int port_ = 0;
};

TEST_F(Loopback, MissionLifecycle) {
  const json created = post("/missions", square_json(), 201);
  const int id = created["id"];
  EXPECT_EQ(created["waypoints"], 4);
  EXPECT_EQ(created["edges"], 5);
  EXPECT_EQ(get("/missions", 200)["missions"].size(), 1u);
  EXPECT_EQ(get(fmt::format("/missions/{}", id), 200)["mission"]["name"], "square");
  get(fmt::format("/missions/{}/plan", id), 404);  // none yet

  // Best route: A-B-C (weight 2 + 2 = 4, 230 s).
  const json plan = post(fmt::format("/missions/{}/plan", id), "", 200);
  EXPECT_EQ(plan["plan"]["route"], json::array({"A", "B", "C"}));
  EXPECT_DOUBLE_EQ(plan["plan"]["metrics"]["weight"].get<double>(), 4.0);
  EXPECT_EQ(get(fmt::format("/missions/{}/plan", id), 200)["plan_id"], plan["plan_id"]);

  // Underway on A-B (110 s, half done at 30 s: B at 85 s), then B-C gets twice as slow.
  json ev = post(
      fmt::format("/missions/{}/events", id),
      R"({"type": "position", "elapsed": 30, "edge": {"from": "A", "to": "B", "fraction": 0.5}})",
      201);
  EXPECT_EQ(ev["plan"]["route"], json::array({"A", "B", "C"}));
  EXPECT_EQ(get(fmt::format("/missions/{}/state", id), 200)["state"]["visited"],
            json::array({"A"}));
  ev = post(fmt::format("/missions/{}/events", id),
            R"({"type": "edge_slower", "edge": ["B", "C"], "factor": 2})", 201);
  EXPECT_DOUBLE_EQ(ev["plan"]["replan"]["planned_finish"].get<double>(), 30 + 55 + 220);
  ev = post(fmt::format("/missions/{}/events", id),
            R"({"type": "position", "elapsed": 90, "at": "B"})", 201);
  EXPECT_EQ(ev["summary"]["at"], "B");
  EXPECT_EQ(get(fmt::format("/missions/{}/state", id), 200)["state"]["visited"],
            json::array({"A", "B"}));
  ev = post(fmt::format("/missions/{}/events", id), R"({"type": "task_done", "task": "bc"})", 201);
  EXPECT_DOUBLE_EQ(ev["plan"]["replan"]["planned_weight"].get<double>(), 0.0);
  ev = post(fmt::format("/missions/{}/events", id),
            R"({"type": "task_changed", "task": "ab", "priority": 8})", 201);
  ev = post(fmt::format("/missions/{}/events", id), R"({"type": "time", "time_remaining": 500})",
            201);
  EXPECT_DOUBLE_EQ(ev["summary"]["time_available"].get<double>(), 590.0);
  ev = post(fmt::format("/missions/{}/events", id),
            R"({"type": "edge_closed", "edge": ["A", "D"], "replan": false})", 201);
  EXPECT_FALSE(ev.contains("plan"));

  const json h = get(fmt::format("/missions/{}/history", id), 200);
  ASSERT_EQ(h["events"].size(), 7u);
  EXPECT_EQ(h["events"][3]["event"]["type"], "task_done");
  EXPECT_EQ(h["plans"].size(), 7u);  // one plan request + six re-planning events
  // Every stored plan reads back and its route passes the validator on the mission.
  const Mission m(testing::square_spec());
  for (const auto& p : h["plans"]) {
    const Route r =
        route_from_json(json{{"format", "auvplan-route/1"}, {"route", p["route"]}}, m, "<plan>");
    const auto report = validate(m, r);
    for (const auto& v : report.violations)
      EXPECT_EQ(v.criterion, Criterion::OverTime) << v.message;
  }
}

TEST_F(Loopback, MalformedRequestsGet4xxWithAReason) {
  const int id = post("/missions", square_json(), 201)["id"];
  auto expect_error = [&](const std::string& path, const std::string& body, int status,
                          const std::string& needle) {
    const json e = post(path, body, status);
    ASSERT_TRUE(e.contains("error")) << e.dump();
    EXPECT_NE(e["error"].get<std::string>().find(needle), std::string::npos) << e["error"];
  };
  expect_error("/missions", "{not json", 400, "invalid JSON");
  expect_error("/missions", "", 400, "empty");
  expect_error("/missions", R"({"format": "auvplan-mission/1"})", 400, "$.");
  json spec = json::parse(square_json());
  spec["speeed"] = 1;
  expect_error("/missions", spec.dump(), 400, "$.speeed");
  spec = json::parse(square_json());
  spec["bathymetry"] = {{"file", "/etc/passwd"}};
  expect_error("/missions", spec.dump(), 400, "reads no files");
  const std::string ev = fmt::format("/missions/{}/events", id);
  expect_error(ev, R"({"type": "teleport"})", 400, "unknown event type");
  expect_error(ev, R"({"type": "position", "at": "Z"})", 400,
               "request body: $.at: unknown waypoint \"Z\"");
  expect_error(ev, R"({"type": "edge_closed", "edge": ["B", "D"]})", 400, "no edge");
  expect_error(ev, R"({"type": "task_done", "task": "zz"})", 400, "no task");
  expect_error(ev, R"({"type": "position", "at": "B", "colour": 1})", 400, "$.colour");
  post(ev, R"({"type": "position", "at": "B", "elapsed": 5})", 201);
  expect_error(ev, R"({"type": "position", "at": "C", "elapsed": 1})", 400, "time goes forward");
  expect_error(fmt::format("/missions/{}/plan", id), R"({"time_limit": 50})", 400,
               "plan-time-limit");
  expect_error(fmt::format("/missions/{}/plan", id), R"({"planner": "magic"})", 400,
               "unknown planner");
  expect_error("/missions/999/plan", "", 404, "no mission 999");
  expect_error("/missions/abc/plan", "", 404, "no mission");
  expect_error("/nowhere", "", 404, "no such resource");
  expect_error(fmt::format("/missions/{}", id), "{}", 405, "not allowed");
  expect_error("/missions", std::string(70 * 1024, ' '), 413, "larger than the limit");
  // Only the one good event was stored.
  EXPECT_EQ(get(fmt::format("/missions/{}/history", id), 200)["events"].size(), 1u);
}

TEST_F(Loopback, BadRequestsNameTheRequestsOwnFieldsNotTheCliFlagsOrTheStateFile) {
  const int id = post("/missions", square_json(), 201)["id"];
  auto expect_message = [&](const std::string& path, const std::string& body,
                            const std::string& message) {
    const json e = post(path, body, 400);
    ASSERT_TRUE(e.contains("error")) << e.dump();
    EXPECT_EQ(e["error"].get<std::string>(), message) << body;
  };
  // The planner and its parameters: "$.planner", "$.params.KEY", not "--planner", "--param".
  const std::string plan = fmt::format("/missions/{}/plan", id);
  expect_message(plan, R"({"planner": "magic"})",
                 R"(request body: $.planner: unknown planner "magic"; expected one of: auto, )"
                 "exact, ils, ga, pso");
  expect_message(plan, R"({"planner": "auto", "params": {"pool": -3}})",
                 "request body: $.params.pool: must be in [1, 1000], got -3 (planner auto)");
  expect_message(plan, R"({"planner": "auto", "params": {"pool": "many"}})",
                 R"(request body: $.params.pool: expected an integer, got "many" (planner auto))");
  // The server's default planner here is the repair, which takes none (they were ignored).
  expect_message(plan, R"({"params": {"pool": 2}})",
                 "request body: $.params.pool: unknown parameter; known: none (planner repair)");

  // Events: the event's fields, not the state's "$.visited[k]", "$.added[k].task" or the
  // mission's "$.edges[k].task" (B-D is no edge of the square; A-B has task "ab").
  const std::string ev = fmt::format("/missions/{}/events", id);
  post(ev, R"({"type": "position", "elapsed": 100, "at": "B", "replan": false})", 201);
  expect_message(ev, R"({"type": "position", "at": "D"})",
                 R"(request body: $.at: no edge "B"-"D" in the mission)");
  expect_message(ev, R"({"type": "position", "edge": {"from": "D", "to": "C"}})",
                 R"(request body: $.edge.from: no edge "B"-"D" in the mission)");
  expect_message(ev, R"({"type": "position", "at": "A"})",
                 R"(request body: $.at: waypoint "A" visited twice)");
  expect_message(ev,
                 R"({"type": "task_added", "edge": ["B", "D"], "task": {"priority": -1, )"
                 R"("risk": 2}})",
                 "request body: $.task.priority: must be >= 0, got -1");
  expect_message(ev,
                 R"({"type": "task_added", "edge": ["B", "D"], "task": {"priority": 1, )"
                 R"("risk": 0}})",
                 "request body: $.task.risk: must be a percentage in (0, 100], got 0");
  expect_message(ev,
                 R"({"type": "task_added", "edge": ["B", "D"], "task": {"priority": 5e13, )"
                 R"("risk": 2}})",
                 "request body: $.task.priority: priority / risk = 25000000000000 exceeds "
                 "1000000000000 (priority 50000000000000, risk 2)");
  expect_message(ev,
                 R"({"type": "task_added", "edge": ["B", "D"], "task": {"id": "ab", )"
                 R"("priority": 1, "risk": 1}})",
                 R"(request body: $.task.id: task id "ab" is already used)");
  expect_message(ev,
                 R"({"type": "task_added", "edge": ["A", "B"], "task": {"priority": 1, )"
                 R"("risk": 1}})",
                 R"(request body: $.edge: edge "A"-"B" already has a task; change it instead )"
                 R"(("changed" in a state, a "task_changed" event))");
  expect_message(ev, R"({"type": "task_changed", "task": "ab", "risk": 0})",
                 "request body: $.risk: must be a percentage in (0, 100], got 0");
  expect_message(ev, R"({"type": "task_changed", "task": {"edge": ["A", "B"]}, "duration": -5})",
                 "request body: $.duration: must be >= 0 seconds, got -5");
  expect_message(ev, R"({"type": "task_changed", "task": "ac", "priority": 2e13})",
                 "request body: $.priority: priority / risk = 2222222222222.222 exceeds "
                 "1000000000000 (priority 20000000000000, risk 9)");
  expect_message(ev, R"({"type": "time", "elapsed": 1.7e308, "time_remaining": 1.7e308})",
                 "request body: $.time_remaining: 1.7e+308 s left after 1.7e+308 s elapsed is "
                 "not a finite budget");
  // Only the one good event was stored; the state is as it was.
  const json h = get(fmt::format("/missions/{}/history", id), 200);
  EXPECT_EQ(h["events"].size(), 1u);
  EXPECT_EQ(get(fmt::format("/missions/{}", id), 200)["state"]["visited"], json::array({"A", "B"}));
}

TEST_F(Loopback, BytesThatAreNotUtf8InTheRequestLineGetA4xxNotACrash) {
  // The JSON error bodies echo the method and path; dump() threw on invalid UTF-8, which
  // aborted the server (httplib's error handler) or answered 500 (a path to a mission).
  expect_raw_status("GET /missions/%FF HTTP/1.1", 404);
  expect_raw_status("OPTIONS /%FF HTTP/1.1", 404);
  expect_raw_status("G\xffT /health HTTP/1.1", 400);
  EXPECT_EQ(get("/health", 200)["status"], "ok");  // still serving
}

// A mission too large for the memory left: 503 with one JSON error, and the service goes on.
// In a child process whose address space is capped 200 MB above what it holds already (the
// 4000-waypoint ring needs 448 MB of matrices).
TEST(ServiceMemory, AMissionTooLargeForTheMemoryIs503AndTheServiceGoesOn) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit allows";
#endif
  const fs::path dir = temp_dir();
  std::string body = R"({"format": "auvplan-mission/1", "vehicle": {"speed": 2},
    "time_available": 1e6, "start": 1, "destination": 2, "waypoints": [)";
  constexpr int n = 4000;
  for (int i = 1; i <= n; ++i)
    body += fmt::format("{}{{\"id\": {}, \"x\": {}, \"y\": 0}}", i > 1 ? "," : "", i, i);
  body += R"(], "edges": [)";
  for (int i = 1; i <= n; ++i)
    body += fmt::format("{}{{\"from\": {}, \"to\": {}}}", i > 1 ? "," : "", i, i % n + 1);
  body += "]}";
  const auto child = test::run_in_child([&] {
    ServiceOptions o;
    o.db = (dir / "service.db").string();
    o.max_body = 1 << 20;
    o.planner = "repair";
    Service service(o);
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    const rlim_t held = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE));
    const rlimit cap{held + (200U << 20), held + (200U << 20)};
    ::setrlimit(RLIMIT_AS, &cap);
    const Response big = service.handle("POST", "/missions", body);
    const Response small = service.handle("POST", "/missions", square_json());
    return fmt::format("{} {} {}", big.status, small.status, big.body);
  });
  fs::remove_all(dir);
  ASSERT_TRUE(child.exited && child.exit_code == 0) << child.output;
  const std::string& got = child.output;
  std::istringstream in(got);
  int big = 0, small = 0;
  in >> big >> small;
  std::string reply;
  std::getline(in >> std::ws, reply);
  EXPECT_EQ(big, 503) << got;
  EXPECT_EQ(small, 201) << got;
  EXPECT_EQ(json::parse(reply)["error"],
            "not enough memory for this request (a mission's matrices take 28 bytes per ordered "
            "pair of waypoints: 448 MB at 4000)")
      << got;
}

TEST(ServiceOptionsCheck, UnknownDefaultPlannerAndEmptyDbAreRefusedAtStart) {
  ServiceOptions o;
  o.db = (fs::temp_directory_path() / "auvplan-never-created.db").string();
  o.planner = "nope";
  EXPECT_THROW(Service{o}, InputError);
  o.planner = "auto";
  o.db = "";
  EXPECT_THROW(Service{o}, InputError);
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "auvplan-never-created.db"));
}

// A busy mission's whole history grew without bound in one reply; it comes in pages, each
// naming the next, and together they hold every event and plan once, in order.
TEST_F(Loopback, HistoryComesInPagesThatTogetherHoldEverything) {
  const int id = post("/missions", square_json(), 201)["id"];
  std::vector<std::int64_t> posted;
  for (int k = 1; k <= 5; ++k) {
    posted.push_back(post(fmt::format("/missions/{}/events", id),
                          fmt::format(R"({{"type": "time", "elapsed": {}, "replan": false}})", k),
                          201)["event_id"]);
  }
  post(fmt::format("/missions/{}/plan", id), "{}", 200);
  const json whole = get(fmt::format("/missions/{}/history", id), 200);
  EXPECT_EQ(whole["events"].size(), 5u);
  EXPECT_TRUE(whole["complete"].get<bool>());
  EXPECT_FALSE(whole.contains("next"));

  std::vector<std::int64_t> seen;
  std::size_t plans = 0;
  int pages = 0;
  for (std::string path = fmt::format("/missions/{}/history?limit=2", id);; ++pages) {
    ASSERT_LT(pages, 10) << "the pages do not end";
    const json page = get(path, 200);
    EXPECT_LE(page["events"].size(), 2u);
    for (const auto& e : page["events"]) seen.push_back(e["id"]);
    plans += page["plans"].size();
    if (page["complete"].get<bool>()) break;
    path = page["next"];
  }
  EXPECT_EQ(seen, posted);
  EXPECT_EQ(plans, 1u);
  EXPECT_EQ(pages + 1, 3);  // events 1-2, 3-4, then 5 (the plan came with the first)
  for (const char* bad : {"limit=0", "limit=x", "after_event=-1", "page=2", "limit=10001"}) {
    const json e = get(fmt::format("/missions/{}/history?{}", id, bad), 400);
    EXPECT_NE(e["error"].get<std::string>().find(bad), std::string::npos) << bad;
  }
}

TEST_F(Loopback, ConcurrentClientsOnSeveralMissions) {
  std::vector<int> ids;
  for (int k = 0; k < 4; ++k) ids.push_back(post("/missions", random_json(10 + k), 201)["id"]);
  std::atomic<int> failures{0};
  // A plan request overtaken twice by events on its mission is answered but not stored.
  std::array<std::atomic<int>, 4> stale{};
  std::vector<std::thread> clients;
  for (int c = 0; c < 8; ++c) {
    clients.emplace_back([&, c] {
      httplib::Client cl("127.0.0.1", port_);
      const int id = ids[static_cast<std::size_t>(c % 4)];
      for (int r = 0; r < 5; ++r) {
        const std::string body =
            (r % 2 == 0) ? std::string("{}") : R"({"type": "time", "time_remaining": 8000})";
        const std::string path = fmt::format("/missions/{}/{}", id, r % 2 == 0 ? "plan" : "events");
        auto res = cl.Post(path.c_str(), body, "application/json");
        if (!res || (res->status != 200 && res->status != 201)) {
          ++failures;
        } else if (json::parse(res->body).value("stale", false)) {
          ++stale[static_cast<std::size_t>(c % 4)];
        }
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(failures.load(), 0);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const json h = get(fmt::format("/missions/{}/history", ids[k]), 200);
    EXPECT_EQ(h["events"].size(), 4u);  // 2 clients x 2 events
    // 2 clients x (3 plans + 2 event plans), but for the stale plans
    EXPECT_EQ(h["plans"].size(), 10u - static_cast<std::size_t>(stale[k].load()));
  }
}

// The CLI server as a child process: kill -9 after acknowledged events, restart on the same
// file, and every acknowledged event is still there; SIGTERM ends it cleanly.
class ChildServer {
 public:
  explicit ChildServer(const std::string& db) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    std::vector<std::string> args = {AUVPLAN_CLI,
                                     "serve",
                                     "--db",
                                     db,
                                     "--port",
                                     "0",
                                     "--host",
                                     "127.0.0.1",
                                     "--planner",
                                     "repair",
                                     "--plan-time-limit",
                                     "0.2"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, AUVPLAN_CLI, &fa, nullptr, argv.data(), environ) != 0)
      throw std::runtime_error("spawn");
    posix_spawn_file_actions_destroy(&fa);
    close(out[1]);
    std::string line;
    char c = 0;
    while (read(out[0], &c, 1) == 1 && c != '\n') line += c;
    close(out[0]);
    const auto colon = line.rfind(':');
    const auto space = line.find(' ', colon);
    port_ = std::atoi(line.substr(colon + 1, space - colon - 1).c_str());
    if (port_ <= 0) throw std::runtime_error("no port in: " + line);
  }
  int port() const { return port_; }
  int stop(int signal) {
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    return status;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

TEST(ServiceRestart, KillNineLosesNothingAcknowledged) {
  const fs::path dir = temp_dir();
  const std::string db = (dir / "s.db").string();
  int id = 0;
  std::vector<std::string> acknowledged;
  {
    ChildServer child(db);
    httplib::Client c("127.0.0.1", child.port());
    auto res = c.Post("/missions", random_json(77), "application/json");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 201);
    id = json::parse(res->body)["id"];
    const Mission m(testing::random_spec(77, 30, 0.5, 0.7, 9000));
    res = c.Post(fmt::format("/missions/{}/plan", id).c_str(), "{}", "application/json");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
    const json route = json::parse(res->body)["plan"]["route"];
    for (std::size_t k = 1; k + 1 < route.size() && k < 6; ++k) {
      const std::string body = json{
          {"type", "position"},
          {"elapsed", 100.0 * static_cast<double>(k)},
          {"at", route[k]}}.dump();
      res = c.Post(fmt::format("/missions/{}/events", id).c_str(), body, "application/json");
      ASSERT_TRUE(res);
      ASSERT_EQ(res->status, 201) << res->body;
      acknowledged.push_back(body);
    }
    child.stop(SIGKILL);
  }
  ASSERT_FALSE(acknowledged.empty());
  {
    ChildServer child(db);
    httplib::Client c("127.0.0.1", child.port());
    auto res = c.Get(fmt::format("/missions/{}/history", id).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
    const json h = json::parse(res->body);
    ASSERT_EQ(h["events"].size(), acknowledged.size());
    for (std::size_t k = 0; k < acknowledged.size(); ++k) {
      EXPECT_EQ(h["events"][k]["event"], json::parse(acknowledged[k]));
    }
    EXPECT_EQ(h["plans"].size(), acknowledged.size() + 1);
    // The live state was rebuilt from the store: the next event continues from it.
    res = c.Post(fmt::format("/missions/{}/events", id).c_str(),
                 R"({"type": "time", "elapsed": 1})", "application/json");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 400) << res->body;  // time cannot go back: the state survived
    const int status = child.stop(SIGTERM);
    EXPECT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace auvplan::service
