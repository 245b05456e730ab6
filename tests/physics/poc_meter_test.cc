#include "core/physics/poc_meter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

TEST(PocMeterTest, NoiseHasZeroMeanAndRequestedSigma) {
  PocMeterParams p;
  p.rating_mw = 100.0;  // σ = 0.2 % of 100 MW = 0.2 MW
  const PocMeter dut(p);
  EXPECT_DOUBLE_EQ(dut.noise_sigma_mw(), 0.2);
  PocMeterState s = dut.InitialState(2024);
  const std::array<double, 3> assets{30.0, 20.5, 12.25};
  const double truth = 62.75;
  const int n = 200000;
  const double dt_s = 0.02;  // the grid ↔ asset exchange period
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double e = dut.Step(s, assets, dt_s) - truth;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  // Standard error of the mean of this (slightly correlated, a = e^{-2π·25·0.02} = 0.043)
  // sequence: 0.2·sqrt((1+a)/((1−a)·n)) = 4.8e-4 MW; allow 5 of them.
  EXPECT_NEAR(mean, 0.0, 0.0025);
  EXPECT_NEAR(sigma, 0.2, 0.02);  // within 10 %
}

TEST(PocMeterTest, SameSeedSameMeasurementsDifferentSeedDifferent) {
  const PocMeter dut{PocMeterParams{}};
  PocMeterState a = dut.InitialState(5);
  PocMeterState b = dut.InitialState(5);
  PocMeterState c = dut.InitialState(6);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double ma = dut.Step(a, 80.0, 0.01);
    EXPECT_EQ(ma, dut.Step(b, 80.0, 0.01));
    if (ma != dut.Step(c, 80.0, 0.01)) ++differ;
  }
  EXPECT_EQ(differ, 1000);
}

TEST(PocMeterTest, NoiselessMeterSumsTheAssets) {
  PocMeterParams p;
  p.noise_sigma_fraction = 0.0;
  const PocMeter dut(p);
  PocMeterState s = dut.InitialState(1);
  const std::array<double, 4> assets{3.0, -1.5, 2.25, 0.0};
  EXPECT_EQ(dut.Step(s, assets, 0.02), 3.75);
}

TEST(PocMeterTest, BadParametersThrow) {
  PocMeterParams p;
  p.rating_mw = -3.0;
  try {
    PocMeter dut(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("rating_mw"));
    EXPECT_THAT(e.what(), HasSubstr("-3"));
  }
  p = PocMeterParams{};
  p.noise_sigma_fraction = -0.01;
  EXPECT_THROW(PocMeter{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hpp
