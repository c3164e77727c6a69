// auvplan serve --db FILE: the planning service (docs/api.md).

#include <fmt/format.h>
#include <pthread.h>

#include <algorithm>
#include <cstdlib>  // defines __GLIBC__ on glibc
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "auvplan/model/errors.hpp"
#include "auvplan/replan/heap.hpp"
#include "auvplan/service/access.hpp"
#include "auvplan/service/service.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

// glibc gives each thread that allocates under contention its own arena, up to 8 per core,
// and with retain_freed_memory every arena keeps its own peak: 10 missions of 1000 waypoints
// planned in turn under --memory-budget 60 grew the server to 511 MB with the default arenas,
// 143 MB with 2 (bench/load_test.py --phase memory, 2 cores). One arena per core, at most 8.
void limit_malloc_arenas() {
#if defined(__GLIBC__)
  mallopt(M_ARENA_MAX, static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1U, 8U)));
#endif
}

struct ServeFiles {
  std::string tokens, cert, key;
};

int run_serve(service::ServiceOptions options, const ServeFiles& files) {
  // Refused before the database is opened, so that a refusal leaves no file behind.
  if (!files.tokens.empty()) options.tokens = service::read_token_file(files.tokens);
  service::check_exposure(options.host, options.tokens);
  options.tls = service::load_tls(files.cert, files.key);

  // SIGTERM/SIGINT are taken by one thread with sigwait, which stops the server cleanly:
  // in-flight requests finish (their commits are already durable), then we exit 0.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  namespace fs = std::filesystem;
  const bool db_existed = fs::exists(options.db);
  std::optional<service::Service> svc;
  std::optional<service::HttpServer> holder;
  int port = 0;
  try {
    svc.emplace(options);
    holder.emplace(*svc);
    port = holder->bind();
  } catch (const std::exception&) {
    // A port in use (or a failed start) must not leave a new, empty database behind.
    holder.reset();
    svc.reset();
    if (!db_existed) {
      std::error_code ec;
      for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(options.db + suffix, ec);
    }
    throw;
  }
  service::HttpServer& server = *holder;
  std::cout << fmt::format("auvplan serve: listening on {}://{}:{} (db {})",
                           options.tls ? "https" : "http", options.host, port, options.db)
            << std::endl;
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    std::cerr << "auvplan serve: signal " << sig << ", shutting down\n";
    server.stop();
  });
  server.run();
  // run() may also end on its own (a socket error): wake the waiter so it can be joined.
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  return kOk;
}

const CommandRegistration registration{Command{
    "serve", "run the planning service (JSON HTTP API, SQLite store)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<service::ServiceOptions>();
      auto files = std::make_shared<ServeFiles>();
      sub.add_option("--db", o->db, "SQLite database file (created if missing)")->required();
      sub.add_option("--port", o->port, "TCP port (0: any free port)")
          ->check(CLI::Range(0, 65535))
          ->capture_default_str();
      sub.add_option("--host", o->host,
                     "address to listen on; anything but 127.0.0.0/8, ::1 or localhost needs "
                     "--token-file")
          ->capture_default_str();
      sub.add_option("--token-file", files->tokens,
                     "bearer tokens, one a line (# comments); every request but GET /health "
                     "needs \"Authorization: Bearer TOKEN\"; the file must be mode 600 or "
                     "stricter");
      sub.add_option("--cert", files->cert,
                     "serve HTTPS (TLS 1.2 or later) with this PEM certificate (chain after it); "
                     "needs --key");
      sub.add_option("--key", files->key,
                     "the certificate's PEM private key, unencrypted; the file must be mode 600 "
                     "or stricter");
      sub.add_option("--plan-time-limit", o->plan_time_limit,
                     "planning time limit per request, seconds")
          ->check(finite_in(1e-3, 1e7))
          ->capture_default_str();
      sub.add_option("--max-body", o->max_body,
                     "request body limit, bytes, for every transfer coding (413 above)")
          ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 30U))
          ->capture_default_str();
      sub.add_option("--request-timeout", o->request_timeout,
                     "seconds for a whole request (head and body) from its first byte; 408 "
                     "after")
          ->check(finite_in(0.01, 3600))
          ->capture_default_str();
      sub.add_option("--idle-timeout", o->idle_timeout,
                     "seconds a connection may wait for its next request before it is closed")
          ->check(finite_in(0.01, 3600))
          ->capture_default_str();
      sub.add_option("--max-header-bytes", o->max_header_bytes,
                     "request line and headers together, bytes (431 above)")
          ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 20U))
          ->capture_default_str();
      sub.add_option("--max-headers", o->max_headers, "header lines per request (431 above)")
          ->check(CLI::Range(std::size_t{8}, std::size_t{10000}))
          ->capture_default_str();
      sub.add_option("--workers", o->workers, "connections served at once (worker threads)")
          ->check(CLI::Range(1, 1024))
          ->capture_default_str();
      sub.add_option("--max-idle-connections", o->max_idle_connections,
                     "silent connections kept open; beyond it the one idle longest is closed")
          ->check(CLI::Range(std::size_t{1}, std::size_t{100000}))
          ->capture_default_str();
      sub.add_option("--backlog", o->backlog, "connections waiting to be accepted")
          ->check(CLI::Range(1, 65535))
          ->capture_default_str();
      sub.add_option_function<double>(
             "--memory-budget",
             [o](double mb) { o->memory_budget = static_cast<std::size_t>(mb * 1e6); },
             "MB of missions kept loaded while not in use (28 bytes per ordered pair of "
             "waypoints); beyond it the least recently used are reloaded from the db on demand")
          ->check(finite_in(0, 1e9))
          ->default_str("1000");
      sub.add_option("--planner", o->planner, "default planner for re-planning")
          ->capture_default_str();
      sub.add_option("--seed", o->seed, "default planner seed")
          ->check(seed_value())
          ->capture_default_str();
      sub.add_option("--threads", o->threads, "planner threads per request")
          ->check(CLI::Range(1, 64))
          ->capture_default_str();
      return [o, files] {
        retain_freed_memory();  // a long-running re-planning process
        limit_malloc_arenas();
        return run_serve(*o, *files);
      };
    }}};

}  // namespace
}  // namespace auvplan::cli
