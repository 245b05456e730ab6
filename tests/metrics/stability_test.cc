#include "core/metrics/stability.h"
#include "tests/metrics/series_sampling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

using hpp::test_support::Sample;

constexpr double kPeriod = 5.0;  // two periods per 10 s moving average: the trend of a sinusoid is ~0
constexpr double kEvent = 100.0;

double Wave(double t) { return std::sin(2.0 * std::numbers::pi * t / kPeriod); }

StabilityParams Params() {
  StabilityParams p;
  p.amplitude_floor = 0.05;
  return p;
}

TEST(StabilityTest, SustainedSinusoidOnARampIsOscillating) {
  // 0.5 MW oscillation on a 0.01 MW/s ramp (the moving average removes the ramp exactly).
  const auto s = Sample(0, 600, 0.01, [](double t) { return 40.0 + 0.01 * t + 0.5 * Wave(t); });
  const StabilityResult dut = AssessStability(s, kEvent, Params());
  EXPECT_EQ(dut.verdict, StabilityVerdict::kOscillating);
  // Analysed span [125, 595]: 23 windows of 20 s.
  EXPECT_NEAR(dut.t_from_s, 125.0, 1e-12);
  ASSERT_EQ(dut.amplitude.size(), 23u);
  for (double a : dut.amplitude) EXPECT_NEAR(a, 0.5, 0.01);
  EXPECT_NEAR(dut.growth_ratio, 1.0, 1e-3);
  EXPECT_NEAR(dut.dominant_period_s, kPeriod, 0.01);
}

TEST(StabilityTest, DampedSinusoidIsStable) {
  // Envelope e^{-0.05 (t - 100)}: the ratio from one 20 s window to the next is e^{-1}.
  const auto s = Sample(0, 600, 0.01, [](double t) {
    return 40.0 + (t > kEvent ? 2.0 * std::exp(-0.05 * (t - kEvent)) * Wave(t) : 0.0);
  });
  const StabilityResult dut = AssessStability(s, kEvent, Params());
  EXPECT_EQ(dut.verdict, StabilityVerdict::kStable);
  EXPECT_NEAR(dut.growth_ratio, std::exp(-1.0), 0.01);
  EXPECT_LT(dut.amplitude.back(), 1e-6);
}

TEST(StabilityTest, GrowingSinusoidIsUnstable) {
  // Envelope 0.001 e^{0.02 (t - 100)}: per-window ratio e^{0.4} = 1.49 > 1.2.
  const auto s = Sample(0, 600, 0.01, [](double t) {
    return 40.0 + 0.001 * std::exp(0.02 * (t - kEvent)) * Wave(t);
  });
  const StabilityResult dut = AssessStability(s, kEvent, Params());
  EXPECT_EQ(dut.verdict, StabilityVerdict::kUnstable);
  EXPECT_NEAR(dut.growth_ratio, std::exp(0.4), 0.005);
  // A_{k+1} / A_k is the envelope ratio for every pair of windows (shift by 4 periods).
  for (std::size_t k = 1; k < dut.amplitude.size(); ++k) {
    EXPECT_NEAR(dut.amplitude[k] / dut.amplitude[k - 1], std::exp(0.4), 0.005);
  }
}

TEST(StabilityTest, GrowingButTinyIsStable) {
  // Growth alone is not enough: below the floor at the end it is stable.
  const auto s = Sample(0, 600, 0.01, [](double t) { return 1e-9 * std::exp(0.02 * (t - kEvent)) * Wave(t); });
  EXPECT_EQ(AssessStability(s, kEvent, Params()).verdict, StabilityVerdict::kStable);
}

TEST(StabilityTest, ConstantAndRampAreStable) {
  const auto s = Sample(0, 600, 0.01, [](double t) { return 10.0 + 0.02 * t; });
  const StabilityResult dut = AssessStability(s, kEvent, Params());
  EXPECT_EQ(dut.verdict, StabilityVerdict::kStable);
  for (double a : dut.amplitude) EXPECT_LT(a, 1e-9);
  EXPECT_TRUE(std::isnan(dut.dominant_period_s));
}

TEST(StabilityTest, TooShortAfterTheLastEvent) {
  const auto s = Sample(0, 600, 0.01, [](double t) { return Wave(t); });
  const StabilityResult dut = AssessStability(s, 560.0, Params());
  EXPECT_EQ(dut.verdict, StabilityVerdict::kTooShort);
  EXPECT_STREQ(ToString(dut.verdict), "too short");
}

TEST(StabilityTest, BadParamsThrowWithName) {
  StabilityParams p;
  p.growth_threshold = 0.9;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("growth_threshold"));
    EXPECT_THAT(e.what(), HasSubstr("0.9"));
  }
  p = {};
  p.window_s = 0.0;
  const auto s = Sample(0, 10, 0.1, [](double) { return 0.0; });
  EXPECT_THROW(AssessStability(s, 0.0, p), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
