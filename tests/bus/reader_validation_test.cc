// The reader's input checks (in process): bad samples are rejected and counted before they are
// queued, a sample with bad content still proves its producer's progress (no lockstep
// deadlock), bad stamps do not; Bus::Stats; the JSON form; the latency statistics in real time.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "bus/bus.h"
#include "bus/in_process_bus.h"
#include "idl/hpp_msgs.h"

namespace hpp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

NodeSchedule Every10Ms() {
  NodeSchedule s;
  s.period = SimTime::FromMilliseconds(10);
  return s;
}

BusConfig LockstepConfig() {
  BusConfig c;
  c.base_step = SimTime::FromMilliseconds(10);
  return c;
}

void WriteF(Writer<msg::GridFrequency>& w, std::uint32_t key, double f_hz, SimTime t) {
  msg::GridFrequency m;
  m.id(key);
  m.f_hz(f_hz);
  w.Write(m, t);
}

TEST(ReaderValidation, BadSamplesAreRejectedCountedAndNeverDelivered) {
  InProcessBus bus(LockstepConfig());
  auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  const double values[] = {50.0, kNaN, 49.9, kInf, -kInf, 12.0, 50.1};
  for (int i = 0; i < 7; ++i) WriteF(w, 1, values[i], SimTime::FromMilliseconds(10 * i));
  std::vector<double> got;
  for (const auto& item : dut->Take(SimTime::FromWholeSeconds(1))) got.push_back(item.sample.f_hz());
  EXPECT_EQ(got, (std::vector<double>{50.0, 49.9, 50.1}));
  EXPECT_EQ(dut->arrived_count(), 7u);
  EXPECT_EQ(dut->rejected_count(), 4u);
  EXPECT_EQ(dut->rejected_count(RejectReason::kNonFinite), 3u);
  EXPECT_EQ(dut->rejected_count(RejectReason::kOutOfRange), 1u);
  EXPECT_EQ(dut->dropped_count(), 0u) << "a rejection is not a link-model drop";
}

TEST(ReaderValidation, BadContentStillSatisfiesTheLockstepBarrier) {
  InProcessBus bus(LockstepConfig());
  auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  dut->ExpectProducer(1, Every10Ms());
  WriteF(w, 1, 50.0, kZeroTime);
  WriteF(w, 1, kNaN, SimTime::FromMilliseconds(10));
  EXPECT_FALSE(dut->FirstMissing(SimTime::FromMilliseconds(20)).has_value())
      << "the NaN sample proves the producer reached 10 ms";
  const auto missing = dut->FirstMissing(SimTime::FromMilliseconds(30));
  ASSERT_TRUE(missing.has_value());
  EXPECT_EQ(missing->stamp_ns, SimTime::FromMilliseconds(20).ns());
  const auto& items = dut->Take(SimTime::FromMilliseconds(20));
  ASSERT_EQ(items.size(), 1u) << "only the valid sample is delivered: the node holds it";
  EXPECT_DOUBLE_EQ(items[0].sample.f_hz(), 50.0);
  EXPECT_EQ(dut->HighestStamp(1), SimTime::FromMilliseconds(10).ns());
}

TEST(ReaderValidation, StampsPastTheRunEndAndReplaysAreRejectedWithoutProgress) {
  InProcessBus bus(LockstepConfig());
  bus.SetRunEnd(SimTime::FromMilliseconds(50));
  auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  WriteF(w, 1, 50.0, SimTime::FromMilliseconds(20));
  WriteF(w, 1, 50.0, SimTime::FromMilliseconds(20));  // duplicate stamp
  WriteF(w, 1, 50.0, SimTime::FromMilliseconds(10));  // replay of an older tick
  WriteF(w, 1, 50.0, SimTime::FromMilliseconds(50));  // the first sim time not run
  WriteF(w, 2, 50.0, SimTime::FromMilliseconds(60));  // past the end, first of its key
  EXPECT_EQ(dut->rejected_count(RejectReason::kStampNotIncreasing), 2u);
  EXPECT_EQ(dut->rejected_count(RejectReason::kStampPastEnd), 2u);
  EXPECT_EQ(dut->HighestStamp(1), SimTime::FromMilliseconds(20).ns()) << "a stamp past the end is no progress";
  EXPECT_FALSE(dut->HighestStamp(2).has_value());
  EXPECT_EQ(dut->Take(SimTime::FromWholeSeconds(1)).size(), 1u);
}

TEST(ReaderValidation, KeysOfNoExpectedProducerAreRejectedWithoutProgressInBothModes) {
  for (const TimeMode mode : {TimeMode::kLockstep, TimeMode::kRealTime}) {
    BusConfig config = LockstepConfig();
    config.mode = mode;
    InProcessBus bus(config);
    auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
    auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
    dut->ExpectProducer(1, Every10Ms());
    WriteF(w, 1, 50.0, kZeroTime);
    WriteF(w, 7, 49.0, SimTime::FromMilliseconds(10));  // a stranger's key
    WriteF(w, 7, 49.0, SimTime::FromMilliseconds(20));
    EXPECT_EQ(dut->rejected_count(RejectReason::kUnexpectedKey), 2u);
    EXPECT_EQ(dut->rejected_count(), 2u);
    EXPECT_FALSE(dut->HighestStamp(7).has_value()) << "no progress of an unknown producer";
    const auto& items = dut->Take(SimTime::FromWholeSeconds(1));
    ASSERT_EQ(items.size(), 1u);
    EXPECT_EQ(items[0].sample.id(), 1u);
  }
}

TEST(ReaderValidation, StampRulesApplyInLockstepOnlyAndNotToLifecycle) {
  BusConfig rt = LockstepConfig();
  rt.mode = TimeMode::kRealTime;
  InProcessBus bus(rt);
  bus.SetRunEnd(SimTime::FromMilliseconds(10));
  auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  WriteF(w, 1, 50.0, SimTime::FromMilliseconds(20));
  WriteF(w, 1, 50.0, SimTime::FromMilliseconds(20));
  EXPECT_EQ(dut->rejected_count(), 0u);

  InProcessBus lockstep(LockstepConfig());
  auto lw = lockstep.CreateWriter<msg::Lifecycle>(kTopicLifecycle);
  auto lr = lockstep.CreateReader<msg::Lifecycle>(kTopicLifecycle, "clock");
  for (int i = 0; i < 3; ++i) {
    msg::Lifecycle m;
    m.id(7);
    lw.Write(m, kZeroTime);  // lifecycle samples are all stamped 0
  }
  EXPECT_EQ(lr->rejected_count(), 0u);
  EXPECT_EQ(lr->Take(kZeroTime + SimTime::FromMilliseconds(10)).size(), 3u);
}

TEST(ReaderValidation, TheRawRecordKeepsRejectedSamples) {
  InProcessBus bus(LockstepConfig());
  auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "recorder");
  WriteF(w, 1, kNaN, kZeroTime);
  WriteF(w, 1, 50.0, SimTime::FromMilliseconds(10));
  EXPECT_EQ(dut->TakeArrivedRaw().size(), 2u) << "the recorder records what was sent";
  EXPECT_EQ(dut->rejected_count(), 1u);
}

TEST(BusStats, PerTopicCountsAndPerLinkClassHistogramsWithoutTheRecorder) {
  BusConfig config = LockstepConfig();
  LinkModelParams lossy;
  lossy.loss_probability = 1.0;
  config.links.Set("meter->plant", lossy);
  InProcessBus bus(config);
  auto wf = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto wm = bus.CreateWriter<msg::MeterSample>(kTopicMeterSample);
  auto rf = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  auto rm = bus.CreateReader<msg::MeterSample>(kTopicMeterSample, "meter->plant");
  auto rec = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "recorder");
  for (int i = 0; i < 4; ++i) WriteF(wf, 1, i == 2 ? kNaN : 50.0, SimTime::FromMilliseconds(10 * i));
  msg::MeterSample m;
  m.id(1);
  m.f_hz(50.0);
  wm.Write(m, kZeroTime);
  rf->Take(SimTime::FromWholeSeconds(1));
  rm->Take(SimTime::FromWholeSeconds(1));
  const BusStats dut = bus.Stats();
  ASSERT_EQ(dut.topics.size(), 2u);
  EXPECT_EQ(dut.topics.at(kTopicGridFrequency), (TopicStats{4, 1, 0, 0, 0, 0})) << "the recorder reader is left out";
  EXPECT_EQ(dut.topics.at(kTopicMeterSample), (TopicStats{1, 0, 1, 0, 0, 0}));
  ASSERT_EQ(dut.links.count("recorder"), 0u);
  EXPECT_EQ(dut.links.at("grid->asset").latency.count(), 3u);
  EXPECT_EQ(dut.links.at("grid->asset").injected_delay.max_ns(), 0);
  EXPECT_EQ(dut.links.at("meter->plant").latency.count(), 0u);
}

TEST(BusStats, JsonRoundTripAndMerge) {
  BusStats a;
  a.topics["t"] = {5, 1, 2, 3, 0, 0};
  a.links["grid->asset"].latency.Add(123'456);
  a.links["grid->asset"].injected_delay.Add(50'000'000);
  a.links["grid->asset"].transport.Add(80'000);
  BusStats b;
  b.topics["t"] = {1, 1, 0, 0, 0, 0};
  b.topics["u"] = {2, 0, 0, 0, 0, 0};
  b.links["grid->asset"].latency.Add(7'000'000);
  NodeRunStats node{"wt1", 3001, "realtime", 500, 4, 1'500'000, 0, 15, 2, a, "asset_node", 1.25, 18.5};
  const NodeRunStats back = NodeRunStatsFromJson(nlohmann::json::parse(ToJson(node).dump()));
  EXPECT_EQ(back.node, "wt1");
  EXPECT_EQ(back.id, 3001u);
  EXPECT_EQ(back.overruns, 4);
  EXPECT_EQ(back.max_start_late_ns, 1'500'000);
  EXPECT_EQ(back.bus, a);
  EXPECT_EQ(back.stopped_by_signal, 15);
  EXPECT_EQ(back.discovery_restarts, 2);
  BusStats dut = a;
  dut.Merge(b);
  EXPECT_EQ(dut.topics.at("t"), (TopicStats{6, 2, 2, 3, 0, 0}));
  EXPECT_EQ(dut.topics.at("u"), (TopicStats{2, 0, 0, 0, 0, 0}));
  EXPECT_EQ(dut.links.at("grid->asset").latency.count(), 2u);
  EXPECT_EQ(dut.links.at("grid->asset").latency.max_ns(), 7'000'000);
  nlohmann::json bad = ToJson(a);
  bad["links"]["grid->asset"]["latency"]["count"] = 9;
  EXPECT_THROW(BusStatsFromJson(bad), std::invalid_argument);
  bad = ToJson(a);
  bad["topics"]["t"].erase("rejected");
  try {
    BusStatsFromJson(bad);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rejected"), std::string::npos) << e.what();
  }
}

TEST(BusStats, RealTimeConstantDelayShowsInTheLatencyAndTheInjectedDelay) {
  BusConfig config;
  config.mode = TimeMode::kRealTime;
  LinkModelParams p;
  p.delay_ns = SimTime::FromMilliseconds(50).ns();
  config.links.Set("grid->asset", p);
  InProcessBus bus(config);
  auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  auto other = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "asset->grid");
  const int n = 20;
  std::size_t delivered = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; delivered < static_cast<std::size_t>(n) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3);
       ++k) {
    if (k < n) WriteF(w, 1, 50.0, SimTime::FromMilliseconds(5 * k));
    delivered += dut->Take(kZeroTime).size();
    other->Take(kZeroTime);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(delivered, static_cast<std::size_t>(n));
  const BusStats s = bus.Stats();
  const LinkClassStats& held = s.links.at("grid->asset");
  EXPECT_EQ(held.latency.count(), static_cast<std::uint64_t>(n));
  EXPECT_GE(held.latency.QuantileNs(0.5), 50e6);
  EXPECT_GE(held.latency.min_ns(), 50'000'000);
  EXPECT_DOUBLE_EQ(held.injected_delay.MeanNs(), 50e6);
  EXPECT_EQ(held.injected_delay.max_ns(), 50'000'000);
  EXPECT_EQ(held.transport.count(), static_cast<std::uint64_t>(n));
  EXPECT_LT(held.transport.QuantileNs(0.5), 50e6) << "the hold is not part of the transport latency";
  const LinkClassStats& direct = s.links.at("asset->grid");
  EXPECT_EQ(direct.injected_delay.max_ns(), 0);
  EXPECT_LT(direct.latency.QuantileNs(0.5), 50e6) << "no hold on the other class";
}

}  // namespace
}  // namespace hpp

namespace hpp {
namespace {

// Real time: a gap in a key's sequence numbers is counted as samples the transport never
// delivered; lockstep (reliable, complete delivery) never counts any.
TEST(ReaderValidation, SequenceGapsCountAsMissedInRealTimeOnly) {
  for (const TimeMode mode : {TimeMode::kRealTime, TimeMode::kLockstep}) {
    BusConfig c = LockstepConfig();
    c.mode = mode;
    InProcessBus bus(c);
    auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
    const std::uint64_t seqs[] = {0, 1, 4, 5, 9};  // 2 + 3 missing
    for (int i = 0; i < 5; ++i) {
      msg::GridFrequency m;
      m.id(7);
      m.f_hz(50.0);
      m.stamp_ns(10'000'000LL * static_cast<std::int64_t>(seqs[i]));
      m.seq(seqs[i]);
      dut->PushRaw(&m, WallNowNs());
    }
    EXPECT_EQ(dut->missed_count(), mode == TimeMode::kRealTime ? 5u : 0u);
    EXPECT_EQ(dut->arrived_count(), 5u);
    EXPECT_EQ(bus.Stats().topics.at(kTopicGridFrequency).missed, mode == TimeMode::kRealTime ? 5u : 0u);
  }
}

}  // namespace
}  // namespace hpp

namespace hpp {
namespace {

// Real time: the process of a restarted producer is another writer; the gap between the seq
// numbers of the old process and those of the new one is the producer's outage, not a loss.
// A gap within the new writer's stream counts again.
TEST(ReaderValidation, ARestartedWriterStartsANewSequenceStream) {
  BusConfig c = LockstepConfig();
  c.mode = TimeMode::kRealTime;
  InProcessBus bus(c);
  auto dut = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  const auto push = [&](std::uint64_t seq, std::uint64_t writer) {
    msg::GridFrequency m;
    m.id(7);
    m.f_hz(50.0);
    m.stamp_ns(10'000'000LL * static_cast<std::int64_t>(seq));
    m.seq(seq);
    dut->PushRaw(&m, WallNowNs(), writer);
  };
  push(0, 11);
  push(1, 11);
  push(2, 11);     // the first process dies after seq 2
  push(500, 22);   // its restarted process: seq continues on the tick grid
  push(501, 22);
  EXPECT_EQ(dut->missed_count(), 0u) << "an outage between two writers is no transport loss";
  push(504, 22);   // 502, 503 lost within the new stream
  EXPECT_EQ(dut->missed_count(), 2u);
  EXPECT_EQ(dut->arrived_count(), 6u);
}

}  // namespace
}  // namespace hpp
