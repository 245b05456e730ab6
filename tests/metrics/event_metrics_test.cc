#include "core/metrics/event_metrics.h"
#include "tests/metrics/series_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

namespace hpp {
namespace {

using hpp::test_support::Sample;

TEST(EventMetricsTest, MinimumOfClosedFormDip) {
  // f = 50 - 0.4 (t-1) e^{-(t-1)} for t >= 1: minimum at t = 2 of 50 - 0.4/e.
  const auto f = Sample(0, 10, 0.001, [](double t) {
    return t < 1 ? 50.0 : 50.0 - 0.4 * (t - 1) * std::exp(-(t - 1));
  });
  const Extremum dut = Minimum(f, 0, 10);
  EXPECT_NEAR(dut.value, 50.0 - 0.4 / std::exp(1.0), 1e-9);
  EXPECT_NEAR(dut.t_s, 2.0, 1e-3);
}

TEST(EventMetricsTest, RateOfChangeOfRampIsItsSlope) {
  const auto f = Sample(0, 5, 0.01, [](double t) { return t < 1 ? 50.0 : 50.0 - 0.3 * (t - 1); });
  EXPECT_NEAR(MaxRateOfChange(f, 0.5, 0, 5), -0.3, 1e-9);
  EXPECT_NEAR(MaxRateOfChange(f, 0.5, 0, 0.9), 0.0, 1e-12);  // before the ramp: flat
}

TEST(EventMetricsTest, MovingAverageKeepsRampsAndConstants) {
  const auto ramp = Sample(0, 10, 0.01, [](double t) { return 2.0 * t + 1.0; });
  const Series dut = CentredMovingAverage(ramp, 0.2);
  for (std::size_t i = 20; i + 20 < dut.size(); ++i) EXPECT_NEAR(dut.v[i], ramp.v[i], 1e-9);
}

// Frequency falling at 0.1 Hz/s from t = 10 leaves the 0.1 Hz deadband at t0 = 11; the power
// answers 80 + 10 (1 - e^{-(t - t0)/tau}); 90 % of the (almost final) peak is reached after
// tau ln 10.
TEST(EventMetricsTest, RiseTimeOfFirstOrderResponse) {
  const double tau = 1.0;
  const auto f = Sample(0, 60, 0.01, [](double t) { return t < 10 ? 50.0 : std::max(49.0, 50.0 - 0.1 * (t - 10)); });
  const auto p = Sample(0, 60, 0.01, [&](double t) {
    return t < 11 ? 80.0 : 80.0 + 10.0 * (1.0 - std::exp(-(t - 11) / tau));
  });
  RiseTimeParams params;
  const auto dut = ComputeRiseTime(f, p, 10.0, params);
  ASSERT_TRUE(dut.has_value());
  EXPECT_NEAR(dut->t_leave_deadband_s, 11.0, 0.011);
  EXPECT_NEAR(dut->peak_mw, 10.0, 1e-3);
  EXPECT_NEAR(dut->rise_time_s, tau * std::log(10.0), 0.02);
}

TEST(EventMetricsTest, RiseTimeOverFrequencyIsMirrored) {
  const auto f = Sample(0, 60, 0.01, [](double t) { return t < 10 ? 50.0 : std::min(51.0, 50.0 + 0.1 * (t - 10)); });
  const auto p = Sample(0, 60, 0.01, [](double t) {
    return t < 11 ? 80.0 : 80.0 - 6.0 * (1.0 - std::exp(-(t - 11) / 0.5));
  });
  const auto dut = ComputeRiseTime(f, p, 10.0, RiseTimeParams{});
  ASSERT_TRUE(dut.has_value());
  EXPECT_NEAR(dut->peak_mw, -6.0, 1e-3);
  EXPECT_NEAR(dut->rise_time_s, 0.5 * std::log(10.0), 0.02);
}

TEST(EventMetricsTest, RiseTimeAbsentWhenFrequencyStaysInDeadband) {
  const auto f = Sample(0, 30, 0.01, [](double) { return 49.95; });
  const auto p = Sample(0, 30, 0.01, [](double) { return 80.0; });
  EXPECT_FALSE(ComputeRiseTime(f, p, 10.0, RiseTimeParams{}).has_value());
}

TEST(EventMetricsTest, CounteractionCountsOnlyOpposingCorrections) {
  // One hour of a -1 MW correction against +2 MW of FC command: 1 MWh. Same sign: nothing.
  const auto p_d = Sample(0, 3600, 1.0, [](double) { return 2.0; });
  const auto opposing = Sample(0, 3600, 1.0, [](double) { return -1.0; });
  const auto helping = Sample(0, 3600, 1.0, [](double) { return 1.0; });
  EXPECT_NEAR(CounteractionEnergyMwh(opposing, p_d), 1.0, 1e-12);
  EXPECT_NEAR(CounteractionEnergyMwh(helping, p_d), 0.0, 1e-12);
  const auto p_d_neg = Sample(0, 3600, 1.0, [](double) { return -2.0; });
  EXPECT_NEAR(CounteractionEnergyMwh(helping, p_d_neg), 1.0, 1e-12);
}

TEST(EventMetricsTest, RmseOfConstantOffset) {
  const auto a = Sample(0, 10, 0.1, [](double t) { return std::sin(t); });
  const auto b = Sample(0, 10, 0.1, [](double t) { return std::sin(t) + 0.5; });
  EXPECT_NEAR(Rmse(a, b, 0, 10), 0.5, 1e-12);
}

TEST(EventMetricsTest, RmseAndMaxOfAnAlternatingErrorInAWindow) {
  // Error +0.2 / -0.2 on alternate samples, then 3.0 after t = 5: inside [0, 4.95] the RMSE and the
  // largest difference are both exactly 0.2; over the whole run the largest is 3.0.
  Series a, b;
  for (int k = 0; k <= 100; ++k) {
    a.t_s.push_back(0.1 * k);
    b.t_s.push_back(0.1 * k);
    a.v.push_back(1.0);
    b.v.push_back(k > 50 ? -2.0 : (k % 2 ? 1.2 : 0.8));
  }
  EXPECT_NEAR(Rmse(a, b, 0.0, 4.95), 0.2, 1e-12);
  EXPECT_NEAR(MaxAbsDifference(a, b, 0.0, 4.95), 0.2, 1e-12);
  EXPECT_NEAR(MaxAbsDifference(a, b, 0.0, 10.0), 3.0, 1e-12);
  EXPECT_THROW(MaxAbsDifference(a, b, 20.0, 30.0), std::invalid_argument);
}

TEST(EventMetricsTest, OnCommonTimesKeepsOnlyTheSharedSamples) {
  // a every 0.1 s on [0, 1], b every 0.25 s on [0.5, 2] (times off by 1e-12, within the
  // tolerance): the shared times are 0.5 and 1.0 only.
  const auto a = Sample(0, 1, 0.1, [](double t) { return t; });
  Series b;
  for (double t : {0.5, 0.75, 1.0, 1.25, 2.0}) {
    b.t_s.push_back(t + 1e-12);
    b.v.push_back(10.0 * t);
  }
  const auto [ca, cb] = OnCommonTimes(a, b);
  ASSERT_EQ(ca.size(), 2u);
  ASSERT_EQ(cb.size(), 2u);
  EXPECT_EQ(ca.t_s, cb.t_s);
  EXPECT_NEAR(ca.t_s[0], 0.5, 1e-9);
  EXPECT_NEAR(ca.t_s[1], 1.0, 1e-9);
  EXPECT_NEAR(cb.v[0], 5.0, 1e-12);
  EXPECT_NEAR(cb.v[1], 10.0, 1e-12);
  // |0.5 - 5| and |1 - 10|: RMSE sqrt((4.5² + 9²) / 2).
  EXPECT_NEAR(Rmse(ca, cb, 0, 2), std::sqrt((4.5 * 4.5 + 81.0) / 2.0), 1e-9);
}

TEST(EventMetricsTest, MalformedSeriesAreRefused) {
  Series bad{{0, 1, 2}, {1, 2}};
  EXPECT_THROW(Minimum(bad, 0, 2), std::invalid_argument);
  Series backwards{{0, 2, 1}, {1, 2, 3}};
  EXPECT_THROW(Minimum(backwards, 0, 2), std::invalid_argument);
  Series nan{{0, 1}, {1, std::nan("")}};
  EXPECT_THROW(Minimum(nan, 0, 2), std::invalid_argument);
  const auto a = Sample(0, 1, 0.1, [](double) { return 0.0; });
  const auto b = Sample(0, 1, 0.2, [](double) { return 0.0; });
  EXPECT_THROW(Rmse(a, b, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
