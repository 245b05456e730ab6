#include "core/control/asset_controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 0.01;

AssetControllerParams Example() {
  AssetControllerParams p;
  p.setpoint_lag_s = 0.1;
  p.ramp_up_mw_per_s = 1.0;
  p.ramp_down_mw_per_s = 0.5;
  p.p_min_mw = 0.0;
  p.fc.p_rated_mw = 10.0;
  p.fc.reserve_up = {2.0, 3.0, 0.0};    // FCR slope 7.5 MW/Hz below 49.9 Hz
  p.fc.reserve_down = {1.0, 1.5, 0.0};
  return p;
}

AssetControllerInput In(double setpoint_mw, bool received, double f_hz,
                        double available_mw = 100.0) {
  AssetControllerInput in;
  in.setpoint_mw = setpoint_mw;
  in.setpoint_received = received;
  in.f_hz = f_hz;
  in.p_available_mw = available_mw;
  return in;
}

TEST(AssetControllerTest, SetpointPathIsFirstOrderLagWhenRampUnlimited) {
  auto p = Example();
  p.ramp_up_mw_per_s = std::numeric_limits<double>::infinity();
  const AssetController dut(p);
  AssetControllerState s;
  dut.Reset(s, 0.0);
  for (int k = 1; k <= 100; ++k) {
    const AssetControllerOutput out = dut.Step(s, In(10.0, k == 1, 50.0), kDt);
    EXPECT_NEAR(out.p_order_mw, 10.0 * (1.0 - std::exp(-k * kDt / 0.1)), 1e-9) << k;
  }
}

TEST(AssetControllerTest, FcBypassesRampWhileSetpointPartIsRampLimited) {
  const AssetController dut(Example());
  AssetControllerState s;
  dut.Reset(s, 5.0);
  // Setpoint step to 10 MW and an under-frequency (49.5 Hz) in the same instant.
  double prev_part = 5.0;
  double prev_order = 5.0;
  for (int k = 0; k < 300; ++k) {
    const AssetControllerOutput out = dut.Step(s, In(10.0, k == 0, 49.5), kDt);
    EXPECT_LE(out.p_setpoint_part_mw - prev_part, 1.0 * kDt + 1e-12) << k;
    EXPECT_NEAR(out.p_order_mw, out.p_setpoint_part_mw + out.p_d_mw, 1e-12);
    if (k == 0) {
      // Full FCR (3 MW) appears on the first step: far faster than the 1 MW/s ramp.
      EXPECT_NEAR(out.p_fcr_mw, 3.0, 1e-9);
      EXPECT_GT(out.p_order_mw - prev_order, 2.9);
    }
    if (k == 150) {  // 1.5 s: FFR at full 2 MW, setpoint part still ramping at 1 MW/s
      EXPECT_NEAR(out.p_ffr_mw, 2.0, 1e-9);
      EXPECT_NEAR(out.p_setpoint_part_mw - prev_part, 1.0 * kDt, 1e-12);
    }
    prev_part = out.p_setpoint_part_mw;
    prev_order = out.p_order_mw;
  }
}

TEST(AssetControllerTest, OrderNeverExceedsAvailablePower) {
  const AssetController dut(Example());
  AssetControllerState s;
  dut.Reset(s, 5.0);
  for (int k = 0; k < 2000; ++k) {
    const double available_mw = 6.0 + 2.0 * std::sin(0.01 * k);
    const double f_hz = 49.5 + 0.3 * std::cos(0.003 * k);
    const AssetControllerOutput out = dut.Step(s, In(5.0, true, f_hz, available_mw), kDt);
    EXPECT_LE(out.p_order_mw, available_mw) << k;
    EXPECT_GE(out.p_order_mw, 0.0) << k;
  }
  // Available below p_min: the available power wins.
  auto p = Example();
  p.p_min_mw = 2.0;
  const AssetController low(p);
  AssetControllerState t;
  low.Reset(t, 3.0);
  const AssetControllerOutput out = low.Step(t, In(3.0, true, 50.0, 1.0), kDt);
  EXPECT_DOUBLE_EQ(out.p_order_mw, 1.0);
  EXPECT_TRUE(out.limited);
}

TEST(AssetControllerTest, WatchdogRampsToSafeSetpointAndFcrKeepsWorking) {
  auto p = Example();
  p.setpoint_timeout_s = 2.0;
  p.safe_setpoint_mw = 1.0;
  const AssetController dut(p);
  AssetControllerState s;
  dut.Reset(s, 5.0);
  const double f_hz = 49.8;                  // FCR only (above the FFR threshold)
  const double fcr_expected = 0.1 * 7.5;     // 0.75 MW
  dut.Step(s, In(5.0, true, f_hz), kDt);     // last setpoint at t = 0
  double prev_part = 5.0;
  int first_tripped = -1;
  for (int k = 1; k <= 1500; ++k) {          // up to 15 s, no new setpoint
    const AssetControllerOutput out = dut.Step(s, In(0.0, false, f_hz), kDt);
    EXPECT_NEAR(out.p_fcr_mw, fcr_expected, 1e-9) << k;
    EXPECT_NEAR(out.p_order_mw, out.p_setpoint_part_mw + fcr_expected, 1e-9);
    if (out.watchdog_tripped && first_tripped < 0) first_tripped = k;
    if (!out.watchdog_tripped) {
      EXPECT_NEAR(out.p_setpoint_part_mw, 5.0, 1e-12);
    }
    // Down ramp 0.5 MW/s never exceeded.
    EXPECT_GE(out.p_setpoint_part_mw - prev_part, -0.5 * kDt - 1e-12);
    if (k == 500) {
      EXPECT_NEAR(prev_part - out.p_setpoint_part_mw, 0.5 * kDt, 1e-12);
    }
    prev_part = out.p_setpoint_part_mw;
  }
  EXPECT_NEAR(first_tripped * kDt, 2.0, kDt + 1e-9);
  // 4 MW at 0.5 MW/s = 8 s after the trip (≈ 10 s): settled at the safe setpoint by 15 s.
  EXPECT_NEAR(prev_part, 1.0, 1e-9);
  // A fresh setpoint clears the watchdog.
  const AssetControllerOutput out = dut.Step(s, In(4.0, true, f_hz), kDt);
  EXPECT_FALSE(out.watchdog_tripped);
}

TEST(AssetControllerTest, NonPositiveTimeoutHoldsLastSetpointForever) {
  const AssetController dut(Example());  // timeout 0
  AssetControllerState s;
  dut.Reset(s, 4.0);
  AssetControllerOutput out;
  for (int k = 0; k < 100000; ++k) out = dut.Step(s, In(0.0, false, 50.0), kDt);
  EXPECT_FALSE(out.watchdog_tripped);
  EXPECT_NEAR(out.p_order_mw, 4.0, 1e-12);
}

TEST(AssetControllerTest, ReplaceFcSettingsKeepsShotAndRejectsBadSettings) {
  AssetController dut(Example());
  AssetControllerState s;
  dut.Reset(s, 5.0);
  for (int k = 0; k < 300; ++k) dut.Step(s, In(5.0, true, 49.6), kDt);
  ASSERT_EQ(s.fc.ffr.phase, FfrPhase::kHolding);
  auto fc = Example().fc;
  fc.fcr_droop_pu = 0.05;
  dut.ReplaceFcSettings(fc);
  AssetControllerOutput out = dut.Step(s, In(5.0, true, 49.6), kDt);
  EXPECT_EQ(out.ffr_phase, FfrPhase::kHolding);
  EXPECT_NEAR(out.p_ffr_mw, 2.0, 1e-12);
  EXPECT_NEAR(out.p_fcr_mw, 0.3 * 10.0 / (50.0 * 0.05), 1e-9);

  auto bad = fc;
  bad.fcr_deadband_hz = -0.1;
  EXPECT_THROW(dut.ReplaceFcSettings(bad), std::invalid_argument);
  EXPECT_EQ(dut.fc().settings().fcr_droop_pu, 0.05);  // unchanged
  // Malfunction through the same path: P_d = 0, setpoint part unaffected.
  fc.malfunction = true;
  dut.ReplaceFcSettings(fc);
  out = dut.Step(s, In(5.0, true, 49.6), kDt);
  EXPECT_EQ(out.p_d_mw, 0.0);
  EXPECT_NEAR(out.p_order_mw, 5.0, 1e-12);
}

TEST(AssetControllerTest, InvalidParamsThrowNamingParameterAndValue) {
  auto a = Example();
  a.setpoint_lag_s = -0.1;
  try {
    AssetController dut(a);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("setpoint_lag_s"));
    EXPECT_THAT(e.what(), HasSubstr("-0.1"));
  }
  auto b = Example();
  b.ramp_down_mw_per_s = 0.0;
  try {
    AssetController dut(b);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ramp_down_mw_per_s"));
  }
  auto c = Example();
  c.fc.p_rated_mw = -10.0;
  try {
    AssetController dut(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("p_rated_mw"));
    EXPECT_THAT(e.what(), HasSubstr("-10"));
  }
}

}  // namespace
}  // namespace hpp
