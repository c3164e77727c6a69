#pragma once
// The planning service (docs/api.md): missions, events and plans over a JSON HTTP API,
// persisted in SQLite. Service holds the logic and is independent of HTTP; HttpServer
// puts it on a socket with cpp-httplib.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <utility>
#include <vector>

#include "auvplan/service/store.hpp"

namespace auvplan::service {

class TlsContext;

struct ServiceOptions {
  std::string db;  ///< the SQLite file (the only file the service touches)
  std::string host = "127.0.0.1";
  int port = 8080;                    ///< 0: any free port
  double plan_time_limit = 1.0;       ///< seconds; the most a request may ask for
  std::size_t max_body = 16U << 20U;  ///< request body limit, bytes
  std::string planner = "auto";       ///< default planner (a request may name another)
  std::uint64_t seed = 1;
  int threads = 1;  ///< planner threads per request
  /// Missions kept loaded (their matrices, kMatrixBytesPerPair per ordered waypoint pair)
  /// while not in use; beyond it the least recently used are dropped and reloaded on demand.
  std::size_t memory_budget = 1000000000;

  // Access control (docs/api.md): every request but GET /health needs one of these as a
  // bearer token; none is allowed only on a loopback host.
  std::vector<std::string> tokens;
  /// The certificate and key to serve TLS with (load_tls); nullptr: plain HTTP.
  std::shared_ptr<const TlsContext> tls;

  // Limits on a connection; the whole-request deadline runs from a request's first byte to
  // the end of its body, whatever the pace of the bytes.
  double request_timeout = 10.0;         ///< seconds for one request's head and body
  double idle_timeout = 2.0;             ///< seconds to wait for a request's first byte
  std::size_t max_header_bytes = 16384;  ///< request line and headers together
  std::size_t max_headers = 64;
  int workers = 32;                        ///< connections served at once
  std::size_t max_idle_connections = 512;  ///< silent connections kept open (oldest closed)
  int backlog = 256;                       ///< connections waiting to be accepted
};

/// A mission's state is the fold of its events; the store keeps it as a snapshot, rewritten
/// after an event once at least kSnapshotMinEvents events and at least the snapshot's own
/// size in event bytes came since the last one (docs/api.md). So a snapshot costs at most
/// about what the events since the last one cost, whatever the history, and a load replays
/// at most max(kSnapshotMinEvents, a snapshot's worth of bytes) events.
inline constexpr std::size_t kSnapshotMinEvents = 64;
bool snapshot_due(std::size_t events_since, std::size_t event_bytes_since,
                  std::size_t snapshot_bytes);

struct Response {
  int status = 200;
  std::string body;   ///< JSON
  std::string allow;  ///< the methods a path takes (405 and OPTIONS), else empty
};

class Service {
 public:
  explicit Service(ServiceOptions options);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  /// Routes one request. Never throws: errors become 4xx/5xx with {"error": "..."}.
  /// Requests on different missions run concurrently; on one mission, one at a time, except
  /// that a plan request plans outside the mission's mutex (docs/api.md, Soak test).
  /// `query` is the request target's part after '?' (only the history takes one).
  Response handle(const std::string& method, const std::string& path, const std::string& body,
                  const std::string& query = "");

  const ServiceOptions& options() const noexcept { return options_; }
  /// Missions loaded in memory now (at most the budget's worth, plus those in use).
  std::size_t loaded_missions();
  /// The store's write counters (Store::write_stats).
  Store::WriteStats write_stats() { return store_.write_stats(); }

 private:
  struct Live;
  std::shared_ptr<Live> live(std::int64_t id);
  void load(Live& entry, std::int64_t id);
  using Evicted = std::vector<std::pair<std::int64_t, std::shared_ptr<Live>>>;
  Evicted evict_over_budget();
  void retire(Evicted evicted);
  Response create_mission(const std::string& body);
  Response list_missions();
  Response get_mission(std::int64_t id);
  Response get_state(std::int64_t id);
  std::pair<std::int64_t, nlohmann::json> state_of(std::int64_t id, const MissionRecord& rec);
  Response plan(std::int64_t id, const std::string& body);
  Response post_event(std::int64_t id, const std::string& body);
  Response current_plan(std::int64_t id);
  Response history(std::int64_t id, const std::string& query);

  ServiceOptions options_;
  Store store_;
  std::mutex live_mutex_;
  std::map<std::int64_t, std::shared_ptr<Live>> live_;
  std::uint64_t use_clock_ = 0;  // under live_mutex_
};

/// The service on a TCP socket.
class HttpServer {
 public:
  explicit HttpServer(Service& service);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Binds to options().host / port (0: a free port); returns the port. IoError if it cannot.
  int bind();
  /// Serves until stop(); returns after in-flight requests are answered.
  void run();
  /// Thread-safe; makes run() return.
  void stop();
  /// Blocks until the server accepts connections.
  void wait_until_ready() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace auvplan::service
