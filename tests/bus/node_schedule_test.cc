#include "bus/node_schedule.h"

#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

TEST(NodeSchedule, TicksAreOffsetPlusMultiplesOfThePeriod) {
  const NodeSchedule dut{SimTime::FromMilliseconds(100), SimTime::FromMilliseconds(20)};
  EXPECT_FALSE(dut.IsTick(kZeroTime));
  EXPECT_TRUE(dut.IsTick(SimTime::FromMilliseconds(20)));
  EXPECT_TRUE(dut.IsTick(SimTime::FromMilliseconds(320)));
  EXPECT_FALSE(dut.IsTick(SimTime::FromMilliseconds(330)));
  EXPECT_EQ(dut.NextTickAtOrAfter(kZeroTime), SimTime::FromMilliseconds(20));
  EXPECT_EQ(dut.NextTickAtOrAfter(SimTime::FromMilliseconds(20)), SimTime::FromMilliseconds(20));
  EXPECT_EQ(dut.NextTickAtOrAfter(SimTime::FromNanoseconds(20'000'001)), SimTime::FromMilliseconds(120));
  EXPECT_FALSE(dut.LastTickAtOrBefore(SimTime::FromMilliseconds(19)).has_value());
  EXPECT_EQ(*dut.LastTickAtOrBefore(SimTime::FromMilliseconds(219)), SimTime::FromMilliseconds(120));
  EXPECT_EQ(*dut.LastTickAtOrBefore(SimTime::FromMilliseconds(220)), SimTime::FromMilliseconds(220));
}

TEST(NodeSchedule, PeriodAndOffsetMustBeMultiplesOfTheBaseStep) {
  const SimTime step = SimTime::FromMilliseconds(10);
  EXPECT_NO_THROW((NodeSchedule{SimTime::FromMilliseconds(20), SimTime::FromMilliseconds(10)}.Validate(step)));
  try {
    NodeSchedule{SimTime::FromMilliseconds(25), kZeroTime}.Validate(step);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("period"));
    EXPECT_THAT(e.what(), HasSubstr("0.025"));
  }
  try {
    NodeSchedule{SimTime::FromMilliseconds(20), SimTime::FromMilliseconds(5)}.Validate(step);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("offset"));
  }
  EXPECT_THROW((NodeSchedule{kZeroTime, kZeroTime}.Validate(step)), std::invalid_argument);
}

// NewestSeenTicks against brute force: at every consumer tick T the newest visible sample is the
// one of the last producer tick <= T - base_step - d; the schedule must hold exactly those ticks.
TEST(NodeSchedule, NewestSeenTicksAreExactlyTheSamplesAConsumerUsesAsNewest) {
  const SimTime base = SimTime::FromMilliseconds(10);
  const NodeSchedule producer{SimTime::FromMilliseconds(20), kZeroTime};
  for (const NodeSchedule& consumer : {NodeSchedule{SimTime::FromMilliseconds(100), kZeroTime},
                                      NodeSchedule{SimTime::FromMilliseconds(100), SimTime::FromMilliseconds(30)},
                                      NodeSchedule{SimTime::FromMilliseconds(20), kZeroTime}}) {
    for (const std::int64_t d_ms : {0, 10, 40, 250, 1000, 1230}) {
      const SimTime d = SimTime::FromMilliseconds(d_ms);
      const auto dut = NewestSeenTicks(producer, consumer, base, d);
      ASSERT_TRUE(dut.has_value());
      // Producer ticks whose visibility window [t + base + d, t + base + d + period) ends by 5 s.
      const SimTime horizon = SimTime::FromWholeSeconds(5);
      auto inside = [&](SimTime t) { return t + base + d + producer.period <= horizon; };
      std::set<std::int64_t> used;
      for (SimTime t = consumer.offset; t < horizon; t += consumer.period) {
        const auto newest = producer.LastTickAtOrBefore(t - base - d);
        if (newest && inside(*newest)) used.insert(newest->ns());
      }
      std::set<std::int64_t> sent;
      for (SimTime t = kZeroTime; inside(t); t += producer.period) {
        if (dut->IsTick(t)) sent.insert(t.ns());
      }
      EXPECT_EQ(sent, used) << "consumer period " << consumer.period.ToString() << " offset "
                            << consumer.offset.ToString() << ", delay " << d_ms << " ms";
      EXPECT_NO_THROW(dut->Validate(base));
    }
  }
  // Periods that do not nest: no schedule (send every tick).
  EXPECT_FALSE(NewestSeenTicks(producer, NodeSchedule{SimTime::FromMilliseconds(30), kZeroTime}, base, kZeroTime));
  // The reference case: a plant at 100 ms uses the asset's samples of 80, 180, 280 ms, ...
  const auto ref = NewestSeenTicks(producer, NodeSchedule{SimTime::FromMilliseconds(100), kZeroTime}, base, kZeroTime);
  EXPECT_EQ(ref->period, SimTime::FromMilliseconds(100));
  EXPECT_EQ(ref->offset, SimTime::FromMilliseconds(80));
}

}  // namespace
}  // namespace hpp
