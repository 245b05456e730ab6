#include "core/physics/pv_block.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

PvBlockParams NoRamp() {
  PvBlockParams p;
  p.ramp_rate_mw_per_s = kInf;
  return p;
}

TEST(PvBlockTest, RatedAtReferenceCondition) {
  const PvBlock dut{PvBlockParams{}};
  EXPECT_NEAR(dut.StaticAvailablePowerMw(1000.0, 25.0), 3.0, 1e-12);
  EXPECT_NEAR(dut.CellTemperatureC(1000.0, 25.0), 25.0 + 25.0 / 800.0 * 1000.0, 1e-12);
  const PvBlockInput in{10.0, 1000.0, 25.0};  // order above rating: maximum power
  PvBlockState s = dut.InitialState(in);
  PvBlockOutput out;
  for (int k = 0; k < 100; ++k) out = dut.Step(s, in, 0.01);
  EXPECT_NEAR(out.p_mw, 3.0, 1e-12);
  EXPECT_NEAR(out.reserve_up_mw, 0.0, 1e-12);
}

TEST(PvBlockTest, IrradianceAndTemperatureFollowTheDocumentedFormula) {
  const PvBlock dut{PvBlockParams{}};
  // G = 600, T_amb = 10: T_cell = 10 + 31.25·0.6 = 28.75; ref 56.25 → +27.5 K below ref.
  EXPECT_NEAR(dut.StaticAvailablePowerMw(600.0, 10.0), 3.0 * 0.6 * (1.0 + 0.0035 * 27.5), 1e-12);
  // Hot day: G = 800, T_amb = 40: T_cell = 65 → 8.75 K above ref.
  EXPECT_NEAR(dut.StaticAvailablePowerMw(800.0, 40.0), 3.0 * 0.8 * (1.0 - 0.0035 * 8.75), 1e-12);
  // Cold and bright: the array could give 3·1.1225 MW, the inverter clips at rated.
  EXPECT_NEAR(dut.StaticAvailablePowerMw(1000.0, -10.0), 3.0, 1e-12);
  EXPECT_EQ(dut.StaticAvailablePowerMw(0.0, 25.0), 0.0);
  EXPECT_EQ(dut.StaticAvailablePowerMw(-5.0, 25.0), 0.0);
}

TEST(PvBlockTest, OutputNeverAboveAvailableNorNegative) {
  const PvBlock dut{PvBlockParams{}};
  PvBlockInput in{3.0, 1000.0, 25.0};
  PvBlockState s = dut.InitialState(in);
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 0.01;
    // A passing cloud (1000 → 150 W/m² in one step, back after 5 s), order changes, a
    // negative order and an order above rating.
    in.irradiance_w_per_m2 = (t >= 2.0 && t < 7.0) ? 150.0 : 1000.0;
    in.p_order_mw = t < 10.0 ? 3.0 : (t < 15.0 ? 1.0 : (t < 20.0 ? -2.0 : 5.0));
    const PvBlockOutput out = dut.Step(s, in, 0.01);
    ASSERT_LE(out.p_mw, out.p_available_mw + 1e-12) << t;
    ASSERT_GE(out.p_mw, 0.0) << t;
    ASSERT_GE(out.reserve_up_mw, -1e-12) << t;
    if (t >= 15.0 && t < 20.0) {
      EXPECT_LT(out.p_mw, 1.0 + 1e-9);
    }
  }
}

TEST(PvBlockTest, AvailablePowerDropsAtOnceWhenCloudsCome) {
  // The output follows a fall of available power without the ramp limit delaying it.
  PvBlockParams p;
  p.ramp_rate_mw_per_s = 0.1;  // very slow ramp
  const PvBlock dut(p);
  PvBlockInput in{3.0, 1000.0, 25.0};
  PvBlockState s = dut.InitialState(in);
  in.irradiance_w_per_m2 = 500.0;
  const double target = dut.StaticAvailablePowerMw(500.0, 25.0);
  PvBlockOutput out;
  for (int k = 0; k < 100; ++k) out = dut.Step(s, in, 0.01);  // 1 s ≫ T_mppt
  EXPECT_NEAR(out.p_available_mw, target, 3.0 * std::exp(-10.0));
  EXPECT_NEAR(out.p_mw, target, 0.01);
}

TEST(PvBlockTest, CurtailedByReserveAndReleasedWithCurrentLag) {
  const PvBlock dut(NoRamp());
  const double reserve_mw = 0.3;
  PvBlockInput in{3.0 - reserve_mw, 1000.0, 25.0};
  PvBlockState s = dut.InitialState(in);
  PvBlockOutput out;
  for (int k = 0; k < 50; ++k) out = dut.Step(s, in, 0.01);
  EXPECT_NEAR(out.p_mw, 3.0 - reserve_mw, 1e-12);
  EXPECT_NEAR(out.reserve_up_mw, reserve_mw, 1e-12);
  // Release: order back to rated. P(t) = P_avail − reserve·e^{−t/T_i}, T_i = 0.02 s.
  in.p_order_mw = 3.0;
  const double dt_s = 0.001;
  for (int k = 1; k <= 200; ++k) {
    out = dut.Step(s, in, dt_s);
    const double t = k * dt_s;
    ASSERT_NEAR(out.p_mw, 3.0 - reserve_mw * std::exp(-t / 0.02), 1e-12) << t;
  }
}

TEST(PvBlockTest, RampLimitedOrderThroughCurrentLag) {
  PvBlockParams p;
  p.ramp_rate_mw_per_s = 0.3;  // MW/s, slow enough to see
  const PvBlock dut(p);
  PvBlockInput in{1.5, 1000.0, 25.0};
  PvBlockState s = dut.InitialState(in);
  in.p_order_mw = 2.1;  // +0.6 MW: a 2 s ramp
  const double dt_s = 0.001;
  const double tau = 0.02;
  const double k_rate = 0.3;
  for (int k = 1; k <= 1500; ++k) {
    const PvBlockOutput out = dut.Step(s, in, dt_s);
    const double t = k * dt_s;
    // Ramp r(t) = 1.5 + k·t through 1/(1+τs): y = 1.5 + k·(t − τ(1 − e^{−t/τ})). The discrete
    // ramp is a staircase seen by an exact-ZOH lag: allow k·dt.
    const double expected = 1.5 + k_rate * (t - tau * (1.0 - std::exp(-t / tau)));
    ASSERT_NEAR(out.p_mw, expected, k_rate * dt_s) << t;
  }
}

TEST(PvBlockTest, MpptLagOnAvailablePower) {
  const PvBlock dut(NoRamp());
  PvBlockInput in{3.0, 500.0, 25.0};
  PvBlockState s = dut.InitialState(in);
  const double a0 = dut.StaticAvailablePowerMw(500.0, 25.0);
  in.irradiance_w_per_m2 = 800.0;
  const double a1 = dut.StaticAvailablePowerMw(800.0, 25.0);
  const double dt_s = 0.001;
  const double t1 = 0.1;   // T_mppt
  const double t2 = 0.02;  // T_i
  for (int k = 1; k <= 500; ++k) {
    const PvBlockOutput out = dut.Step(s, in, dt_s);
    const double t = k * dt_s;
    ASSERT_NEAR(out.p_available_mw, a0 + (a1 - a0) * (1.0 - std::exp(-t / t1)), 1e-12) << t;
    // MPPT mode: output = two cascaded lags of the static available power. The current lag
    // sees the MPPT output one step late (its input is held over the step): tolerance from
    // the largest slope of the available power times dt.
    const double two_lag =
        1.0 - (t1 * std::exp(-t / t1) - t2 * std::exp(-t / t2)) / (t1 - t2);
    ASSERT_NEAR(out.p_mw, a0 + (a1 - a0) * two_lag, (a1 - a0) / t1 * dt_s) << t;
  }
}

TEST(PvBlockTest, BadParametersThrow) {
  PvBlockParams p;
  p.rated_mw = -3.0;
  try {
    PvBlock dut(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("rated_mw"));
    EXPECT_THAT(e.what(), HasSubstr("-3"));
  }
  p = PvBlockParams{};
  p.current_time_constant_s = 0.0;
  EXPECT_THROW(PvBlock{p}, std::invalid_argument);
  p = PvBlockParams{};
  p.power_temperature_coefficient_per_k = 0.01;
  try {
    PvBlock dut(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("power_temperature_coefficient_per_k"));
    EXPECT_THAT(e.what(), HasSubstr("0.01"));
  }
  p = PvBlockParams{};
  p.ramp_rate_mw_per_s = -1.0;
  EXPECT_THROW(PvBlock{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hpp
