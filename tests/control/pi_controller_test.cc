#include "core/control/pi_controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/control/first_order_lag.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;

PiControllerParams Limited(AntiWindup aw) {
  PiControllerParams p;
  p.kp = 5.0;
  p.ki = 5.0;
  p.u_min = -1.5;
  p.u_max = 1.5;
  p.anti_windup = aw;
  return p;
}

TEST(PiControllerTest, UnlimitedMatchesClosedFormForwardEuler) {
  PiControllerParams p;
  p.kp = 2.0;
  p.ki = 3.0;
  const PiController dut(p);
  PiControllerState s;
  const double dt_s = 0.1;
  // Constant error 0.5: u[k] = Kp·e + Ki·e·k·dt (integrator sampled before its update).
  for (int k = 0; k < 50; ++k) {
    EXPECT_NEAR(dut.Step(s, 0.5, dt_s), 2.0 * 0.5 + 3.0 * 0.5 * k * dt_s, 1e-12) << k;
  }
}

TEST(PiControllerTest, ClampingStopsIntegratorWhileSaturated) {
  const PiController dut(Limited(AntiWindup::kClamping));
  PiControllerState s;
  // e = 0.2: v = 1 + I; saturates once I > 0.5, i.e. after 50 steps of 0.01 s.
  for (int k = 0; k < 1000; ++k) {
    const double u = dut.Step(s, 0.2, 0.01);
    EXPECT_LE(u, 1.5);
  }
  // The last increment before saturation may overshoot by one Ki·e·dt = 0.01.
  EXPECT_LE(s.integral, 0.5 + 5.0 * 0.2 * 0.01 + 1e-12);
  EXPECT_GE(s.integral, 0.5 - 1e-12);
  const double frozen = s.integral;
  for (int k = 0; k < 100; ++k) dut.Step(s, 0.2, 0.01);
  EXPECT_EQ(s.integral, frozen);
}

TEST(PiControllerTest, PerStepLimitsOverrideParamsAndStopTheIntegrator) {
  // Params allow +-1.5; a step-wise limit of 0.8 (e.g. less wind) must clamp and freeze.
  const PiController dut(Limited(AntiWindup::kClamping));
  PiControllerState s;
  for (int k = 0; k < 500; ++k) {
    const auto out = dut.StepWithLimits(s, 0.2, 0.01, -1.5, 0.8);
    EXPECT_LE(out.u, 0.8);
  }
  // Saturates once 1 + I > 0.8, i.e. immediately (I would need to be < -0.2): no integration.
  EXPECT_EQ(s.integral, 0.0);
  // Limits widen again: integration resumes at once.
  dut.StepWithLimits(s, 0.2, 0.01, -1.5, 1.5);
  EXPECT_NEAR(s.integral, 5.0 * 0.2 * 0.01, 1e-15);
  // Inverted limits collapse to the upper one.
  EXPECT_DOUBLE_EQ(dut.StepWithLimits(s, 0.2, 0.01, 1.0, 0.5).u, 0.5);
}

TEST(PiControllerTest, BackCalculationBleedsIntegratorToTrackingEquilibrium) {
  const PiController dut(Limited(AntiWindup::kBackCalculation));
  EXPECT_DOUBLE_EQ(dut.tracking_gain_per_s(), 1.0);  // Ki/Kp
  PiControllerState s{10.0};  // badly wound up to start with
  const double e = 0.2;
  const double dt_s = 0.01;
  for (int k = 0; k < 3000; ++k) EXPECT_LE(dut.Step(s, e, dt_s), 1.5);
  // Equilibrium of I += Ki·e·dt + a·(u_max − Kp·e − I), a = 1 − e^{−Kt·dt}:
  const double a = 1.0 - std::exp(-1.0 * dt_s);
  const double expected = 1.5 - 5.0 * e + 5.0 * e * dt_s / a;
  EXPECT_NEAR(s.integral, expected, 1e-6);
  // Continuous-time value u_max − Kp·e + Ki·e/Kt, close for small Kt·dt.
  EXPECT_NEAR(s.integral, 1.5 - 1.0 + 1.0, 0.01);
}

TEST(PiControllerTest, NoAntiWindupKeepsIntegrating) {
  const PiController dut(Limited(AntiWindup::kNone));
  PiControllerState s;
  for (int k = 0; k < 1000; ++k) dut.Step(s, 0.2, 0.01);
  EXPECT_NEAR(s.integral, 5.0 * 0.2 * 10.0, 1e-9);  // Ki·e·t, far beyond the limit
}

// Open loop: saturate for 10 s, then flip the error. With anti-windup the output leaves the
// upper limit on the first step after the flip; without, it sticks there for seconds.
TEST(PiControllerTest, RecoveryAfterErrorSignChangeIsImmediateWithAntiWindup) {
  for (AntiWindup aw : {AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    const PiController dut(Limited(aw));
    PiControllerState s;
    for (int k = 0; k < 1000; ++k) dut.Step(s, 1.0, 0.01);
    const double u = dut.Step(s, -0.1, 0.01);
    EXPECT_LT(u, 1.5) << static_cast<int>(aw);
  }
  const PiController windup(Limited(AntiWindup::kNone));
  PiControllerState s;
  for (int k = 0; k < 1000; ++k) windup.Step(s, 1.0, 0.01);
  int stuck_steps = 0;
  while (windup.Step(s, -0.1, 0.01) >= 1.5 && stuck_steps < 100000) ++stuck_steps;
  // I ≈ 50 must bleed to 1.5 + 0.5 at Ki·0.1 = 0.5 /s: ≈ 96 s.
  EXPECT_GT(stuck_steps * 0.01, 90.0);
}

// Closed loop with plant 1/(1+s): PI zero cancels the plant pole (Kp = Ki), so the
// unsaturated loop is 5/(s+5), with no overshoot. A 1.0 step needs u = 5 at first but u is
// limited to 1.5, so the integrator would wind up. Stated bound: with anti-windup the
// overshoot stays below 2 % of the step, against > 10 % with plain integration.
double Overshoot(AntiWindup aw) {
  const PiController pi(Limited(aw));
  FirstOrderLagParams lp;
  lp.time_constant_s = 1.0;
  const FirstOrderLag plant(lp);
  PiControllerState ps;
  FirstOrderLagState ys;
  double y_max = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double u = pi.Step(ps, 1.0 - ys.y, 0.01);
    y_max = std::max(y_max, plant.Step(ys, u, 0.01));
  }
  EXPECT_NEAR(ys.y, 1.0, 1e-3);  // all variants settle (integral action)
  return y_max - 1.0;
}

TEST(PiControllerTest, ClosedLoopOvershootBoundedWithAntiWindup) {
  const double none = Overshoot(AntiWindup::kNone);
  const double clamp = Overshoot(AntiWindup::kClamping);
  const double back = Overshoot(AntiWindup::kBackCalculation);
  EXPECT_GT(none, 0.10);
  EXPECT_LT(clamp, 0.02);
  EXPECT_LT(back, 0.02);
}

TEST(PiControllerTest, BumplessResetGivesExactlyRequestedOutput) {
  for (AntiWindup aw : {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    const PiController dut(Limited(aw));
    PiControllerState s;
    dut.Reset(s, 0.75, 0.04);
    EXPECT_DOUBLE_EQ(dut.Step(s, 0.04, 0.01), 0.75);
    dut.Reset(s, 9.0, 0.0);  // beyond u_max: clamped to the limit
    EXPECT_DOUBLE_EQ(dut.Step(s, 0.0, 0.01), 1.5);
  }
}

TEST(PiControllerTest, ExplicitTrackingGainOverridesDefault) {
  auto p = Limited(AntiWindup::kBackCalculation);
  p.tracking_gain_per_s = 20.0;
  const PiController dut(p);
  EXPECT_DOUBLE_EQ(dut.tracking_gain_per_s(), 20.0);
  // One step from a wound-up integrator with e = 0: the excess (I − u_max) decays by
  // exactly e^{−Kt·dt}.
  PiControllerState s{3.5};
  dut.Step(s, 0.0, 0.01);
  EXPECT_NEAR(s.integral - 1.5, 2.0 * std::exp(-20.0 * 0.01), 1e-12);
}

TEST(PiControllerTest, InvalidParamsThrowNamingParameter) {
  PiControllerParams p;
  p.kp = -0.3;
  try {
    PiController dut(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("kp"));
    EXPECT_THAT(e.what(), HasSubstr("-0.3"));
  }
  PiControllerParams q;
  q.ki = -1.0;
  EXPECT_THROW(PiController{q}, std::invalid_argument);
  PiControllerParams r;
  r.u_min = 2.0;
  r.u_max = 1.0;
  try {
    PiController dut(r);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("u_min"));
    EXPECT_THAT(e.what(), HasSubstr("u_max"));
  }
  PiControllerParams t;
  t.kp = 0.0;
  t.ki = 1.0;
  t.anti_windup = AntiWindup::kBackCalculation;
  try {
    PiController dut(t);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("tracking_gain_per_s"));
  }
}

}  // namespace
}  // namespace hpp
