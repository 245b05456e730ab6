#include "core/metrics/nordic_compliance.h"
#include "tests/metrics/series_sampling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

using hpp::test_support::Sample;

// Frequency falling at 0.1 Hz/s from 50 Hz at t = 10 s down to f_min, then flat: it crosses
// 49.7 Hz at t = 13 s.
Series FallingFrequency(double f_min) {
  return Sample(0, 60, 0.01, [f_min](double t) { return std::max(f_min, 50.0 - 0.1 * std::max(0.0, t - 10.0)); });
}

// Trapezoid of height h starting at t_start: rise, hold, fall.
std::function<double(double)> Trapezoid(double t_start, double h, double rise, double hold, double fall) {
  return [=](double t) {
    const double x = t - t_start;
    if (x <= 0) return 0.0;
    if (x < rise) return h * x / rise;
    if (x < rise + hold) return h;
    if (x < rise + hold + fall) return h * (1.0 - (x - rise - hold) / fall);
    return 0.0;
  };
}

constexpr double kReserve = 2.0;

TEST(NordicFfrTest, IdealTrapezoidGivesExactTimes) {
  // Starts 0.2 s after the 49.7 Hz crossing (t = 13), rise 1 s: 90 % at 13.2 + 0.9 = 14.1 s.
  // Support at >= 90 %: 0.1 * rise + hold + 0.1 * fall = 0.1 + 5 + 0.5 = 5.6 s. Fall 5 s = 20 %/s.
  const auto r = Sample(0, 60, 0.01, Trapezoid(13.2, kReserve, 1.0, 5.0, 5.0));
  const FfrCompliance dut = CheckFfr(FallingFrequency(49.65), r, kReserve);
  ASSERT_TRUE(dut.applicable());
  EXPECT_NEAR(dut.t_activation_level_s, 13.0, 1e-9);
  EXPECT_NEAR(dut.f_min_hz, 49.65, 1e-12);
  EXPECT_NEAR(dut.activation_time_s.measured, 1.1, 1e-9);
  EXPECT_DOUBLE_EQ(dut.activation_time_s.limit, 1.3);
  EXPECT_TRUE(dut.activation_time_s.pass);
  EXPECT_NEAR(dut.support_duration_s.measured, 5.6, 1e-9);
  EXPECT_TRUE(dut.support_duration_s.pass);
  EXPECT_NEAR(dut.deactivation_rate_pct_per_s.measured, 20.0, 1e-6);
  EXPECT_TRUE(dut.deactivation_rate_pct_per_s.pass);
  EXPECT_TRUE(dut.pass());
}

TEST(NordicFfrTest, TooSlowRiseFails) {
  // Rise 2 s: 90 % at 13.2 + 1.8 = 15.0 s, 2.0 s after the crossing > 1.3 s.
  const auto r = Sample(0, 60, 0.01, Trapezoid(13.2, kReserve, 2.0, 5.0, 5.0));
  const FfrCompliance dut = CheckFfr(FallingFrequency(49.65), r, kReserve);
  EXPECT_NEAR(dut.activation_time_s.measured, 2.0, 1e-9);
  EXPECT_FALSE(dut.activation_time_s.pass);
  EXPECT_FALSE(dut.pass());
}

TEST(NordicFfrTest, LimitDependsOnLowestFrequency) {
  EXPECT_DOUBLE_EQ(FfrActivationLimitS(49.65), 1.3);
  EXPECT_DOUBLE_EQ(FfrActivationLimitS(49.6), 1.0);
  EXPECT_DOUBLE_EQ(FfrActivationLimitS(49.55), 1.0);
  EXPECT_DOUBLE_EQ(FfrActivationLimitS(49.5), 0.7);
  // The 1.1 s response passes at 49.65 Hz but not when the frequency goes down to 49.45 Hz.
  const auto r = Sample(0, 60, 0.01, Trapezoid(13.2, kReserve, 1.0, 5.0, 5.0));
  const FfrCompliance dut = CheckFfr(FallingFrequency(49.45), r, kReserve);
  EXPECT_DOUBLE_EQ(dut.activation_time_s.limit, 0.7);
  EXPECT_FALSE(dut.activation_time_s.pass);
}

TEST(NordicFfrTest, ShortSupportAndFastFallFail) {
  // Hold 3 s: support 0.1 + 3 + 0.5 = 3.6 s < 5 s. Fall in 2 s: 50 %/s > 20 %/s.
  const auto short_hold = Sample(0, 60, 0.01, Trapezoid(13.2, kReserve, 1.0, 3.0, 5.0));
  const FfrCompliance a = CheckFfr(FallingFrequency(49.65), short_hold, kReserve);
  EXPECT_NEAR(a.support_duration_s.measured, 3.6, 1e-9);
  EXPECT_FALSE(a.support_duration_s.pass);
  const auto fast_fall = Sample(0, 60, 0.01, Trapezoid(13.2, kReserve, 1.0, 5.0, 2.0));
  const FfrCompliance b = CheckFfr(FallingFrequency(49.65), fast_fall, kReserve);
  EXPECT_NEAR(b.deactivation_rate_pct_per_s.measured, 50.0, 1e-6);
  EXPECT_FALSE(b.deactivation_rate_pct_per_s.pass);
  EXPECT_TRUE(b.activation_time_s.pass);
}

TEST(NordicFfrTest, NotApplicableWithoutCrossingOrReserve) {
  const auto r = Sample(0, 60, 0.01, Trapezoid(13.2, kReserve, 1.0, 5.0, 5.0));
  const FfrCompliance no_cross = CheckFfr(FallingFrequency(49.75), r, kReserve);
  EXPECT_FALSE(no_cross.applicable());
  EXPECT_FALSE(no_cross.pass());
  EXPECT_TRUE(std::isnan(no_cross.activation_time_s.measured));
  EXPECT_THAT(no_cross.activation_time_s.note, HasSubstr("never reached"));
  EXPECT_FALSE(CheckFfr(FallingFrequency(49.65), r, 0.0).applicable());
}

TEST(NordicFfrTest, NeverFullyActivatedFails) {
  const auto r = Sample(0, 60, 0.01, Trapezoid(13.2, 0.5 * kReserve, 1.0, 5.0, 5.0));
  const FfrCompliance dut = CheckFfr(FallingFrequency(49.65), r, kReserve);
  ASSERT_TRUE(dut.applicable());
  EXPECT_TRUE(std::isinf(dut.activation_time_s.measured));
  EXPECT_FALSE(dut.pass());
}

TEST(NordicFfrTest, BadParamsThrowWithName) {
  FfrCheckParams p;
  p.full_fraction = 1.5;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("full_fraction"));
    EXPECT_THAT(e.what(), HasSubstr("1.5"));
  }
  p = {};
  p.rate_window_s = 0.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

// Frequency ramp 50 -> 49.6 Hz at 1 Hz/s from t = 10 s: leaves the 0.1 Hz deadband at 10.1 s.
Series FcrFrequency(double f_min) {
  return Sample(0, 120, 0.01, [f_min](double t) { return std::max(f_min, 50.0 - 1.0 * std::max(0.0, t - 10.0)); });
}

Series FirstOrder(double t0, double target, double tau) {
  return Sample(0, 120, 0.01, [=](double t) { return t <= t0 ? 0.0 : target * (1.0 - std::exp(-(t - t0) / tau)); });
}

TEST(NordicFcrTest, ExpectedActivationFollowsDroop) {
  const FcrCheckParams p;
  // (50 - 49.6 - 0.1) / (50 - 49.5 - 0.1) = 0.75 of the reserve.
  EXPECT_NEAR(FcrExpectedMw(49.6, 4.0, p), 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(FcrExpectedMw(49.95, 4.0, p), 0.0);
  EXPECT_DOUBLE_EQ(FcrExpectedMw(49.3, 4.0, p), 4.0);
}

TEST(NordicFcrTest, FirstOrderResponseTimesInClosedForm) {
  // r = E (1 - exp(-(t - t0)/tau)): 50 % at tau ln 2, 95 % at tau ln 20.
  const double tau = 2.0, reserve = 4.0, e = 3.0;
  const FcrCompliance dut = CheckFcrD(FcrFrequency(49.6), FirstOrder(10.1, e, tau), reserve);
  ASSERT_TRUE(dut.applicable());
  EXPECT_NEAR(dut.t_leave_deadband_s, 10.1, 1e-9);
  EXPECT_NEAR(dut.f_reached_hz, 49.6, 1e-12);
  EXPECT_NEAR(dut.expected_mw, e, 1e-9);
  EXPECT_NEAR(dut.t50_s.measured, tau * std::log(2.0), 1e-4);
  EXPECT_NEAR(dut.t100_s.measured, tau * std::log(20.0), 1e-4);
  EXPECT_TRUE(dut.pass());
}

TEST(NordicFcrTest, SlowResponsesFail) {
  // tau = 8 s: 50 % at 5.55 s (> 5 s), 95 % at 23.97 s (< 30 s).
  const FcrCompliance slow = CheckFcrD(FcrFrequency(49.6), FirstOrder(10.1, 3.0, 8.0), 4.0);
  EXPECT_NEAR(slow.t50_s.measured, 8.0 * std::log(2.0), 1e-4);
  EXPECT_FALSE(slow.t50_s.pass);
  EXPECT_TRUE(slow.t100_s.pass);
  // tau = 12 s: 95 % at 35.9 s (> 30 s).
  const FcrCompliance slower = CheckFcrD(FcrFrequency(49.6), FirstOrder(10.1, 3.0, 12.0), 4.0);
  EXPECT_NEAR(slower.t100_s.measured, 12.0 * std::log(20.0), 1e-4);
  EXPECT_FALSE(slower.t100_s.pass);
  // A response stuck at 40 % never reaches 50 %.
  const FcrCompliance stuck = CheckFcrD(FcrFrequency(49.6), FirstOrder(10.1, 1.2, 1.0), 4.0);
  EXPECT_TRUE(std::isinf(stuck.t50_s.measured));
  EXPECT_FALSE(stuck.pass());
}

TEST(NordicFcrTest, NotApplicableInsideDeadband) {
  const FcrCompliance dut = CheckFcrD(FcrFrequency(49.95), FirstOrder(10.1, 3.0, 2.0), 4.0);
  EXPECT_FALSE(dut.applicable());
  EXPECT_TRUE(std::isnan(dut.t50_s.measured));
  EXPECT_THAT(dut.t50_s.note, HasSubstr("deadband"));
}

TEST(NordicFcrTest, BadParamsThrowWithName) {
  FcrCheckParams p;
  p.f_full_activation_hz = 49.95;
  EXPECT_THAT([&] { p.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("f_full_activation_hz")));
}

// FRR ramp from 0 at t_r towards s with a rate s / ramp_s.
Series FrrRamp(double t_r, double s, double ramp_s) {
  return Sample(0, 800, 0.1, [=](double t) { return std::clamp((t - t_r) / ramp_s, 0.0, 1.0) * s; });
}

TEST(NordicAfrrTest, RampReachesSetPointWithinTolerance) {
  // 1 % band around 4 MW is entered at 99 % of the ramp: 0.99 * 300 = 297 s.
  const auto dut = CheckAfrr(FrrRamp(100, 4.0, 300.0), {{100.0, 4.0}});
  ASSERT_EQ(dut.size(), 1u);
  EXPECT_NEAR(dut[0].full_activation_s.measured, 297.0, 1e-6);
  EXPECT_TRUE(dut[0].full_activation_s.pass);
  const auto slow = CheckAfrr(FrrRamp(100, 4.0, 400.0), {{100.0, 4.0}});
  EXPECT_NEAR(slow[0].full_activation_s.measured, 396.0, 1e-6);
  EXPECT_FALSE(slow[0].full_activation_s.pass);
}

TEST(NordicAfrrTest, NotApplicableWhenDataEndsOrRequestSuperseded) {
  const auto late = CheckAfrr(FrrRamp(700, 4.0, 300.0), {{700.0, 4.0}});
  EXPECT_FALSE(late[0].full_activation_s.applicable);
  const auto two = CheckAfrr(FrrRamp(100, 4.0, 300.0), {{100.0, 4.0}, {150.0, 4.0}});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_FALSE(two[0].full_activation_s.applicable);
  EXPECT_TRUE(two[1].full_activation_s.applicable);
  // p(150) = 2/3 MW, band 1 % of the remaining 10/3 MW: entered at 4 - 1/30 MW, t = 397.5 s.
  EXPECT_NEAR(two[1].full_activation_s.measured, 247.5, 1e-6);
  const auto never = CheckAfrr(FrrRamp(100, 2.0, 300.0), {{100.0, 4.0}});
  EXPECT_TRUE(std::isinf(never[0].full_activation_s.measured));
  EXPECT_FALSE(never[0].full_activation_s.pass);
}

TEST(NordicAfrrTest, BadParamsThrowWithName) {
  FrrCheckParams p;
  p.limit_s = -1;
  EXPECT_THAT([&] { p.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("limit_s")));
}

}  // namespace
}  // namespace hpp
