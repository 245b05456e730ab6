#include "core/control/rate_limiter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

TEST(RateLimiterTest, RisingSlopeIsExactlyTheLimitThenHoldsTarget) {
  const RateLimiter dut(RateLimiterParams{2.0, 0.5});  // 2 /s up, 0.5 /s down
  RateLimiterState s;
  const double dt_s = 0.01;
  // Target 1.0 needs 0.5 s = 50 steps at 2 /s.
  for (int k = 1; k <= 49; ++k) {
    const double y = dut.Step(s, 1.0, dt_s);
    EXPECT_NEAR(y, 2.0 * k * dt_s, 1e-12) << "k=" << k;
  }
  EXPECT_NEAR(dut.Step(s, 1.0, dt_s), 1.0, 1e-12);
  for (int k = 0; k < 100; ++k) EXPECT_DOUBLE_EQ(dut.Step(s, 1.0, dt_s), s.y);
  EXPECT_NEAR(s.y, 1.0, 1e-12);
}

TEST(RateLimiterTest, FallingSlopeUsesItsOwnLimit) {
  const RateLimiter dut(RateLimiterParams{2.0, 0.5});
  RateLimiterState s{1.0};
  const double dt_s = 0.1;
  double prev = s.y;
  for (int k = 1; k <= 20; ++k) {  // 1.0 → 0.0 at 0.5 /s takes 2 s = 20 steps
    const double y = dut.Step(s, 0.0, dt_s);
    EXPECT_NEAR(prev - y, 0.05, 1e-12) << "k=" << k;
    prev = y;
  }
  EXPECT_NEAR(s.y, 0.0, 1e-12);
  EXPECT_EQ(dut.Step(s, 0.0, dt_s), 0.0);  // reached exactly, stays
}

TEST(RateLimiterTest, SmallChangeWithinReachLandsExactlyOnInput) {
  const RateLimiter dut(RateLimiterParams{1.0, 1.0});
  RateLimiterState s{0.1};
  EXPECT_EQ(dut.Step(s, 0.3, 1.0), 0.3);
  EXPECT_EQ(dut.Step(s, 0.3, 1.0), 0.3);
}

TEST(RateLimiterTest, InfiniteRatePassesThroughEvenAtZeroDt) {
  const RateLimiter dut(RateLimiterParams{});
  RateLimiterState s;
  EXPECT_EQ(dut.Step(s, 42.0, 0.0), 42.0);
  EXPECT_EQ(dut.Step(s, -5.0, 0.01), -5.0);
  const RateLimiter finite(RateLimiterParams{1.0, 1.0});
  RateLimiterState f;
  EXPECT_EQ(finite.Step(f, 42.0, 0.0), 0.0);  // no time, no movement
}

TEST(RateLimiterTest, NonPositiveRatesThrowNamingParameter) {
  try {
    RateLimiter dut(RateLimiterParams{-1.5, 1.0});
    FAIL() << "expected throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("rise_per_s"));
    EXPECT_THAT(e.what(), HasSubstr("-1.5"));
  }
  try {
    RateLimiter dut(RateLimiterParams{1.0, 0.0});
    FAIL() << "expected throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("fall_per_s"));
  }
}

}  // namespace
}  // namespace hpp
