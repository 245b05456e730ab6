#include "bus/periodic_loop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace hpp {
namespace {

TEST(PeriodicLoop, A100HzLoopRunsEveryTickAndReportsOverruns) {
  PeriodicLoop dut({SimTime::FromMilliseconds(10), 1.0});
  std::vector<SimTime> ticks;
  const auto t0 = std::chrono::steady_clock::now();
  const auto stats = dut.Run(SimTime::FromMilliseconds(300), [&](SimTime t) {
    ticks.push_back(t);
    return true;
  });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(ticks.size(), 30u);
  EXPECT_EQ(stats.ticks, 30);
  for (std::size_t k = 0; k < ticks.size(); ++k) EXPECT_EQ(ticks[k], SimTime::FromMilliseconds(10 * static_cast<std::int64_t>(k)));
  EXPECT_GE(wall_s, 0.29);  // tick 29 starts no earlier than 290 ms after tick 0
  std::printf("100 Hz loop: %lld ticks, %lld overruns, worst start lateness %.3f ms, wall %.3f s\n",
              static_cast<long long>(stats.ticks), static_cast<long long>(stats.overruns),
              static_cast<double>(stats.max_start_late_ns) * 1e-6, wall_s);
  RecordProperty("overruns", static_cast<int>(stats.overruns));
}

TEST(PeriodicLoop, SpeedFactorScalesTheWallTimeAndAnOverrunIsCounted) {
  PeriodicLoop dut({SimTime::FromMilliseconds(10), 4.0});  // 2.5 ms wall per tick
  const auto t0 = std::chrono::steady_clock::now();
  const auto stats = dut.Run(SimTime::FromMilliseconds(200), [&](SimTime t) {
    if (t == SimTime::FromMilliseconds(50)) std::this_thread::sleep_for(std::chrono::milliseconds(8));
    return true;
  });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(stats.ticks, 20);
  EXPECT_GE(wall_s, 0.0475);
  EXPECT_GE(stats.overruns, 1) << "an 8 ms callback in a 2.5 ms slot must overrun";
}

TEST(PeriodicLoop, CallbackCanStopTheLoop) {
  PeriodicLoop dut({SimTime::FromMilliseconds(1), 1.0});
  const auto stats = dut.Run(SimTime::FromWholeSeconds(10), [](SimTime t) { return t < SimTime::FromMilliseconds(4); });
  EXPECT_EQ(stats.ticks, 5);
}

// A restarted process joins a clock that started before it: its ticks keep the slots of that
// clock, and the ticks whose slots passed while it started up run at once, counted as overruns.
TEST(PeriodicLoop, JoiningARunningClockKeepsItsSlotsAndCatchesUpWhatPassed) {
  PeriodicLoop dut({SimTime::FromMilliseconds(10), 1.0});
  const auto origin = std::chrono::steady_clock::now() - std::chrono::milliseconds(95);  // tick 9 was due 5 ms ago
  std::vector<SimTime> ticks;
  std::vector<double> started_ms;  // after the origin
  const auto stats = dut.Run(SimTime::FromMilliseconds(73), SimTime::FromMilliseconds(150), origin, [&](SimTime t) {
    ticks.push_back(t);
    started_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - origin).count());
    return true;
  });
  // Ticks 80..140 ms: the first tick on the grid at or after `from`, none skipped.
  ASSERT_EQ(ticks.size(), 7u);
  for (std::size_t k = 0; k < ticks.size(); ++k) EXPECT_EQ(ticks[k], SimTime::FromMilliseconds(80 + 10 * static_cast<std::int64_t>(k)));
  // 80 and 90 ms were past: they run at once and overrun; 100 ms onwards start no earlier than
  // their slot on the origin's clock.
  EXPECT_GE(stats.overruns, 1);
  for (std::size_t k = 2; k < ticks.size(); ++k) EXPECT_GE(started_ms[k], 80.0 + 10.0 * static_cast<double>(k));
  EXPECT_GE(stats.max_start_late_ns, 14'000'000) << "tick 80 ms started at least 15 ms after its slot";
}

TEST(PeriodicLoop, BadParametersThrowNamingTheField) {
  EXPECT_THAT([] { PeriodicLoop({kZeroTime, 1.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("period")));
  EXPECT_THAT([] { PeriodicLoop({kOneMillisecond, -2.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("speed_factor")));
}

}  // namespace
}  // namespace hpp
