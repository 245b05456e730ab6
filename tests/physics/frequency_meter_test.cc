#include "core/physics/frequency_meter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

TEST(FrequencyMeterTest, PllStepResponseIsFirstOrderLag) {
  const FrequencyMeter dut{FrequencyMeterParams{}};
  FrequencyMeterState s = dut.InitialState(50.0);
  const double dt_s = 0.001;
  for (int k = 1; k <= 100; ++k) {
    const double f = dut.Step(s, 49.5, dt_s);
    const double t = k * dt_s;
    EXPECT_NEAR(f, 50.0 - 0.5 * (1.0 - std::exp(-t / 0.02)), 1e-12) << t;
  }
}

TEST(FrequencyMeterTest, StartsSettledWithoutTransient) {
  const FrequencyMeter dut{FrequencyMeterParams{}};
  FrequencyMeterState s = dut.InitialState(49.9);
  EXPECT_EQ(dut.Step(s, 49.9, 0.01), 49.9);
}

TEST(FrequencyMeterTest, OptionalNoiseHasRequestedSigma) {
  FrequencyMeterParams p;
  p.noise_sigma_hz = 0.005;
  const FrequencyMeter dut(p);
  FrequencyMeterState s = dut.InitialState(50.0, 77);
  double sum2 = 0.0;
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    const double e = dut.Step(s, 50.0, 0.01) - 50.0;
    sum2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.005, 0.0005);
}

TEST(FrequencyMeterTest, BadParametersThrow) {
  FrequencyMeterParams p;
  p.pll_time_constant_s = -0.02;
  try {
    FrequencyMeter dut(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("pll_time_constant_s"));
    EXPECT_THAT(e.what(), HasSubstr("-0.02"));
  }
}

}  // namespace
}  // namespace hpp
