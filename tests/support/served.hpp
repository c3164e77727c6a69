#pragma once

// A test fixture base: a Service on a temporary database, served by an HttpServer on a free
// loopback port on a thread of its own, stopped at the end of the test.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "auvplan/service/service.hpp"

namespace auvplan::test {

class Served : public ::testing::Test {
 protected:
  /// Serves `o` with its database at `db` (a test's own temporary folder).
  void serve(service::ServiceOptions o, const std::filesystem::path& db) {
    o.db = db.string();
    o.port = 0;
    o.planner = "repair";
    service_ = std::make_unique<service::Service>(o);
    server_ = std::make_unique<service::HttpServer>(*service_);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
    server_->wait_until_ready();
  }
  /// Tight connection limits, so that the limit tests run in about a second.
  static service::ServiceOptions small() {
    service::ServiceOptions o;
    o.max_body = 64 * 1024;
    o.request_timeout = 1.0;
    o.idle_timeout = 1.0;
    o.max_header_bytes = 8192;
    o.max_headers = 32;
    return o;
  }
  void stop() {
    if (!server_) return;
    server_->stop();
    thread_.join();
    server_.reset();
    service_.reset();
  }
  void TearDown() override { stop(); }

  std::unique_ptr<service::Service> service_;
  std::unique_ptr<service::HttpServer> server_;
  std::thread thread_;
  int port_ = 0;
};

}  // namespace auvplan::test
