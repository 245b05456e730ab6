#pragma once
// Lockstep semantics suite, run over every bus implementation (TEST_P). Included by
// tests/bus/in_process_bus_test.cc (InProcessBus) and tests/dds/dds_bus_suite_test.cc (DdsBus).
// Each test builds a producer node and a consumer node on one bus and runs them tick by tick
// with InProcessScheduler; the consumer's gate blocks until the data has arrived, so the DDS
// transport is covered by the same assertions.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "core/link/counter_random.h"
#include "bus/lockstep_runner.h"
#include "bus/periodic_loop.h"
#include "idl/hpp_msgs.h"

namespace hpp::testing {

using BusFactory = std::function<std::unique_ptr<Bus>(BusConfig)>;

struct BusFlavour {
  std::string name;
  BusFactory make;
};

inline void PrintTo(const BusFlavour& f, std::ostream* os) { *os << f.name; }

inline std::string FlavourName(const ::testing::TestParamInfo<BusFlavour>& info) { return info.param.name; }

// Writes one MeterSample per key per tick (p_mw = tick index).
class ProducerNode final : public LockstepNode {
 public:
  ProducerNode(Bus& bus, std::vector<std::uint32_t> keys, NodeSchedule schedule)
      : writer_(bus.CreateWriter<msg::MeterSample>(kTopicMeterSample)), keys_(std::move(keys)), schedule_(schedule) {}
  std::string name() const override { return "producer"; }
  NodeSchedule schedule() const override { return schedule_; }
  void Tick(SimTime t) override {
    for (auto key : keys_) {
      msg::MeterSample m;
      m.id(key);
      m.p_mw(static_cast<double>(t.DivFloor(schedule_.period)));
      m.f_hz(50.0);  // a plausible frequency: readers reject implausible samples
      writer_.Write(m, t);
    }
  }

 private:
  Writer<msg::MeterSample> writer_;
  std::vector<std::uint32_t> keys_;
  NodeSchedule schedule_;
};

struct Seen {
  std::int64_t tick_ns;
  std::uint32_t key;
  std::int64_t stamp_ns;
  std::uint64_t seq;
  bool operator==(const Seen&) const = default;
};

// Takes the samples visible at each of its ticks and records them.
class ConsumerNode final : public LockstepNode {
 public:
  ConsumerNode(Bus& bus, NodeSchedule schedule, std::chrono::milliseconds grace = std::chrono::milliseconds(5000))
      : reader_(bus.CreateReader<msg::MeterSample>(kTopicMeterSample, "meter->plant")),
        gate_(bus.signal(), grace),
        schedule_(schedule) {
    gate_.Watch(*reader_);
  }
  std::string name() const override { return "consumer"; }
  NodeSchedule schedule() const override { return schedule_; }
  void Tick(SimTime t) override {
    for (const auto& item : reader_->Take(t)) {
      seen.push_back({t.ns(), item.sample.id(), item.sample.stamp_ns(), item.sample.seq()});
    }
  }
  void Expect(std::uint32_t key, NodeSchedule s) { reader_->ExpectProducer(key, s); }
  LockstepGate& gate() { return gate_; }
  Reader<msg::MeterSample>& reader() { return *reader_; }

  std::vector<Seen> seen;

 private:
  std::shared_ptr<Reader<msg::MeterSample>> reader_;
  LockstepGate gate_;
  NodeSchedule schedule_;
};

class BusSuite : public ::testing::TestWithParam<BusFlavour> {
 protected:
  static constexpr SimTime kStep = SimTime::FromMilliseconds(10);

  // Runs producer(keys, ps) -> consumer(cs) until `end` with the given link models.
  std::vector<Seen> Run(const LinkTable& links, std::vector<std::uint32_t> keys, NodeSchedule ps,
                        NodeSchedule cs, SimTime end, bool consumer_first = false, std::uint64_t seed = 42) {
    BusConfig config;
    config.base_step = kStep;
    config.seed = seed;
    config.links = links;
    auto bus = GetParam().make(config);
    ProducerNode producer(*bus, keys, ps);
    ConsumerNode consumer(*bus, cs);
    for (auto k : keys) consumer.Expect(k, ps);
    EXPECT_TRUE(bus->WaitForMatched(std::chrono::milliseconds(5000)));
    InProcessScheduler sched(kStep);
    if (consumer_first) sched.Add(consumer, &consumer.gate());
    sched.Add(producer);
    if (!consumer_first) sched.Add(consumer, &consumer.gate());
    sched.Run(end);
    last_dropped_ = consumer.reader().dropped_count();
    return consumer.seen;
  }

  static NodeSchedule Every(std::int64_t ms, std::int64_t offset_ms = 0) {
    return NodeSchedule{SimTime::FromMilliseconds(ms), SimTime::FromMilliseconds(offset_ms)};
  }
  static LinkTable ClassModel(const LinkModelParams& p) {
    LinkTable t;
    t.Set("meter->plant", p);
    return t;
  }
  std::uint64_t last_dropped_ = 0;
};

TEST_P(BusSuite, ZeroDelayIsSeenAtTheNextTick) {
  const auto seen = Run(LinkTable{}, {3}, Every(10), Every(10), SimTime::FromMilliseconds(200));
  ASSERT_EQ(seen.size(), 19u);  // the sample of the last tick (190 ms) would be seen at 200 ms
  for (const auto& s : seen) {
    EXPECT_EQ(s.tick_ns, s.stamp_ns + kStep.ns());
    EXPECT_EQ(s.key, 3u);
    EXPECT_EQ(static_cast<std::int64_t>(s.seq), s.stamp_ns / kStep.ns());
  }
}

TEST_P(BusSuite, ConstantDelayIsSeenAtKPlusOnePlusDOverStep) {
  LinkModelParams p;
  p.delay_ns = SimTime::FromMilliseconds(30).ns();
  const auto seen = Run(ClassModel(p), {1}, Every(10), Every(10), SimTime::FromMilliseconds(300));
  ASSERT_EQ(seen.size(), 26u);  // stamps 0..250 ms are seen by 290 ms
  for (const auto& s : seen) EXPECT_EQ(s.tick_ns, s.stamp_ns + 4 * kStep.ns());
}

TEST_P(BusSuite, DelayOffTheGridIsSeenAtTheNextReceiverTick) {
  LinkModelParams p;
  p.delay_ns = SimTime::FromMilliseconds(25).ns();
  // producer every 20 ms, consumer every 50 ms offset 10 ms
  const auto seen = Run(ClassModel(p), {1}, Every(20), Every(50, 10), SimTime::FromMilliseconds(500));
  ASSERT_FALSE(seen.empty());
  for (const auto& s : seen) {
    const std::int64_t visible = s.stamp_ns + kStep.ns() + p.delay_ns;
    const std::int64_t expected = Every(50, 10).NextTickAtOrAfter(SimTime::FromNanoseconds(visible)).ns();
    EXPECT_EQ(s.tick_ns, expected) << "stamp " << s.stamp_ns;
  }
  // every sample whose visible time is before the last consumer tick (460 ms) was seen
  std::size_t due = 0;
  for (std::int64_t stamp = 0; stamp < 500'000'000; stamp += 20'000'000) {
    if (stamp + kStep.ns() + p.delay_ns <= 460'000'000) ++due;
  }
  EXPECT_EQ(seen.size(), due);
}

TEST_P(BusSuite, UniformDelayFollowsTheSeededSequenceAndReordersWithoutKeepOrder) {
  LinkModelParams p;
  p.delay_kind = DelayKind::kUniform;
  p.min_delay_ns = 0;
  p.max_delay_ns = SimTime::FromMilliseconds(100).ns();
  p.keep_order = false;
  const std::uint64_t seed = 7;
  const auto seen = Run(ClassModel(p), {5}, Every(10), Every(10), SimTime::FromMilliseconds(1000), false, seed);
  const std::uint64_t link = HashLinkName("meter->plant:5") | 1u;
  std::size_t reordered = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const auto& s = seen[i];
    const double u = DrawUniform01(seed, link, s.seq, DrawStream::kDelay);
    const auto d = static_cast<std::int64_t>(std::floor(u * static_cast<double>(p.max_delay_ns)));
    const std::int64_t expected = Every(10).NextTickAtOrAfter(SimTime::FromNanoseconds(s.stamp_ns + kStep.ns() + d)).ns();
    EXPECT_EQ(s.tick_ns, expected) << "seq " << s.seq;
    if (i > 0 && s.seq < seen[i - 1].seq) ++reordered;
  }
  EXPECT_GT(seen.size(), 80u);
  EXPECT_GT(reordered, 0u) << "a 0..100 ms uniform delay over a 10 ms period must overtake";
}

TEST_P(BusSuite, UniformDelayWithKeepOrderNeverReorders) {
  LinkModelParams p;
  p.delay_kind = DelayKind::kUniform;
  p.min_delay_ns = 0;
  p.max_delay_ns = SimTime::FromMilliseconds(100).ns();
  p.keep_order = true;
  const std::uint64_t seed = 7;
  const auto seen = Run(ClassModel(p), {5}, Every(10), Every(10), SimTime::FromMilliseconds(1000), false, seed);
  const std::uint64_t link = HashLinkName("meter->plant:5") | 1u;
  ASSERT_GT(seen.size(), 80u);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].seq, i) << "kept order means every sample, in sequence";
    const double u = DrawUniform01(seed, link, seen[i].seq, DrawStream::kDelay);
    const auto d = static_cast<std::int64_t>(std::floor(u * static_cast<double>(p.max_delay_ns)));
    EXPECT_GE(seen[i].tick_ns, seen[i].stamp_ns + kStep.ns() + d);
  }
}

TEST_P(BusSuite, LossDropsTheSeededFraction) {
  LinkModelParams p;
  p.loss_probability = 0.3;
  const std::uint64_t seed = 11;
  const int n = 400;
  const auto seen = Run(ClassModel(p), {2}, Every(10), Every(10), SimTime::FromMilliseconds(10 * (n + 1)), false, seed);
  const std::uint64_t link = HashLinkName("meter->plant:2") | 1u;
  std::vector<std::uint64_t> expected;
  for (std::uint64_t s = 0; s < static_cast<std::uint64_t>(n); ++s) {
    if (DrawUniform01(seed, link, s, DrawStream::kLoss) >= p.loss_probability) expected.push_back(s);
  }
  std::vector<std::uint64_t> got;
  for (const auto& s : seen) got.push_back(s.seq);
  EXPECT_EQ(got, expected);
  const double lost = static_cast<double>(n) - static_cast<double>(got.size());
  const double sigma = std::sqrt(n * 0.3 * 0.7);
  EXPECT_NEAR(lost, n * 0.3, 4 * sigma);
}

TEST_P(BusSuite, OutageDropsExactlyTheWindow) {
  LinkModelParams p;
  p.outages.push_back({SimTime::FromMilliseconds(100).ns(), SimTime::FromMilliseconds(200).ns()});
  const auto seen = Run(ClassModel(p), {4}, Every(10), Every(10), SimTime::FromMilliseconds(400));
  std::vector<std::int64_t> stamps;
  for (const auto& s : seen) stamps.push_back(s.stamp_ns / 1'000'000);
  std::vector<std::int64_t> expected;
  for (std::int64_t ms = 0; ms < 390; ms += 10) {
    if (ms < 100 || ms >= 200) expected.push_back(ms);
  }
  EXPECT_EQ(stamps, expected);
  EXPECT_EQ(last_dropped_, 10u);
}

TEST_P(BusSuite, DelayStepAtAScheduledTimeAndPerLinkOverride) {
  LinkTable links;
  LinkModelParams slow;
  slow.delay_ns = SimTime::FromMilliseconds(50).ns();
  LinkModelParams slower;
  slower.delay_ns = SimTime::FromMilliseconds(80).ns();
  links.Set("meter->plant", slow, SimTime::FromMilliseconds(100));  // class: 0 before 100 ms
  links.Set("meter->plant:8", slower);                               // key 8 always 80 ms
  const auto seen = Run(links, {7, 8}, Every(10), Every(10), SimTime::FromMilliseconds(300));
  ASSERT_FALSE(seen.empty());
  for (const auto& s : seen) {
    std::int64_t d = 0;
    if (s.key == 8) d = slower.delay_ns;
    else if (s.stamp_ns >= 100'000'000) d = slow.delay_ns;
    EXPECT_EQ(s.tick_ns, s.stamp_ns + kStep.ns() + d) << "key " << s.key << " stamp " << s.stamp_ns;
  }
}

TEST_P(BusSuite, ManyKeysOnOneTopicAllArrive) {
  std::vector<std::uint32_t> keys;
  for (std::uint32_t k = 100; k < 130; ++k) keys.push_back(k);  // > 10 instances (DDS default trap)
  const auto seen = Run(LinkTable{}, keys, Every(20), Every(20), SimTime::FromMilliseconds(200));
  EXPECT_EQ(seen.size(), keys.size() * 9);
  std::map<std::uint32_t, int> per_key;
  for (const auto& s : seen) ++per_key[s.key];
  EXPECT_EQ(per_key.size(), keys.size());
  for (const auto& [k, n] : per_key) EXPECT_EQ(n, 9) << "key " << k;
}

TEST_P(BusSuite, AKeyFilterDeliversOnlyTheChosenKeys) {
  BusConfig config;
  config.base_step = kStep;
  auto bus = GetParam().make(config);
  ProducerNode producer(*bus, {1, 2, 3, 4}, Every(10));
  EndpointOptions only;
  only.keys = {4, 2};
  auto reader = bus->CreateReader<msg::MeterSample>(kTopicMeterSample, "meter->plant", only);
  reader->ExpectProducer(2, Every(10));
  reader->ExpectProducer(4, Every(10));
  LockstepGate gate(bus->signal(), std::chrono::milliseconds(5000));
  gate.Watch(*reader);
  ASSERT_TRUE(bus->WaitForMatched(std::chrono::milliseconds(5000)));
  std::map<std::uint32_t, int> per_key;
  for (int k = 0; k < 10; ++k) {
    const SimTime t = kStep * k;
    producer.Tick(t);
    ASSERT_FALSE(gate.WaitForInputs(t).has_value());
    for (const auto& i : reader->Take(t)) ++per_key[i.sample.id()];
  }
  EXPECT_EQ(per_key, (std::map<std::uint32_t, int>{{2, 9}, {4, 9}}));
  EXPECT_EQ(reader->arrived_count(), 18u + reader->pending_count());
}

TEST_P(BusSuite, NodeOrderWithinATickDoesNotMatter) {
  LinkModelParams p;
  p.delay_kind = DelayKind::kUniform;
  p.max_delay_ns = SimTime::FromMilliseconds(40).ns();
  const auto a = Run(ClassModel(p), {1, 2}, Every(10), Every(20), SimTime::FromMilliseconds(500), false);
  const auto b = Run(ClassModel(p), {1, 2}, Every(10), Every(20), SimTime::FromMilliseconds(500), true);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST_P(BusSuite, DeadProducerEndsTheWaitAfterTheGraceWithTheMissingInputNamed) {
  BusConfig config;
  config.base_step = kStep;
  auto bus = GetParam().make(config);
  ConsumerNode consumer(*bus, Every(10), std::chrono::milliseconds(300));
  consumer.Expect(9, Every(10));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(consumer.gate().WaitForInputs(kZeroTime).has_value()) << "nothing is due at t = 0";
  const auto missing = consumer.gate().WaitForInputs(SimTime::FromMilliseconds(10));
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(missing.has_value());
  EXPECT_EQ(missing->key, 9u);
  EXPECT_EQ(missing->stamp_ns, 0);
  EXPECT_THAT(missing->ToString(), ::testing::HasSubstr(kTopicMeterSample));
  EXPECT_GE(waited_s, 0.3);  // the whole grace was waited
  EXPECT_LT(waited_s, 30.0);  // hang guard only: without the grace the wait would never end
}

TEST_P(BusSuite, RealTimeInjectedDelayShowsInTheOneWayLatency) {
  BusConfig config;
  config.base_step = kStep;
  config.mode = TimeMode::kRealTime;
  LinkModelParams p;
  p.delay_ns = SimTime::FromMilliseconds(50).ns();
  config.links.Set("grid->asset", p);
  auto bus = GetParam().make(config);
  auto writer = bus->CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto reader = bus->CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  ASSERT_TRUE(bus->WaitForMatched(std::chrono::milliseconds(5000)));
  std::vector<double> latency_ms;
  PeriodicLoop loop({SimTime::FromMilliseconds(10), 1.0});
  const auto stats = loop.Run(SimTime::FromMilliseconds(400), [&](SimTime t) {
    for (const auto& item : reader->Take(t)) {
      EXPECT_LE(item.sample.wall_send_ns(), item.wall_arrival_ns);
      EXPECT_LE(item.wall_arrival_ns, item.wall_recv_ns);
      latency_ms.push_back(static_cast<double>(item.wall_recv_ns - item.sample.wall_send_ns()) * 1e-6);
    }
    if (t < SimTime::FromMilliseconds(300)) {
      msg::GridFrequency m;
      m.id(1);
      m.f_hz(50.0);
      writer.Write(m, t);
    }
    return true;
  });
  ASSERT_GE(latency_ms.size(), 25u) << "30 samples sent, the last held 50 ms of the 100 ms tail";
  std::sort(latency_ms.begin(), latency_ms.end());
  EXPECT_GE(latency_ms.front(), 50.0);
  std::printf("%s real-time: %zu samples, one-way latency with 50 ms hold: min %.3f p50 %.3f max %.3f ms; loop overruns %lld\n",
              GetParam().name.c_str(), latency_ms.size(), latency_ms.front(), latency_ms[latency_ms.size() / 2],
              latency_ms.back(), static_cast<long long>(stats.overruns));
}

}  // namespace hpp::testing
