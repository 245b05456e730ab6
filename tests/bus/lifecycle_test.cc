// Lifecycle handshake (READY -> START -> DONE) over the in-process bus.
#include "bus/lifecycle.h"

#include <gtest/gtest.h>

#include <chrono>

#include "bus/in_process_bus.h"

namespace hpp {
namespace {

using namespace std::chrono_literals;

TEST(Lifecycle, MasterStartsAfterAllReadyAndCollectsDone) {
  InProcessBus bus(BusConfig{});
  LifecycleMaster dut(bus, 0);
  LifecycleMember a(bus, 1, "a");
  LifecycleMember b(bus, 2, "b");
  a.AnnounceReady();
  EXPECT_FALSE(dut.WaitForReady({1, 2}, 50ms)) << "b is not ready yet";
  b.AnnounceReady();
  EXPECT_TRUE(dut.WaitForReady({1, 2}, 50ms));
  dut.Start(SimTime::FromWholeSeconds(600));
  const auto end = a.WaitForStart(50ms);
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(*end, SimTime::FromWholeSeconds(600));
  EXPECT_EQ(b.WaitForStart(50ms), SimTime::FromWholeSeconds(600));
  a.AnnounceDone();
  EXPECT_FALSE(dut.WaitForDone({1, 2}, 50ms));
  b.AnnounceDone();
  EXPECT_TRUE(dut.WaitForDone({1, 2}, 50ms));
}

TEST(Lifecycle, NoStartEndsTheWaitAfterTheTimeout) {
  InProcessBus bus(BusConfig{});
  LifecycleMember dut(bus, 1, "lonely");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(dut.WaitForStart(100ms).has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 100ms);
}

}  // namespace
}  // namespace hpp
