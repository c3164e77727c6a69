// StopCondition's clocks: wall time by default, the creating thread's CPU time on request.
#include "auvplan/planners/stop_condition.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace auvplan {
namespace {

using namespace std::chrono_literals;

// Spins until `stop` says the time is up, or fails after `guard` of wall time.
void spin_until_up(const StopCondition& stop, std::chrono::milliseconds guard) {
  const auto deadline = std::chrono::steady_clock::now() + guard;
  volatile double sink = 0.0;
  while (!stop.time_is_up()) {
    sink = sink + 1.0;
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the CPU clock never advanced";
  }
}

TEST(StopCondition, ACpuClockIgnoresTimeSpentAsleep) {
  StopCondition wall;
  wall.with_time_limit(0.02);
  StopCondition cpu;
  cpu.with_time_limit(0.02).with_cpu_clock();
  EXPECT_TRUE(cpu.cpu_clock());
  EXPECT_FALSE(wall.cpu_clock());
  std::this_thread::sleep_for(60ms);
  EXPECT_TRUE(wall.time_is_up());
  EXPECT_FALSE(cpu.time_is_up()) << cpu.elapsed() << " s of CPU while asleep";
  spin_until_up(cpu, 10s);
  EXPECT_GE(cpu.elapsed(), 0.02);
}

TEST(StopCondition, ACpuClockCountsTheThreadThatSetItOnly) {
  StopCondition cpu;
  cpu.with_time_limit(0.02).with_cpu_clock();
  // Another thread burns CPU and reads the same condition: its work is not counted.
  std::thread busy([&cpu] {
    const auto end = std::chrono::steady_clock::now() + 60ms;
    volatile double sink = 0.0;
    while (std::chrono::steady_clock::now() < end) sink = sink + 1.0;
    EXPECT_FALSE(cpu.time_is_up());
  });
  busy.join();
  EXPECT_LT(cpu.elapsed(), 0.02);
}

TEST(StopCondition, OnThisThreadCountsTheCallingThreadsCpu) {
  StopCondition cpu;
  cpu.with_time_limit(10.0).with_cpu_clock().with_target_weight(5.0);
  // The creator waits in join(): its CPU clock stands still, the helper's runs.
  std::thread helper([&cpu] {
    const StopCondition own = cpu.on_this_thread(0.02);
    EXPECT_TRUE(own.cpu_clock());
    EXPECT_DOUBLE_EQ(own.time_limit(), 0.02);
    EXPECT_TRUE(own.should_stop(0, 0, 5.0));  // the target weight carries over
    EXPECT_FALSE(own.time_is_up());
    spin_until_up(own, 10s);
  });
  helper.join();
  EXPECT_LT(cpu.elapsed(), 0.02);
  StopCondition wall;
  wall.with_time_limit(1.0).with_max_iterations(3);
  const StopCondition derived = wall.on_this_thread(0.5);
  EXPECT_FALSE(derived.cpu_clock());
  EXPECT_EQ(derived.max_iterations(), -1);  // only the time, the target and the cancel flag
}

TEST(StopCondition, RestartingTheClockRestartsTheCpuCount) {
  StopCondition cpu;
  cpu.with_time_limit(0.01).with_cpu_clock();
  spin_until_up(cpu, 10s);
  cpu.restart_clock();
  EXPECT_FALSE(cpu.time_is_up());
}

}  // namespace
}  // namespace auvplan
