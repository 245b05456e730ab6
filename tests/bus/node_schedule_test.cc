#include "bus/node_schedule.h"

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

}  // namespace
}  // namespace hpp
