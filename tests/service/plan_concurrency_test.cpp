// A plan request and the mission's events at the same time: the plan is made outside the
// mission's mutex, so an event does not wait for the planning time, and a plan made stale by
// an event is made again from the new state.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>

#include "auvplan/service/service.hpp"

namespace auvplan::service {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

class PlanConcurrency : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("auvplan-plan-concurrency-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // A G1-size mission (50 waypoints, 1197 edges): `auto` plans it for its whole time limit.
    const fs::path file = dir_ / "g1.json";
    const std::string cmd = std::string(AUVPLAN_CLI) + " generate --preset G1 --seed 4 -o " +
                            file.string() + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    mission_ = text.str();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string mission_;
};

TEST_F(PlanConcurrency, AnEventDoesNotWaitForAPlanOfItsMission) {
  ServiceOptions o;
  o.db = (dir_ / "s.db").string();
  o.plan_time_limit = 1.0;
  Service svc(o);
  const Response created = svc.handle("POST", "/missions", mission_);
  ASSERT_EQ(created.status, 201) << created.body;
  const auto id = json::parse(created.body)["id"].get<std::int64_t>();
  const std::string path = "/missions/" + std::to_string(id);

  const auto plan_start = Clock::now();
  auto plan = std::async(std::launch::async, [&] {
    return svc.handle("POST", path + "/plan", R"({"planner": "auto", "time_limit": 1.0})");
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the plan is under way
  const auto event_start = Clock::now();
  const Response event =
      svc.handle("POST", path + "/events",
                 R"({"type": "time", "elapsed": 10, "time_remaining": 20000, "replan": false})");
  const double event_seconds = seconds_since(event_start);
  const Response planned = plan.get();
  const double plan_seconds = seconds_since(plan_start);

  ASSERT_EQ(event.status, 201) << event.body;
  ASSERT_EQ(planned.status, 200) << planned.body;
  // The plan used its limit (so the event was posted while it ran) ...
  EXPECT_GE(plan_seconds, 0.9);
  // ... and the event was answered without waiting for it (under the mutex it took >= 0.8 s).
  EXPECT_LT(event_seconds, 0.5);
  // The event made the first plan stale: the stored one is made from the new state.
  const json doc = json::parse(planned.body);
  EXPECT_DOUBLE_EQ(doc["plan"]["replan"]["time_left"].get<double>(), 20000.0);
  const Response current = svc.handle("GET", path + "/plan", "");
  ASSERT_EQ(current.status, 200);
  EXPECT_EQ(json::parse(current.body)["plan_id"], doc["plan_id"]);
}

}  // namespace
}  // namespace auvplan::service
