// A plan request and the mission's events at the same time: the plan is made outside the
// mission's mutex, so an event does not wait for the planning time; a plan made stale by an
// event is made again from the new state, and one overtaken twice is answered but not kept.

#include <fmt/format.h>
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

  ServiceOptions options(double plan_time_limit) const {
    ServiceOptions o;
    o.db = (dir_ / "s.db").string();
    o.plan_time_limit = plan_time_limit;
    return o;
  }
  // Posts the mission; its path, "/missions/ID".
  std::string create(Service& svc) const {
    const Response created = svc.handle("POST", "/missions", mission_);
    EXPECT_EQ(created.status, 201) << created.body;
    return "/missions/" + std::to_string(json::parse(created.body).value("id", 0));
  }

  fs::path dir_;
  std::string mission_;
};

TEST_F(PlanConcurrency, AnEventDoesNotWaitForAPlanOfItsMission) {
  Service svc(options(1.0));
  const std::string path = create(svc);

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

TEST_F(PlanConcurrency, APlanOvertakenTwiceIsAnsweredStaleAndNotMadeCurrent) {
  Service svc(options(2.0));
  const std::string path = create(svc);
  const Response first = svc.handle("POST", path + "/plan", R"({"time_limit": 0.05})");
  ASSERT_EQ(first.status, 200) << first.body;

  auto plan = std::async(std::launch::async, [&] {
    return svc.handle("POST", path + "/plan", R"({"planner": "auto", "time_limit": 2.0})");
  });
  const auto post_event = [&](int elapsed) {
    const Response event = svc.handle(
        "POST", path + "/events",
        fmt::format(
            R"({{"type": "time", "elapsed": {}, "time_remaining": 20000, "replan": false}})",
            elapsed));
    EXPECT_EQ(event.status, 201) << event.body;
  };
  // One event in each of the two tries, each of which takes its 2 s limit (the margins
  // leave room for a slow machine's overrun).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  post_event(10);
  std::this_thread::sleep_for(std::chrono::milliseconds(2700));
  post_event(20);
  const Response planned = plan.get();
  ASSERT_EQ(planned.status, 200) << planned.body;
  const json doc = json::parse(planned.body);
  EXPECT_EQ(doc.value("stale", false), true) << planned.body;
  EXPECT_TRUE(doc["plan_id"].is_null());
  EXPECT_EQ(doc["state_event_id"], 1);  // made after the first event, before the second
  // The current plan is still the first one, and no plan was stored for the stale reply.
  const Response current = svc.handle("GET", path + "/plan", "");
  ASSERT_EQ(current.status, 200);
  EXPECT_EQ(json::parse(current.body)["plan_id"], json::parse(first.body)["plan_id"]);
  EXPECT_EQ(json::parse(svc.handle("GET", path + "/history", "").body)["plans"].size(), 1u);
}

}  // namespace
}  // namespace auvplan::service
