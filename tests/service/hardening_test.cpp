// The service against hostile or careless clients, over loopback: access control, body and
// head limits, the whole-request deadline, HTTP details (HEAD, OPTIONS, media type,
// pipelining, TCP_NODELAY) and the checks on the database at start. Every timeout here is
// configured short, so that no test takes more than a few seconds.

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "auvplan/io/mission_json.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/service/access.hpp"
#include "auvplan/service/service.hpp"
#include "auvplan/service/store.hpp"
#include "replan/fixtures.hpp"
#include "support/child_process.hpp"
#include "support/cli_process.hpp"
#include "support/served.hpp"

extern char** environ;

namespace auvplan::service {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using test::run_cli;
using Clock = std::chrono::steady_clock;

fs::path temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "auvplan-hardening-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

std::string square_json() { return mission_spec_to_json(testing::square_spec()).dump(); }

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A raw client: any bytes, at any pace.
class RawClient {
 public:
  explicit RawClient(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
      throw std::runtime_error("connect");
  }
  ~RawClient() { ::close(fd_); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  bool send(const std::string& s) const {
    return ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size());
  }
  // Everything until the server closes or `seconds` pass.
  std::string read_all(double seconds) const {
    std::string out;
    const auto start = Clock::now();
    char buffer[4096];
    while (seconds_since(start) < seconds) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      out.append(buffer, static_cast<std::size_t>(n));
    }
    return out;
  }
  bool readable_within(int ms) const {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, ms) > 0;
  }

 private:
  int fd_;
};

int status_of(const std::string& reply) {
  return reply.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(reply.c_str() + 9) : -1;
}
std::string body_of(const std::string& reply) {
  const auto p = reply.find("\r\n\r\n");
  return p == std::string::npos ? "" : reply.substr(p + 4);
}

class Hardened : public test::Served {
 protected:
  void start(ServiceOptions o) {
    dir_ = temp_dir();
    o.plan_time_limit = 0.2;
    serve(o, dir_ / "service.db");
  }
  void TearDown() override {
    stop();
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  httplib::Client client() const { return httplib::Client("127.0.0.1", port_); }
  std::size_t missions() {
    auto res = client().Get("/missions", {{"Authorization", "Bearer " + token_}});
    return res && res->status == 200 ? json::parse(res->body)["missions"].size() : 999;
  }

  fs::path dir_;
  std::string token_;
};

// --- access control -------------------------------------------------------------------------

class WithTokens : public Hardened {
 protected:
  void SetUp() override {
    ServiceOptions o = small();
    token_ = "s3cret-token-0123456789";
    o.tokens = {"other-token", token_};
    start(o);
  }
};

TEST_F(WithTokens, NoTokenIs401WithABearerChallenge) {
  auto res = client().Get("/missions");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 401);
  EXPECT_EQ(res->get_header_value("WWW-Authenticate"), "Bearer");
  EXPECT_NE(json::parse(res->body)["error"].get<std::string>().find("Authorization: Bearer"),
            std::string::npos);
  res = client().Post("/missions", square_json(), "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 401);
  EXPECT_EQ(missions(), 0U);
}

TEST_F(WithTokens, AWrongTokenIs401) {
  for (const std::string& bad :
       std::vector<std::string>{"Bearer s3cret-token-012345678", "Bearer s3cret-token-01234567890",
                                "Bearer ", "Basic s3cret-token-0123456789", token_}) {
    auto res = client().Get("/missions", {{"Authorization", bad}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 401) << bad;
    EXPECT_TRUE(json::parse(res->body).contains("error")) << bad;
  }
}

TEST_F(WithTokens, TheRightTokenIsServedAndHealthNeedsNone) {
  auto res = client().Post("/missions", {{"Authorization", "Bearer " + token_}}, square_json(),
                           "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 201) << res->body;
  res = client().Get("/missions", {{"Authorization", "bearer other-token"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  res = client().Get("/health");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(missions(), 1U);
}

TEST(Access, ANonLoopbackAddressWithoutTokensIsRefused) {
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("127.10.0.3"));
  EXPECT_TRUE(is_loopback_host("::1"));
  EXPECT_TRUE(is_loopback_host("localhost"));
  EXPECT_FALSE(is_loopback_host("0.0.0.0"));
  EXPECT_FALSE(is_loopback_host("::"));
  EXPECT_FALSE(is_loopback_host("128.0.0.1"));
  EXPECT_FALSE(is_loopback_host("example.org"));
  const fs::path dir = temp_dir();
  ServiceOptions o;
  o.db = (dir / "s.db").string();
  o.host = "0.0.0.0";
  Service service(o);
  EXPECT_THROW(HttpServer{service}, InputError);
  EXPECT_NO_THROW(check_exposure("0.0.0.0", {"t"}));
  fs::remove_all(dir);
}

TEST(Access, TokenFilesAreReadWithCommentsAndRefusedWhenOthersCanReadThem) {
  const fs::path dir = temp_dir();
  const std::string file = (dir / "tokens").string();
  std::ofstream(file) << "# shore station\n\n  alpha  \nbeta\n#gamma\n";
  ::chmod(file.c_str(), 0600);
  EXPECT_EQ(read_token_file(file), (std::vector<std::string>{"alpha", "beta"}));
  ::chmod(file.c_str(), 0644);
  try {
    read_token_file(file);
    ADD_FAILURE() << "a world-readable token file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("chmod 600"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
  std::ofstream(file) << "# nothing\n\n";
  ::chmod(file.c_str(), 0600);
  EXPECT_THROW(read_token_file(file), InputError);
  EXPECT_THROW(read_token_file((dir / "missing").string()), InputError);
  fs::remove_all(dir);
}

TEST(Access, TokensMatchOnlyWhole) {
  EXPECT_TRUE(token_matches("abc", {"x", "abc"}));
  EXPECT_FALSE(token_matches("ab", {"abc"}));
  EXPECT_FALSE(token_matches("abcd", {"abc"}));
  EXPECT_FALSE(token_matches("", {"abc"}));
  EXPECT_FALSE(token_matches("abd", {"abc"}));
}

// --- body limits ------------------------------------------------------------------------------

class Limited : public Hardened {
 protected:
  void SetUp() override { start(small()); }
};

std::string chunked(const std::string& path, const std::string& body, std::size_t piece) {
  std::string out = fmt::format(
      "POST {} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Transfer-Encoding: chunked\r\n\r\n",
      path);
  for (std::size_t k = 0; k < body.size(); k += piece) {
    const std::string part = body.substr(k, piece);
    out += fmt::format("{:x}\r\n{}\r\n", part.size(), part);
  }
  return out + "0\r\n\r\n";
}

TEST_F(Limited, AChunkedBodyOverTheLimitIs413AndNotStored) {
  // A valid mission padded to 128 KiB, twice the limit: stored whole before.
  const std::string padded = square_json() + std::string(128 * 1024, ' ');
  RawClient c(port_);
  ASSERT_TRUE(c.send(chunked("/missions", padded, 4096)));
  const std::string reply = c.read_all(3.0);
  EXPECT_EQ(status_of(reply), 413) << reply.substr(0, 300);
  EXPECT_NE(body_of(reply).find("larger than the limit of 65536 bytes"), std::string::npos);
  EXPECT_EQ(missions(), 0U);
  // Within the limit, chunked is served.
  RawClient ok(port_);
  ASSERT_TRUE(ok.send(chunked("/missions", square_json(), 100)));
  EXPECT_EQ(status_of(ok.read_all(0.5)), 201);
  EXPECT_EQ(missions(), 1U);
}

TEST_F(Limited, ADeclaredLengthOverTheLimitIsRefusedBeforeTheBodyIsSent) {
  RawClient c(port_);
  ASSERT_TRUE(
      c.send("POST /missions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
             "Content-Length: 100000000\r\n\r\n"));
  ASSERT_TRUE(c.readable_within(500)) << "no reply before the body";
  const std::string reply = c.read_all(0.5);
  EXPECT_EQ(status_of(reply), 413) << reply;
  EXPECT_NE(reply.find("Connection: close"), std::string::npos) << reply;
}

TEST_F(Limited, ChunkFramingWithoutEndIsCutAtTheWireBound) {
  // A chunk-size line that never ends: httplib buffers it whole; the wire bound stops it.
  RawClient c(port_);
  ASSERT_TRUE(
      c.send("POST /missions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
             "Transfer-Encoding: chunked\r\n\r\n"));
  const std::string zeros(64 * 1024, '0');
  const auto start = Clock::now();
  for (int k = 0; k < 8 && c.send(zeros); ++k) {
  }
  const std::string reply = c.read_all(2.0);
  EXPECT_EQ(status_of(reply), 413) << reply.substr(0, 300);
  EXPECT_LT(seconds_since(start), 2.5);
}

// --- head limits, deadline, slow clients
// ----------------------------------------------------------

TEST_F(Limited, TooManyHeadersOrTooLargeAHeadIs431) {
  std::string many = "GET /health HTTP/1.1\r\nHost: x\r\n";
  for (int k = 0; k < 40; ++k) many += fmt::format("X-{}: y\r\n", k);
  RawClient a(port_);
  ASSERT_TRUE(a.send(many + "\r\n"));
  std::string reply = a.read_all(2.0);
  EXPECT_EQ(status_of(reply), 431) << reply;
  EXPECT_NE(body_of(reply).find("more than 32 header lines"), std::string::npos) << reply;

  RawClient b(port_);
  ASSERT_TRUE(
      b.send("GET /health HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(9000, 'a') + "\r\n\r\n"));
  reply = b.read_all(2.0);
  EXPECT_EQ(status_of(reply), 431) << reply.substr(0, 300);
  EXPECT_NE(body_of(reply).find("larger than the limit of 8192 bytes"), std::string::npos);
  // 32 headers are still fine.
  std::string fine = "GET /health HTTP/1.1\r\nConnection: close\r\n";
  for (int k = 0; k < 31; ++k) fine += fmt::format("X-{}: y\r\n", k);
  RawClient d(port_);
  ASSERT_TRUE(d.send(fine + "\r\n"));
  EXPECT_EQ(status_of(d.read_all(2.0)), 200);
}

// A byte every 100 ms: the timeout used to restart on every byte; now the whole request has
// 1 s (request_timeout), whatever the pace.
TEST_F(Limited, ATricklingClientGets408AtTheWholeRequestDeadline) {
  RawClient c(port_);
  const std::string request =
      "GET /health HTTP/1.1\r\nHost: x\r\nX-Slow: " + std::string(100, 'z') + "\r\n\r\n";
  const auto start = Clock::now();
  std::size_t k = 0;
  for (; k < request.size() && !c.readable_within(100); ++k) {
    if (!c.send(request.substr(k, 1))) break;
  }
  const double took = seconds_since(start);
  const std::string reply = c.read_all(1.0);
  EXPECT_LT(k, request.size()) << "the whole request was trickled in";
  EXPECT_GT(took, 0.8);
  EXPECT_LT(took, 2.0);
  EXPECT_EQ(status_of(reply), 408) << reply;
  EXPECT_NE(body_of(reply).find("within 1 s (--request-timeout)"), std::string::npos) << reply;
}

TEST_F(Limited, StopDoesNotWaitForSlowClients) {
  std::vector<std::unique_ptr<RawClient>> slow;
  for (int k = 0; k < 4; ++k) {
    slow.push_back(std::make_unique<RawClient>(port_));
    ASSERT_TRUE(slow.back()->send("GET /health HTTP/1.1\r\nHo"));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto start = Clock::now();
  stop();
  EXPECT_LT(seconds_since(start), 0.8);
}

TEST_F(Limited, SilentConnectionsAreClosedAfterTheIdleTimeout) {
  RawClient c(port_);
  const auto start = Clock::now();
  EXPECT_EQ(c.read_all(3.0), "");  // closed without a reply
  EXPECT_GT(seconds_since(start), 0.8);
  EXPECT_LT(seconds_since(start), 2.0);
}

// Silent connections used to hold a worker each until their timeout: 40 of them against 4
// workers kept every other client waiting for 10 s.
TEST_F(Hardened, SilentConnectionsDoNotHoldTheWorkers) {
  ServiceOptions o = small();
  o.workers = 4;
  o.idle_timeout = 3.0;
  start(o);
  std::vector<std::unique_ptr<RawClient>> silent;
  for (int k = 0; k < 40; ++k) silent.push_back(std::make_unique<RawClient>(port_));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto begin = Clock::now();
  auto res = client().Get("/health");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_LT(seconds_since(begin), 0.5);
  // A request on one of them is still served.
  ASSERT_TRUE(silent[7]->send("GET /health HTTP/1.1\r\nConnection: close\r\n\r\n"));
  EXPECT_EQ(status_of(silent[7]->read_all(1.0)), 200);
}

TEST_F(Hardened, BeyondTheIdleConnectionLimitTheOldestIsClosed) {
  ServiceOptions o = small();
  o.max_idle_connections = 4;
  o.idle_timeout = 3.0;
  start(o);
  std::vector<std::unique_ptr<RawClient>> silent;
  for (int k = 0; k < 6; ++k) {
    silent.push_back(std::make_unique<RawClient>(port_));
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  // The first two were closed to make room (read_all returns at once on a closed socket).
  for (int k = 0; k < 2; ++k) {
    const auto begin = Clock::now();
    EXPECT_EQ(silent[static_cast<std::size_t>(k)]->read_all(1.0), "");
    EXPECT_LT(seconds_since(begin), 0.5) << k;
  }
  ASSERT_TRUE(silent[5]->send("GET /health HTTP/1.1\r\nConnection: close\r\n\r\n"));
  EXPECT_EQ(status_of(silent[5]->read_all(1.0)), 200);
}

// --- small HTTP details -------------------------------------------------------------------------

TEST_F(Limited, HeadAndOptionsAreAnswered) {
  auto res = client().Head("/health");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_TRUE(res->body.empty());
  res = client().Options("/missions");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 204);
  EXPECT_EQ(res->get_header_value("Allow"), "GET, HEAD, POST, OPTIONS");
  EXPECT_FALSE(res->has_header("Content-Length"));
  res = client().Delete("/missions");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 405);
  EXPECT_EQ(res->get_header_value("Allow"), "GET, HEAD, POST, OPTIONS");
  EXPECT_EQ(missions(), 0U);  // HEAD /missions/1/events is no event either
}

TEST_F(Limited, ABodyThatIsNotJsonIs415) {
  auto res = client().Post("/missions", square_json(), "text/plain");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 415);
  EXPECT_NE(json::parse(res->body)["error"].get<std::string>().find("application/json"),
            std::string::npos);
  res = client().Post("/missions", square_json(), "application/x-www-form-urlencoded");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 415);
  res = client().Post("/missions", square_json(), "Application/JSON; charset=utf-8");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 201);
  EXPECT_EQ(missions(), 1U);
}

TEST_F(Limited, APostWithoutContentLengthIsAnsweredAtOnce) {
  RawClient c(port_);
  const auto start = Clock::now();
  ASSERT_TRUE(c.send("POST /missions HTTP/1.1\r\nHost: x\r\n\r\n"));
  ASSERT_TRUE(c.readable_within(500)) << "no reply within 0.5 s";
  EXPECT_LT(seconds_since(start), 0.5);
  const std::string reply = c.read_all(0.3);
  EXPECT_EQ(status_of(reply), 400) << reply;
  EXPECT_NE(body_of(reply).find("empty"), std::string::npos) << reply;
}

TEST_F(Limited, PipelinedRequestsAreAllAnswered) {
  RawClient c(port_);
  const std::string post = fmt::format(
      "POST /missions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Content-Length: {}\r\n\r\n{}",
      square_json().size(), square_json());
  ASSERT_TRUE(c.send(post + post + post + "GET /health HTTP/1.1\r\nConnection: close\r\n\r\n"));
  const std::string reply = c.read_all(2.0);
  std::size_t replies = 0;
  for (auto p = reply.find("HTTP/1.1 "); p != std::string::npos; p = reply.find("HTTP/1.1 ", p + 1))
    ++replies;
  EXPECT_EQ(replies, 4U) << reply;
  EXPECT_EQ(missions(), 3U);
}

TEST_F(Limited, KeepAliveRequestsAreNotDelayedByNagle) {
  httplib::Client c("127.0.0.1", port_);
  c.set_keep_alive(true);
  ASSERT_TRUE(c.Get("/health"));
  const auto start = Clock::now();
  constexpr int n = 25;
  for (int k = 0; k < n; ++k) ASSERT_TRUE(c.Get("/health"));
  // With Nagle on, each reply's body waited for the delayed ACK of its head (~40 ms).
  EXPECT_LT(seconds_since(start), n * 0.02);
}

// The listening socket's accept queue was cpp-httplib's 5: at 32 clients the p99 was about
// 1 s. Linux reports a listening socket's backlog in TCP_INFO's tcpi_sacked.
TEST_F(Limited, TheListenQueueHoldsTheConfiguredBacklog) {
  int listening = -1;
  for (const auto& entry : fs::directory_iterator("/proc/self/fd")) {
    const int fd = std::atoi(entry.path().filename().c_str());
    int accepting = 0;
    socklen_t len = sizeof accepting;
    sockaddr_in addr{};
    socklen_t alen = sizeof addr;
    if (::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &accepting, &len) == 0 && accepting == 1 &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &alen) == 0 &&
        addr.sin_family == AF_INET && ntohs(addr.sin_port) == port_) {
      listening = fd;
    }
  }
  ASSERT_GE(listening, 0) << "no socket listens on port " << port_;
  tcp_info info{};
  socklen_t len = sizeof info;
  ASSERT_EQ(::getsockopt(listening, IPPROTO_TCP, TCP_INFO, &info, &len), 0);
  // The kernel caps a backlog at net.core.somaxconn.
  unsigned somaxconn = 4096;
  std::ifstream("/proc/sys/net/core/somaxconn") >> somaxconn;
  EXPECT_EQ(info.tcpi_sacked, std::min(static_cast<unsigned>(ServiceOptions{}.backlog), somaxconn));
  EXPECT_GT(info.tcpi_sacked, 5U);
}

TEST_F(Limited, TheDatabaseAndItsWalAreOwnerOnly) {
  ASSERT_EQ(client().Post("/missions", square_json(), "application/json")->status, 201);
  for (const char* name : {"service.db", "service.db-wal"}) {
    struct stat st {};
    ASSERT_EQ(::stat((dir_ / name).c_str(), &st), 0) << name;
    EXPECT_EQ(st.st_mode & 077, 0U) << name << " mode " << std::oct << (st.st_mode & 0777);
  }
}

// --- memory
// ---------------------------------------------------------------------------------------

// Loaded missions were never dropped (three 5000-waypoint missions held 3.17 GB). With a
// budget of one square (4 waypoints: 448 bytes), the one used least recently is dropped and
// reloaded from the store, its state intact.
TEST(ServiceBudget, MissionsBeyondTheBudgetAreDroppedAndReloadedOnDemand) {
  const fs::path dir = temp_dir();
  ServiceOptions o;
  o.db = (dir / "s.db").string();
  o.planner = "repair";
  o.plan_time_limit = 0.1;
  o.memory_budget = 500;
  Service service(o);
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(service.handle("POST", "/missions", square_json()).status, 201);
  ASSERT_EQ(
      service
          .handle("POST", "/missions/1/events", R"({"type": "position", "at": "B", "elapsed": 90})")
          .status,
      201);
  EXPECT_EQ(service.loaded_missions(), 1U);
  ASSERT_EQ(service.handle("POST", "/missions/2/plan", "").status, 200);
  ASSERT_EQ(service.handle("POST", "/missions/3/plan", "").status, 200);
  EXPECT_EQ(service.loaded_missions(), 1U);
  // Mission 1 comes back from the store: B visited at 90 s, so time cannot go back.
  const Response back =
      service.handle("POST", "/missions/1/events", R"({"type": "time", "elapsed": 10})");
  EXPECT_EQ(back.status, 400) << back.body;
  EXPECT_NE(back.body.find("time goes forward"), std::string::npos) << back.body;
  EXPECT_EQ(service.loaded_missions(), 1U);
  fs::remove_all(dir);
}

// --- the database at start
// -------------------------------------------------------------------------

std::string store_error(const std::string& path) {
  try {
    Store store(path);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(StoreAtStart, ADamagedDatabaseIsRefusedNamingTheFile) {
  const fs::path dir = temp_dir();
  const std::string db = (dir / "s.db").string();
  {
    Store s(db);
    const std::string big(3000, 'x');
    for (int k = 0; k < 40; ++k) s.create_mission("m", big, big);
  }
  // Garbage over pages in mid-file (the 4 KiB pages 10-13), after the WAL was checkpointed.
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(10 * 4096);
    const std::string junk(4 * 4096, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const std::string e = store_error(db);
  EXPECT_NE(e.find("is damaged"), std::string::npos) << e;
  EXPECT_NE(e.find(db), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(StoreAtStart, ANotADatabaseFileIsRefusedNamingTheFile) {
  const fs::path dir = temp_dir();
  const std::string db = (dir / "s.db").string();
  std::ofstream(db) << std::string(8192, 'q');
  const std::string e = store_error(db);
  EXPECT_NE(e.find(db), std::string::npos) << e;
  fs::remove_all(dir);
}

// Root ignores file modes, so as root the check runs in a child that gave them up.
TEST(StoreAtStart, AReadOnlyDatabaseIsRefused) {
  const fs::path dir = temp_dir();
  const std::string db = (dir / "s.db").string();
  { Store s(db); }
  ::chmod(db.c_str(), 0444);
  const auto child = test::run_in_child([&] {
    if (::geteuid() == 0) {
      (void)!::chown(dir.c_str(), 65534, 65534);
      (void)!::chown(db.c_str(), 65534, 65534);
      if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(3);
    }
    return store_error(db);
  });
  ASSERT_TRUE(child.exited && child.exit_code == 0) << child.exit_code << " " << child.signal;
  const std::string& got = child.output;
  EXPECT_NE(got.find("read-only"), std::string::npos) << got;
  EXPECT_NE(got.find(db), std::string::npos) << got;
  fs::remove_all(dir);
}

// --- the CLI
// ---------------------------------------------------------------------------------------

TEST(ServeCli, RefusesANonLoopbackHostWithoutTokensAndAnOpenTokenFile) {
  const fs::path dir = temp_dir();
  const std::string db = (dir / "s.db").string();
  std::string err;
  EXPECT_EQ(run_cli({"serve", "--db", db, "--host", "0.0.0.0", "--port", "0"}, &err), 2);
  EXPECT_NE(err.find("--token-file"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  const std::string tokens = (dir / "tokens").string();
  std::ofstream(tokens) << "t0ken\n";
  ::chmod(tokens.c_str(), 0644);
  EXPECT_EQ(run_cli({"serve", "--db", db, "--token-file", tokens, "--port", "0"}, &err), 2);
  EXPECT_NE(err.find("chmod 600"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(db));
  fs::remove_all(dir);
}

TEST(ServeCli, APortInUseLeavesNoDatabaseBehind) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t size = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &size);
  const fs::path dir = temp_dir();
  const std::string db = (dir / "new.db").string();
  std::string err;
  EXPECT_EQ(run_cli({"serve", "--db", db, "--port", std::to_string(ntohs(addr.sin_port))}, &err),
            3);
  EXPECT_NE(err.find("cannot listen"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(db));
  EXPECT_FALSE(fs::exists(db + "-wal"));
  ::close(fd);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace auvplan::service
