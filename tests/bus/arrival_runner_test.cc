// RunLockstepOnArrival (bus/lockstep_runner.h): the node ticks on the thread that delivers its
// last missing input, with the same ticks and inputs as RunLockstep; a missing producer ends the
// segment after the grace naming the input, a stop releases it, and an exception in Tick reaches
// the caller.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bus/in_process_bus.h"
#include "bus/lockstep_gate.h"
#include "bus/lockstep_runner.h"
#include "bus/stop_signal.h"
#include "idl/hpp_msgs.h"

namespace hpp {
namespace {

constexpr SimTime kStep = SimTime::FromMilliseconds(10);
constexpr std::uint32_t kProducer = 7;

// Takes its meter input at every tick and remembers what it saw and on which thread.
class Consumer final : public LockstepNode {
 public:
  explicit Consumer(Reader<msg::MeterSample>& in, std::int64_t throw_at_tick = -1)
      : in_(in), throw_at_(throw_at_tick) {}
  std::string name() const override { return "consumer"; }
  NodeSchedule schedule() const override { return NodeSchedule{kStep, kZeroTime}; }
  void Tick(SimTime t) override {
    if (static_cast<std::int64_t>(ticks.size()) == throw_at_) throw std::runtime_error("tick failed");
    std::vector<std::int64_t> stamps;
    for (const auto& item : in_.Take(t)) stamps.push_back(item.sample.stamp_ns());
    ticks.push_back(t.ns());
    seen.push_back(stamps);
    threads.push_back(std::this_thread::get_id());
  }
  std::vector<std::int64_t> ticks;
  std::vector<std::vector<std::int64_t>> seen;
  std::vector<std::thread::id> threads;

 private:
  Reader<msg::MeterSample>& in_;
  std::int64_t throw_at_;
};

struct Rig {
  InProcessBus bus{BusConfig{}};
  Writer<msg::MeterSample> out = bus.CreateWriter<msg::MeterSample>(kTopicMeterSample);
  std::shared_ptr<Reader<msg::MeterSample>> in = bus.CreateReader<msg::MeterSample>(kTopicMeterSample, "meter->plant");
  LockstepGate gate;
  explicit Rig(std::chrono::milliseconds grace) : gate(bus.signal(), grace) {
    in->ExpectProducer(kProducer, NodeSchedule{kStep, kZeroTime});
    gate.Watch(*in);
  }
  void Write(std::int64_t k) {
    msg::MeterSample s;
    s.id(kProducer);
    s.p_mw(static_cast<double>(k));
    s.f_hz(50.0);
    out.Write(s, kStep * k);
  }
};

class ArrivalRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override { ResetStopRequest(); }
  void TearDown() override { ResetStopRequest(); }
};

TEST_F(ArrivalRunnerTest, TicksOnTheProducerThreadWithTheInputsOfRunLockstep) {
  constexpr std::int64_t kTicks = 50;
  const SimTime end = kStep * kTicks;

  // Reference: RunLockstep with every input written beforehand.
  Rig ref(std::chrono::milliseconds(5'000));
  for (std::int64_t k = 0; k < kTicks; ++k) ref.Write(k);
  Consumer expected(*ref.in);
  const LockstepRunResult r0 = RunLockstep(expected, ref.gate, end);
  ASSERT_EQ(r0.ticks, kTicks);

  // Arrival-driven, the producer writing from its own thread, slower than the consumer.
  Rig rig(std::chrono::milliseconds(5'000));
  Consumer node(*rig.in);
  std::thread::id producer_thread;
  std::thread producer([&] {
    producer_thread = std::this_thread::get_id();
    for (std::int64_t k = 0; k < kTicks; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      rig.Write(k);
    }
  });
  const LockstepRunResult r = RunLockstepOnArrival(node, rig.gate, end);
  producer.join();

  EXPECT_FALSE(r.failure.has_value());
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.ticks, kTicks);
  EXPECT_EQ(node.ticks, expected.ticks);
  EXPECT_EQ(node.seen, expected.seen);  // tick k saw exactly the sample stamped k - 1
  for (std::size_t k = 1; k < node.seen.size(); ++k) {
    ASSERT_EQ(node.seen[k].size(), 1u) << "tick " << k;
    EXPECT_EQ(node.seen[k][0], (kStep * static_cast<std::int64_t>(k - 1)).ns());
  }
  // Tick 0 needs no input and runs on the caller; each later tick waited for its input (the
  // producer sleeps 2 ms per sample) and ran on the thread that wrote it.
  EXPECT_EQ(node.threads.front(), std::this_thread::get_id());
  std::int64_t on_producer = 0;
  for (const auto& id : node.threads) on_producer += id == producer_thread ? 1 : 0;
  EXPECT_GE(on_producer, kTicks - 2);
  EXPECT_GE(rig.gate.blocking_waits(), static_cast<std::uint64_t>(kTicks - 2));
}

TEST_F(ArrivalRunnerTest, AProducerThatStopsEndsTheSegmentAfterTheGraceNamingItsSample) {
  Rig rig(std::chrono::milliseconds(300));
  Consumer node(*rig.in);
  for (std::int64_t k = 0; k <= 5; ++k) rig.Write(k);  // stamps 0..50 ms: ticks 0..60 ms can run
  const auto t0 = std::chrono::steady_clock::now();
  const LockstepRunResult r = RunLockstepOnArrival(node, rig.gate, SimTime::FromWholeSeconds(1));
  const auto waited = std::chrono::steady_clock::now() - t0;
  ASSERT_TRUE(r.failure.has_value());
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.ticks, 7);
  EXPECT_EQ(r.failure->key, kProducer);
  EXPECT_EQ(r.failure->stamp_ns, (kStep * 6).ns());
  EXPECT_EQ(r.failure->highest_stamp_ns, (kStep * 5).ns());
  EXPECT_GE(waited, std::chrono::milliseconds(300));
}

TEST_F(ArrivalRunnerTest, AStopReleasesTheWaitWithoutAFailure) {
  Rig rig(std::chrono::milliseconds(60'000));
  Consumer node(*rig.in);
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    RequestStop(SIGINT);
  });
  const LockstepRunResult r = RunLockstepOnArrival(node, rig.gate, SimTime::FromWholeSeconds(10));
  stopper.join();
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.failure.has_value());
  EXPECT_EQ(r.ticks, 1);  // tick 0 needs no input; tick 10 ms waits for the stamp 0 sample
}

TEST_F(ArrivalRunnerTest, AnExceptionInATickOnAnotherThreadReachesTheCaller) {
  Rig rig(std::chrono::milliseconds(5'000));
  Consumer node(*rig.in, /*throw_at_tick=*/3);
  std::thread producer([&] {
    for (std::int64_t k = 0; k < 10; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      rig.Write(k);
    }
  });
  EXPECT_THROW(RunLockstepOnArrival(node, rig.gate, SimTime::FromWholeSeconds(1)), std::runtime_error);
  producer.join();
  EXPECT_EQ(node.ticks.size(), 3u);
}

}  // namespace
}  // namespace hpp
