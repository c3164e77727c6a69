// auvplan serve --db FILE: the planning service (docs/api.md).

#include <fmt/format.h>
#include <pthread.h>

#include <csignal>
#include <iostream>
#include <thread>

#include "auvplan/replan/heap.hpp"
#include "auvplan/service/service.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"

namespace auvplan::cli {
namespace {

int run_serve(const service::ServiceOptions& options) {
  // SIGTERM/SIGINT are taken by one thread with sigwait, which stops the server cleanly:
  // in-flight requests finish (their commits are already durable), then we exit 0.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  service::Service svc(options);
  service::HttpServer server(svc);
  const int port = server.bind();
  std::cout << fmt::format("auvplan serve: listening on http://{}:{} (db {})", options.host, port,
                           options.db)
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
      sub.add_option("--db", o->db, "SQLite database file (created if missing)")->required();
      sub.add_option("--port", o->port, "TCP port (0: any free port)")
          ->check(CLI::Range(0, 65535))
          ->capture_default_str();
      sub.add_option("--host", o->host, "address to listen on")->capture_default_str();
      sub.add_option("--plan-time-limit", o->plan_time_limit,
                     "planning time limit per request, seconds")
          ->check(finite_in(1e-3, 1e7))
          ->capture_default_str();
      sub.add_option("--max-body", o->max_body, "request body size limit, bytes")
          ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 30U))
          ->capture_default_str();
      sub.add_option("--planner", o->planner, "default planner for re-planning")
          ->capture_default_str();
      sub.add_option("--seed", o->seed, "default planner seed")
          ->check(seed_value())
          ->capture_default_str();
      sub.add_option("--threads", o->threads, "planner threads per request")
          ->check(CLI::Range(1, 64))
          ->capture_default_str();
      return [o] {
        retain_freed_memory();  // a long-running re-planning process
        return run_serve(*o);
      };
    }}};

}  // namespace
}  // namespace auvplan::cli
