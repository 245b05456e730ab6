#include "bus/discovery_repair.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace hpp {
namespace {

using std::chrono::seconds;
using Cause = DiscoveryRepair::Cause;

DiscoveryRepair::Params Defaults() { return {seconds(10), seconds(15), 4}; }

TEST(DiscoveryRepair, MatchesThatKeepComingNeverTriggerARebuild) {
  const auto t0 = DiscoveryRepair::Clock::time_point{};
  DiscoveryRepair dut(Defaults(), t0);
  // One more match every 10 s for 100 s, never complete: each change restarts the clock.
  for (int k = 1; k <= 10; ++k) {
    EXPECT_EQ(dut.Poll(t0 + seconds(10 * k), k, false, std::nullopt), Cause::kNone) << k;
  }
}

TEST(DiscoveryRepair, NoMatchChangeForTheLimitWhileIncompleteTriggersARebuild) {
  const auto t0 = DiscoveryRepair::Clock::time_point{};
  DiscoveryRepair dut(Defaults(), t0);
  EXPECT_EQ(dut.Poll(t0 + seconds(2), 7, false, std::nullopt), Cause::kNone);
  EXPECT_EQ(dut.Poll(t0 + seconds(16), 7, false, std::nullopt), Cause::kNone);  // 14 s since the change
  EXPECT_EQ(dut.Poll(t0 + seconds(17), 7, false, std::nullopt), Cause::kNoProgress);
  // A complete wait never rebuilds, however old its last change.
  EXPECT_EQ(dut.Poll(t0 + seconds(40), 7, true, std::nullopt), Cause::kNone);
}

TEST(DiscoveryRepair, AHandshakeInProgressForTheLimitTriggersARebuildFirst) {
  const auto t0 = DiscoveryRepair::Clock::time_point{};
  DiscoveryRepair dut(Defaults(), t0);
  EXPECT_EQ(dut.Poll(t0 + seconds(5), 3, false, seconds(9)), Cause::kNone);
  EXPECT_EQ(dut.Poll(t0 + seconds(6), 3, false, seconds(10)), Cause::kStuckHandshake);
  EXPECT_EQ(dut.Poll(t0 + seconds(6), 3, true, seconds(60)), Cause::kNone);
}

TEST(DiscoveryRepair, ARebuildRestartsTheClockAndTheBudgetEnds) {
  const auto t0 = DiscoveryRepair::Clock::time_point{};
  DiscoveryRepair dut({seconds(10), seconds(15), 2}, t0);
  auto now = t0;
  EXPECT_EQ(dut.Poll(now, 5, false, std::nullopt), Cause::kNone);  // 5 matches at the start
  for (int k = 1; k <= 2; ++k) {
    now += seconds(15);
    ASSERT_EQ(dut.Poll(now, 5, false, std::nullopt), Cause::kNoProgress) << k;
    dut.Rebuilt(now);
    EXPECT_EQ(dut.rebuilds(), k);
    // The new participant starts from no match: its first matches count as progress.
    EXPECT_EQ(dut.Poll(now + seconds(1), 5, false, std::nullopt), Cause::kNone);
    now += seconds(1);
  }
  EXPECT_EQ(dut.Poll(now + seconds(100), 5, false, seconds(100)), Cause::kNone);  // budget spent
  EXPECT_EQ(dut.rebuilds(), 2);
}

TEST(DiscoveryRepair, APeersRequestRebuildsAnIncompleteWaitAtOnceAndIsIgnoredByACompleteOne) {
  const auto t0 = DiscoveryRepair::Clock::time_point{};
  DiscoveryRepair dut(Defaults(), t0);
  EXPECT_EQ(dut.Poll(t0 + seconds(1), 4, true, std::nullopt, true), Cause::kNone);
  EXPECT_EQ(dut.Poll(t0 + seconds(1), 4, false, std::nullopt, true), Cause::kAskedByPeer);
  dut.Rebuilt(t0 + seconds(1));
  DiscoveryRepair spent({seconds(10), seconds(15), 0}, t0);
  EXPECT_EQ(spent.Poll(t0 + seconds(1), 4, false, std::nullopt, true), Cause::kNone);
}

TEST(DiscoveryRepair, BadParametersAreRefusedWithTheField) {
  const auto t0 = DiscoveryRepair::Clock::time_point{};
  try {
    DiscoveryRepair dut({seconds(10), seconds(0), 4}, t0);
    FAIL() << "no_progress_after 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_progress_after must be > 0, got 0 ms"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DiscoveryRepair({seconds(10), seconds(15), -1}, t0), std::invalid_argument);
  EXPECT_THROW(DiscoveryRepair({seconds(-1), seconds(15), 4}, t0), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
