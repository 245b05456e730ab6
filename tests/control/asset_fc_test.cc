#include "core/control/asset_fc.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 0.01;

// 10 MW asset, up: FFR 2 MW, FCR 3 MW; down: FFR 1 MW, FCR 1.5 MW. Droop left unset, so
// R = (50 − 0.1 − 49.5)·10/(50·3) and the FCR slope is 3 MW / 0.4 Hz = 7.5 MW/Hz.
AssetFcSettings Example() {
  AssetFcSettings s;
  s.p_rated_mw = 10.0;
  s.reserve_up = {2.0, 3.0, 0.0};
  s.reserve_down = {1.0, 1.5, 0.0};
  return s;
}

TEST(AssetFcTest, DefaultDroopActivatesFullUpFcrReserveAt49p5Hz) {
  const AssetFc dut(Example());
  EXPECT_NEAR(dut.fcr_droop_pu(), 0.4 * 10.0 / (50.0 * 3.0), 1e-12);
  AssetFcState s;
  EXPECT_NEAR(dut.Step(s, 49.5, kDt).p_fcr_mw, 3.0, 1e-9);
}

TEST(AssetFcTest, PdIsSumOfFfrAndFcrWithClosedFormParts) {
  const AssetFc dut(Example());
  AssetFcState s;
  // Under-frequency at 49.6 Hz: below both deadbands (49.7 FFR, 49.9 FCR).
  const double fcr_expected = (49.9 - 49.6) * 7.5;  // 2.25 MW
  for (int k = 0; k <= 300; ++k) {
    const AssetFcOutput out = dut.Step(s, 49.6, kDt);
    EXPECT_DOUBLE_EQ(out.p_d_mw, out.p_ffr_mw + out.p_fcr_mw);
    EXPECT_NEAR(out.p_fcr_mw, fcr_expected, 1e-9);
    const double t_s = k * kDt;  // time since activation (activation on k = 0)
    const double ffr_expected = 2.0 * std::min(t_s / 1.0, 1.0);
    EXPECT_NEAR(out.p_ffr_mw, ffr_expected, 1e-9) << k;
  }
  // Over-frequency, fresh state: negative, limited by the down reserves.
  AssetFcState o;
  AssetFcOutput out;
  for (int k = 0; k <= 300; ++k) out = dut.Step(o, 51.0, kDt);
  EXPECT_NEAR(out.p_fcr_mw, -1.5, 1e-9);
  EXPECT_NEAR(out.p_ffr_mw, -1.0, 1e-9);
  EXPECT_NEAR(out.p_d_mw, -2.5, 1e-9);
}

TEST(AssetFcTest, InsideBothDeadbandsGivesZero) {
  const AssetFc dut(Example());
  AssetFcState s;
  for (double f : {49.9, 49.95, 50.0, 50.08, 50.1}) {
    const AssetFcOutput out = dut.Step(s, f, kDt);
    EXPECT_EQ(out.p_d_mw, 0.0) << f;
  }
  // Between the FCR and FFR deadbands: FCR only.
  const AssetFcOutput out = dut.Step(s, 49.8, kDt);
  EXPECT_EQ(out.p_ffr_mw, 0.0);
  EXPECT_NEAR(out.p_fcr_mw, 0.1 * 7.5, 1e-9);
}

TEST(AssetFcTest, MalfunctionGivesZeroOutput) {
  auto settings = Example();
  settings.malfunction = true;
  const AssetFc dut(settings);
  AssetFcState s;
  for (int k = 0; k < 500; ++k) {
    const AssetFcOutput out = dut.Step(s, 49.4, kDt);
    EXPECT_EQ(out.p_d_mw, 0.0);
    EXPECT_EQ(out.p_ffr_mw, 0.0);
    EXPECT_EQ(out.p_fcr_mw, 0.0);
  }
}

TEST(AssetFcTest, SettingsReplacementKeepsRunningFfrShot) {
  AssetFc dut(Example());
  AssetFcState s;
  for (int k = 0; k < 300; ++k) dut.Step(s, 49.6, kDt);  // 3 s into the shot: holding
  ASSERT_EQ(s.ffr.phase, FfrPhase::kHolding);
  const double elapsed_s = s.ffr.since_activation_s;

  auto changed = Example();
  changed.fcr_droop_pu = 0.05;       // new droop
  changed.t_ffr.duration_s = 10.0;   // longer hold
  dut = AssetFc(changed);
  const AssetFcOutput out = dut.Step(s, 49.6, kDt);
  EXPECT_EQ(out.ffr_phase, FfrPhase::kHolding);
  EXPECT_NEAR(s.ffr.since_activation_s, elapsed_s + kDt, 1e-12);  // not restarted
  EXPECT_NEAR(out.p_ffr_mw, 2.0, 1e-12);
  EXPECT_NEAR(out.p_fcr_mw, 0.3 * 10.0 / (50.0 * 0.05), 1e-9);  // new droop in effect
  // The new timing applies: at t = 8 s (beyond the old 6 s hold end) still holding.
  for (int k = 0; k < 500; ++k) dut.Step(s, 49.6, kDt);
  EXPECT_EQ(s.ffr.phase, FfrPhase::kHolding);
}

TEST(AssetFcTest, InvalidSettingsThrowNamingParameterAndValue) {
  auto a = Example();
  a.reserve_up.fcr_mw = -3.0;
  try {
    AssetFc dut(a);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("reserve_up.fcr_mw"));
    EXPECT_THAT(e.what(), HasSubstr("-3"));
  }
  auto b = Example();
  b.ffr_deadband_hz = 60.0;
  try {
    AssetFc dut(b);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ffr_deadband_hz"));
    EXPECT_THAT(e.what(), HasSubstr("60"));
  }
  auto c = Example();
  c.fcr_droop_pu = -0.04;
  try {
    AssetFc dut(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("fcr_droop_pu"));
    EXPECT_THAT(e.what(), HasSubstr("-0.04"));
  }
  auto d = Example();
  d.t_ffr.fall_s = -1.0;
  EXPECT_THROW(AssetFc{d}, std::invalid_argument);
}

}  // namespace
}  // namespace hpp
