// Stop requests (bus/stop_signal.h): the lockstep loop, the gate and the in-process scheduler end
// at the next tick, and a node blocked on a producer that never writes is released by the stop.
#include "bus/stop_signal.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

#include "bus/in_process_bus.h"
#include "bus/lockstep_gate.h"
#include "bus/lockstep_runner.h"
#include "idl/hpp_msgs.h"

namespace hpp {
namespace {

constexpr SimTime kStep = SimTime::FromMilliseconds(10);

// Counts its ticks and requests a stop at tick `stop_at` (0: never).
class CountingNode final : public LockstepNode {
 public:
  explicit CountingNode(std::int64_t stop_at) : stop_at_(stop_at) {}
  std::string name() const override { return "counting"; }
  NodeSchedule schedule() const override { return NodeSchedule{kStep, kZeroTime}; }
  void Tick(SimTime) override {
    if (++ticks == stop_at_) RequestStop(SIGTERM);
  }
  std::int64_t ticks = 0;

 private:
  std::int64_t stop_at_;
};

class StopSignalTest : public ::testing::Test {
 protected:
  void SetUp() override { ResetStopRequest(); }
  void TearDown() override { ResetStopRequest(); }
};

TEST_F(StopSignalTest, RunLockstepEndsBeforeTheTickAfterTheStop) {
  InProcessBus bus(BusConfig{});
  LockstepGate gate(bus.signal(), std::chrono::milliseconds(0));
  CountingNode node(/*stop_at=*/7);
  const LockstepRunResult r = RunLockstep(node, gate, SimTime::FromWholeSeconds(10));
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.failure.has_value());
  EXPECT_EQ(r.ticks, 7);  // of 1000: the tick that saw the stop was the last
  EXPECT_EQ(node.ticks, 7);
  EXPECT_EQ(StopSignal(), SIGTERM);
}

TEST_F(StopSignalTest, WithoutAStopEveryTickRuns) {
  InProcessBus bus(BusConfig{});
  LockstepGate gate(bus.signal(), std::chrono::milliseconds(0));
  CountingNode node(/*stop_at=*/0);
  const LockstepRunResult r = RunLockstep(node, gate, SimTime::FromWholeSeconds(1));
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.ticks, 100);
}

TEST_F(StopSignalTest, InProcessSchedulerStopsAtTheNextRound) {
  CountingNode a(/*stop_at=*/5), b(/*stop_at=*/0);
  InProcessScheduler sched(kStep);
  sched.Add(a);
  sched.Add(b);
  const std::int64_t ticks = sched.Run(SimTime::FromWholeSeconds(10));
  // Both nodes ran the round of tick 5 (a requested the stop during it), none ran tick 6.
  EXPECT_EQ(a.ticks, 5);
  EXPECT_EQ(b.ticks, 5);
  EXPECT_EQ(ticks, 10);
}

// A consumer whose producer never writes waits for the grace (60 s here); a stop from another
// thread must end that wait without an input failure. The ctest timeout guards against a hang.
TEST_F(StopSignalTest, AStopReleasesANodeBlockedOnAMissingInput) {
  InProcessBus bus(BusConfig{});
  auto reader = bus.CreateReader<msg::MeterSample>(kTopicMeterSample, "meter->plant");
  reader->ExpectProducer(7, NodeSchedule{kStep, kZeroTime});
  LockstepGate gate(bus.signal(), std::chrono::milliseconds(60'000));
  gate.Watch(*reader);
  CountingNode node(/*stop_at=*/0);
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    RequestStop(SIGINT);
  });
  const LockstepRunResult r = RunLockstep(node, gate, SimTime::FromWholeSeconds(10));
  stopper.join();
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.failure.has_value());
  EXPECT_EQ(node.ticks, 1);  // tick 0 needs no input; tick 10 ms waits for the producer's 0 ms sample
  EXPECT_EQ(StopSignal(), SIGINT);
}

}  // namespace
}  // namespace hpp
