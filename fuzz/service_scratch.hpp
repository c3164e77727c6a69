#pragma once
// What the service harnesses share: a Service on a database in a folder of its own (in
// /dev/shm when there is one: every commit of the store is fsynced), with mission 1
// (tests/data/good/small.json) created so that inputs on /missions/1/... reach the plan and
// event code. The database is recreated every kInputsPerDatabase inputs so that it cannot
// grow without bound over a run (and a finding depends on at most that many inputs before
// it). The folder is removed at exit.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "auvplan/service/service.hpp"

namespace auvplan::fuzz {

inline constexpr int kInputsPerDatabase = 500;

// A reply the service should never give: a 5xx other than 503 (memory) or a body that is
// not JSON. Aborts, which libFuzzer reports as a crash with the input saved.
inline void check_reply(int status, const std::string& body, const std::string& what) {
  const bool server_error = status >= 500 && status != 503;
  const bool bad_body = !body.empty() && !nlohmann::json::accept(body);
  if (server_error || bad_body) {
    std::fprintf(stderr, "service fuzz: %s: status %d, body %s\n", what.c_str(), status,
                 body.substr(0, 2000).c_str());
    std::abort();
  }
}

class ServiceScratch {
 public:
  explicit ServiceScratch(const char* name) {
    const std::filesystem::path shm = "/dev/shm";
    const std::filesystem::path base =
        std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    dir_ = base / (std::string("auvplan-fuzz-") + name + "-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    std::ifstream in(std::string(AUVPLAN_TEST_DATA) + "/good/small.json");
    std::stringstream text;
    text << in.rdbuf();
    mission_ = text.str();
    if (mission_.empty()) {
      std::fprintf(stderr, "service fuzz: cannot read tests/data/good/small.json\n");
      std::abort();
    }
  }
  ~ServiceScratch() {
    service_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ServiceScratch(const ServiceScratch&) = delete;
  ServiceScratch& operator=(const ServiceScratch&) = delete;

  // The service for the next input: a new one on a new database every kInputsPerDatabase.
  // `before_reset` runs first when the service is about to be replaced (a server on it
  // must stop).
  template <class F>
  service::Service& next(F&& before_reset) {
    if (!service_ || ++inputs_ >= kInputsPerDatabase) {
      if (service_) before_reset();
      service_.reset();
      std::error_code ec;
      for (const char* suffix : {"", "-wal", "-shm"}) {
        std::filesystem::remove(dir_ / (std::string("fuzz.db") + suffix), ec);
      }
      service::ServiceOptions o;
      o.db = (dir_ / "fuzz.db").string();
      o.port = 0;
      o.plan_time_limit = 0.05;  // a plan request may ask for less, never more
      o.request_timeout = 2.0;
      o.idle_timeout = 0.5;
      o.workers = 2;
      service_ = std::make_unique<service::Service>(o);
      const service::Response r = service_->handle("POST", "/missions", mission_);
      if (r.status != 201) {
        std::fprintf(stderr, "service fuzz: mission 1 not created: %d %s\n", r.status,
                     r.body.c_str());
        std::abort();
      }
      inputs_ = 0;
      fresh_ = true;
    } else {
      fresh_ = false;
    }
    return *service_;
  }
  // True when next() has just made a new service.
  bool fresh() const noexcept { return fresh_; }

 private:
  std::filesystem::path dir_;
  std::string mission_;
  std::unique_ptr<service::Service> service_;
  int inputs_ = 0;
  bool fresh_ = false;
};

}  // namespace auvplan::fuzz
