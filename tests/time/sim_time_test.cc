#include "core/time/sim_time.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hpp {
namespace {

TEST(SimTimeTest, NamedConstantsAreExactNanoseconds) {
  EXPECT_EQ(kOneMillisecond.ns(), 1'000'000);
  EXPECT_EQ(kOneSecond.ns(), 1'000'000'000);
  EXPECT_EQ(kDefaultBaseStep.ns(), 10'000'000);
}

TEST(SimTimeTest, AccumulatingStepsIsExact) {
  // 600 s of 10 ms ticks: in double seconds 0.01 summed 60'000 times drifts; here it must not.
  SimTime t;
  for (int k = 0; k < 60'000; ++k) t += kDefaultBaseStep;
  EXPECT_EQ(t, SimTime::FromWholeSeconds(600));
  double drifting_s = 0.0;
  for (int k = 0; k < 60'000; ++k) drifting_s += 0.01;
  EXPECT_NE(drifting_s, 600.0);  // shows why integer time is needed
}

TEST(SimTimeTest, FromSecondsRoundsToNearestNanosecond) {
  EXPECT_EQ(SimTime::FromSeconds(0.1).ns(), 100'000'000);
  EXPECT_EQ(SimTime::FromSeconds(1.0000000004).ns(), 1'000'000'000);
  EXPECT_EQ(SimTime::FromSeconds(1.0000000006).ns(), 1'000'000'001);
  EXPECT_EQ(SimTime::FromSeconds(-0.25).ns(), -250'000'000);
  EXPECT_DOUBLE_EQ(SimTime::FromMilliseconds(150'000).seconds(), 150.0);
}

TEST(SimTimeTest, FromSecondsRejectsNonFiniteAndHugeValues) {
  EXPECT_THROW(SimTime::FromSeconds(std::nan("")), std::invalid_argument);
  EXPECT_THROW(SimTime::FromSeconds(std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(SimTime::FromSeconds(1e11), std::invalid_argument);  // > 292 years
}

TEST(SimTimeTest, DivFloorAndMultiples) {
  const SimTime step = SimTime::FromMilliseconds(20);
  EXPECT_EQ(SimTime::FromMilliseconds(100).DivFloor(step), 5);
  EXPECT_EQ(SimTime::FromMilliseconds(119).DivFloor(step), 5);
  EXPECT_EQ(SimTime::FromMilliseconds(-1).DivFloor(step), -1);
  EXPECT_TRUE(SimTime::FromMilliseconds(100).IsMultipleOf(step));
  EXPECT_FALSE(SimTime::FromMilliseconds(110).IsMultipleOf(step));
  EXPECT_FALSE(step.IsMultipleOf(kZeroTime));
}

TEST(SimTimeTest, ToStringIsExact) {
  EXPECT_EQ(SimTime::FromNanoseconds(12'345'000'001).ToString(), "12.345000001 s");
  EXPECT_EQ(SimTime::FromMilliseconds(-1500).ToString(), "-1.500000000 s");
}

}  // namespace
}  // namespace hpp
