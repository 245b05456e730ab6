// The lockstep suite over the in-process bus, plus in-process-only checks.
#include "bus/in_process_bus.h"

#include "tests/bus/bus_suite.h"

namespace hpp::testing {
namespace {

INSTANTIATE_TEST_SUITE_P(InProcess, BusSuite,
                         ::testing::Values(BusFlavour{"InProcess", [](BusConfig c) -> std::unique_ptr<Bus> {
                           return std::make_unique<InProcessBus>(std::move(c));
                         }}),
                         FlavourName);

TEST(InProcessBus, TopicWithTwoTypesThrows) {
  InProcessBus dut(BusConfig{});
  auto w = dut.CreateWriter<msg::MeterSample>("x");
  EXPECT_THROW(dut.CreateReader<msg::GridFrequency>("x", "grid->asset"), std::invalid_argument);
}

TEST(InProcessBus, WriterFillsStampSeqPerKeyAndWallTime) {
  InProcessBus dut(BusConfig{});
  auto w = dut.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto r = dut.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset");
  const std::int64_t before = WallNowNs();
  for (int i = 0; i < 3; ++i) {
    for (std::uint32_t key : {1u, 2u}) {
      msg::GridFrequency m;
      m.id(key);
      m.f_hz(50.0 - i);
      w.Write(m, SimTime::FromMilliseconds(10 * i));
    }
  }
  const auto& got = r->Take(SimTime::FromMilliseconds(100));
  ASSERT_EQ(got.size(), 6u);
  for (const auto& item : got) {
    EXPECT_EQ(static_cast<std::int64_t>(item.sample.seq()) * 10'000'000, item.sample.stamp_ns());
    EXPECT_GE(item.sample.wall_send_ns(), before);
    EXPECT_GE(item.wall_recv_ns, item.sample.wall_send_ns());
  }
  // ordered by (visible, key, seq)
  EXPECT_EQ(got[0].sample.id(), 1u);
  EXPECT_EQ(got[1].sample.id(), 2u);
  EXPECT_DOUBLE_EQ(got[5].sample.f_hz(), 48.0);
}

TEST(BusConfig, BadValuesThrowNamingTheField) {
  BusConfig c;
  c.speed_factor = 0.0;
  try {
    c.Validate();
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("speed_factor"));
  }
  c.speed_factor = 1.0;
  c.base_step = kZeroTime;
  EXPECT_THROW(InProcessBus{c}, std::invalid_argument);
}

}  // namespace
}  // namespace hpp::testing
