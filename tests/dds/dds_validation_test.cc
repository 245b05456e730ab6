// Input checks over DDS: a test publisher in another participant sends NaN / Inf / out-of-range
// samples; the receiving reader rejects and counts them and delivers only the valid ones.
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <thread>

#include "dds/dds_bus.h"
#include "tests/dds/bus_pair.h"

namespace hpp::testing {
namespace {

using namespace std::chrono_literals;

TEST(DdsValidation, BadSamplesFromAnotherParticipantAreRejectedAndCounted) {
  BusPair pair(214, "validation", "bad_publisher", "checked_reader");  // own domain of this test
  DdsBus& writer_bus = pair.writer_bus;
  DdsBus& reader_bus = pair.reader_bus;
  EndpointOptions one;
  one.min_matched = 1;
  auto w = writer_bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency, one);
  auto dut = reader_bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset", one);
  NodeSchedule every_step;
  every_step.period = kDefaultBaseStep;
  dut->ExpectProducer(1, every_step);
  ASSERT_TRUE(writer_bus.WaitForMatched(5s));
  ASSERT_TRUE(reader_bus.WaitForMatched(5s));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double values[] = {50.0, nan, inf, 75.0, 49.95, -inf};
  for (int i = 0; i < 6; ++i) {
    msg::GridFrequency m;
    m.id(1);
    m.f_hz(values[i]);
    w.Write(m, kDefaultBaseStep * i);
  }
  ASSERT_TRUE(writer_bus.WaitForAcknowledgments(5s));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (dut->arrived_count() < 6 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(2ms);
  ASSERT_EQ(dut->arrived_count(), 6u);
  EXPECT_EQ(dut->rejected_count(RejectReason::kNonFinite), 3u);
  EXPECT_EQ(dut->rejected_count(RejectReason::kOutOfRange), 1u);
  EXPECT_FALSE(dut->FirstMissing(kDefaultBaseStep * 6).has_value())
      << "the rejected last sample still proves the producer's progress";
  std::vector<double> got;
  for (const auto& item : dut->Take(SimTime::FromWholeSeconds(1))) got.push_back(item.sample.f_hz());
  EXPECT_EQ(got, (std::vector<double>{50.0, 49.95}));
  const BusStats stats = reader_bus.Stats();
  EXPECT_EQ(stats.topics.at(kTopicGridFrequency).rejected, 4u);
  EXPECT_EQ(stats.links.at("grid->asset").latency.count(), 2u);
}

}  // namespace
}  // namespace hpp::testing
