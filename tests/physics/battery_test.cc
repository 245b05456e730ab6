#include "core/physics/battery.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kT1 = 0.01;  // order lag
constexpr double kT2 = 0.02;  // current lag

// Unit-step response of 1/((1+T1 s)(1+T2 s)) and its integral.
double TwoLagStep(double t) {
  return 1.0 - (kT1 * std::exp(-t / kT1) - kT2 * std::exp(-t / kT2)) / (kT1 - kT2);
}
double TwoLagStepIntegral(double t) {
  return t - (kT1 + kT2) +
         (kT1 * kT1 * std::exp(-t / kT1) - kT2 * kT2 * std::exp(-t / kT2)) / (kT1 - kT2);
}

TEST(BatteryTest, OrderToOutputIsTwoCascadedLags) {
  const Battery dut{BatteryParams{}};
  for (double dt_s : {1e-4, 1e-3, 0.02}) {
    BatteryState s = dut.InitialState();
    for (int k = 1; k * dt_s <= 0.2 + 1e-12; ++k) {
      const BatteryOutput out = dut.Step(s, 4.0, dt_s);
      ASSERT_NEAR(out.p_mw, 4.0 * TwoLagStep(k * dt_s), 1e-9) << dt_s << " " << k;
    }
  }
}

TEST(BatteryTest, SocFollowsIntegralOfPowerThroughDischargeEfficiency) {
  const Battery dut{BatteryParams{}};
  BatteryState s = dut.InitialState();
  const double dt_s = 0.01;
  const double t_end = 600.0;
  for (int k = 0; k < 60000; ++k) dut.Step(s, 2.5, dt_s);
  // ΔSOC = −∫p dt / η_dis / (3600·E)
  const double expected = -2.5 * TwoLagStepIntegral(t_end) / 0.95 / (3600.0 * 5.0);
  EXPECT_NEAR((s.soc - 0.5) / expected, 1.0, 1e-6);
}

TEST(BatteryTest, SocFollowsIntegralOfPowerThroughChargeEfficiency) {
  const Battery dut{BatteryParams{}};
  BatteryState s = dut.InitialState();
  const double dt_s = 0.01;
  for (int k = 0; k < 60000; ++k) dut.Step(s, -3.0, dt_s);
  const double expected = 3.0 * TwoLagStepIntegral(600.0) * 0.95 / (3600.0 * 5.0);
  EXPECT_NEAR((s.soc - 0.5) / expected, 1.0, 1e-6);
}

TEST(BatteryTest, RoundTripLosesTheEfficiencies) {
  const Battery dut{BatteryParams{}};
  BatteryState s = dut.InitialState();
  double e_out_mws = 0.0;
  double e_in_mws = 0.0;
  const double dt_s = 0.01;
  // Discharge 4 MW for 300 s, then charge until the SOC is back at 0.5.
  for (int k = 0; k < 30000; ++k) e_out_mws += dut.Step(s, 4.0, dt_s).p_mw * dt_s;
  int guard = 0;
  while (s.soc < 0.5 && guard++ < 1000000) e_in_mws -= dut.Step(s, -4.0, dt_s).p_mw * dt_s;
  // Energy drawn from the grid over energy given = 1/(η_ch·η_dis), up to one step of 4 MW.
  EXPECT_NEAR(e_in_mws / e_out_mws, 1.0 / (0.95 * 0.95), 4.0 * dt_s * 2 / e_out_mws);
}

TEST(BatteryTest, DischargeStopsAtSocMin) {
  BatteryParams p;
  p.initial_soc = 0.15;
  const Battery dut(p);
  BatteryState s = dut.InitialState();
  BatteryOutput out;
  for (int k = 0; k < 36000; ++k) {  // 1 h at full discharge order
    const double soc_before = s.soc;
    out = dut.Step(s, 5.0, 0.1);
    ASSERT_GE(out.soc, 0.1) << k;
    ASSERT_LE(out.p_mw, dut.DischargeLimitMw(soc_before) + 1e-12) << k;  // BMS limit holds
  }
  EXPECT_NEAR(out.soc, 0.1, 1e-9);
  EXPECT_LT(out.p_mw, 1e-6);
  EXPECT_LT(out.p_discharge_available_mw, 1e-6);
  EXPECT_NEAR(out.p_charge_available_mw, 5.0, 1e-12);
  // Charging is still allowed at SOC_min.
  out = dut.Step(s, -2.0, 1.0);
  EXPECT_NEAR(out.p_mw, -2.0, 1e-9);
  EXPECT_GT(out.soc, 0.1);
}

TEST(BatteryTest, ChargeStopsAtSocMax) {
  BatteryParams p;
  p.initial_soc = 0.85;
  const Battery dut(p);
  BatteryState s = dut.InitialState();
  BatteryOutput out;
  for (int k = 0; k < 36000; ++k) {
    out = dut.Step(s, -5.0, 0.1);
    ASSERT_LE(out.soc, 0.9) << k;
  }
  EXPECT_NEAR(out.soc, 0.9, 1e-9);
  EXPECT_GT(out.p_mw, -1e-6);
  EXPECT_LT(out.p_charge_available_mw, 1e-6);
}

TEST(BatteryTest, HardCutOffNeverCrossesTheLimit) {
  BatteryParams p;
  p.initial_soc = 0.1005;
  p.soc_taper_band = 0.0;
  const Battery dut(p);
  BatteryState s = dut.InitialState(5.0);
  BatteryOutput out;
  for (int k = 0; k < 100; ++k) {
    out = dut.Step(s, 5.0, 0.5);  // long steps: 0.5 s at 5 MW ≈ 1.5e-4 SOC
    ASSERT_GE(out.soc, 0.1) << k;
  }
  EXPECT_EQ(out.soc, 0.1);
  EXPECT_EQ(out.p_mw, 0.0);
}

TEST(BatteryTest, TaperAndLimits) {
  const Battery dut{BatteryParams{}};
  EXPECT_NEAR(dut.DischargeLimitMw(0.5), 5.0, 1e-12);
  EXPECT_NEAR(dut.DischargeLimitMw(0.11), 2.5, 1e-9);  // half way into the 0.02 band
  EXPECT_EQ(dut.DischargeLimitMw(0.1), 0.0);
  EXPECT_EQ(dut.DischargeLimitMw(0.05), 0.0);
  EXPECT_NEAR(dut.ChargeLimitMw(0.885), 3.75, 1e-9);
  EXPECT_EQ(dut.ChargeLimitMw(0.95), 0.0);
  // Taper time constant: at full order inside the band, dSOC/dt = −P_rated·(SOC−0.1)/b/(η·3600·E),
  // τ = b·η·3600·E/P_rated = 0.02·0.95·18000/5 = 68.4 s.
  BatteryParams p;
  p.initial_soc = 0.11;
  const Battery dut2(p);
  BatteryState s = dut2.InitialState(2.5);
  for (int k = 0; k < 6840; ++k) dut2.Step(s, 5.0, 0.01);  // 68.4 s
  EXPECT_NEAR((s.soc - 0.1) / 0.01, std::exp(-1.0), 1e-3);
}

TEST(BatteryTest, PowerLimitedToRating) {
  const Battery dut{BatteryParams{}};
  BatteryState s = dut.InitialState();
  BatteryOutput out;
  for (int k = 0; k < 100; ++k) {
    out = dut.Step(s, 8.0, 0.01);
    ASSERT_LE(out.p_mw, 5.0);
  }
  EXPECT_NEAR(out.p_mw, 5.0, 1e-9);
  for (int k = 0; k < 100; ++k) {
    out = dut.Step(s, -8.0, 0.01);
    ASSERT_GE(out.p_mw, -5.0);
  }
  EXPECT_NEAR(out.p_mw, -5.0, 1e-9);
}

TEST(BatteryTest, BadParametersThrow) {
  BatteryParams p;
  p.energy_mwh = 0.0;
  try {
    Battery dut(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("energy_mwh"));
    EXPECT_THAT(e.what(), HasSubstr("got 0"));
  }
  p = BatteryParams{};
  p.discharge_efficiency = 1.2;
  try {
    Battery dut(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("discharge_efficiency"));
    EXPECT_THAT(e.what(), HasSubstr("1.2"));
  }
  p = BatteryParams{};
  p.soc_min = 0.8;
  p.soc_max = 0.7;
  EXPECT_THROW(Battery{p}, std::invalid_argument);
  p = BatteryParams{};
  p.current_time_constant_s = -0.02;
  EXPECT_THROW(Battery{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hpp
