#include "core/physics/band_limited_noise.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace hpp {
namespace {

using ::testing::HasSubstr;

struct Stats {
  double mean = 0.0;
  double sigma = 0.0;
  double lag1_correlation = 0.0;
};

Stats Measure(const BandLimitedNoise& dut, BandLimitedNoiseState& s, int n, double dt_s) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (auto& v : x) v = dut.Step(s, dt_s);
  Stats st;
  for (double v : x) st.mean += v;
  st.mean /= n;
  double var = 0.0;
  double cov = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    var += (x[i] - st.mean) * (x[i] - st.mean);
    if (i > 0) cov += (x[i] - st.mean) * (x[i - 1] - st.mean);
  }
  st.sigma = std::sqrt(var / n);
  st.lag1_correlation = cov / var;
  return st;
}

TEST(BandLimitedNoiseTest, SigmaAndCorrelationHoldForAnyStep) {
  const BandLimitedNoise dut(BandLimitedNoiseParams{0.2, 25.0});
  for (double dt_s : {1e-3, 0.01, 0.1}) {
    BandLimitedNoiseState s = dut.InitialState(11);
    const Stats st = Measure(dut, s, 100000, dt_s);
    EXPECT_NEAR(st.sigma, 0.2, 0.02) << dt_s;  // within 10 %
    // Mean: σ·sqrt((1+a)/((1−a)·n)) is its standard error for a correlated sequence.
    const double a = std::exp(-2.0 * std::numbers::pi * 25.0 * dt_s);
    const double se = 0.2 * std::sqrt((1 + a) / ((1 - a) * 100000.0));
    EXPECT_NEAR(st.mean, 0.0, 5 * se) << dt_s;
    // Band limit: sample correlation e^{−2π f_c dt}.
    EXPECT_NEAR(st.lag1_correlation, a, 0.01) << dt_s;
  }
}

TEST(BandLimitedNoiseTest, SeedDeterminesTheStream) {
  const BandLimitedNoise dut(BandLimitedNoiseParams{1.0, 25.0});
  BandLimitedNoiseState a = dut.InitialState(99);
  BandLimitedNoiseState b = dut.InitialState(99);
  BandLimitedNoiseState c = dut.InitialState(100);
  int differ = 0;
  for (int i = 0; i < 500; ++i) {
    const double xa = dut.Step(a, 0.01);
    EXPECT_EQ(xa, dut.Step(b, 0.01));
    if (xa != dut.Step(c, 0.01)) ++differ;
  }
  EXPECT_EQ(differ, 500);
}

TEST(BandLimitedNoiseTest, ZeroSigmaIsSilent) {
  const BandLimitedNoise dut(BandLimitedNoiseParams{0.0, 25.0});
  BandLimitedNoiseState s = dut.InitialState(1);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(dut.Step(s, 0.01), 0.0);
}

TEST(BandLimitedNoiseTest, BadParametersThrow) {
  try {
    BandLimitedNoise dut(BandLimitedNoiseParams{-0.1, 25.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("sigma"));
    EXPECT_THAT(e.what(), HasSubstr("-0.1"));
  }
  try {
    BandLimitedNoise dut(BandLimitedNoiseParams{0.1, 0.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("bandwidth_hz"));
  }
}

}  // namespace
}  // namespace hpp
