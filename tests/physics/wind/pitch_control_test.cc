#include "core/physics/wind/pitch_control.h"

#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

TEST(PitchControlTest, PitchOutRateIsExactlySixDegPerSecond) {
  const PitchControl dut(PitchControlParams{});
  PitchControlState s = dut.SteadyState(0.0);
  const double dt = 0.01;
  for (int k = 1; k <= 300; ++k) {
    const double beta = dut.Step(s, 0.5, dt);  // large over-speed: command at 35°
    ASSERT_NEAR(beta, std::min(35.0, 6.0 * k * dt), 1e-9) << "step " << k;
  }
}

TEST(PitchControlTest, PitchInRateIsExactlyThreeDegPerSecond) {
  const PitchControl dut(PitchControlParams{});
  PitchControlState s = dut.SteadyState(30.0);
  const double dt = 0.01;
  for (int k = 1; k <= 1200; ++k) {
    const double beta = dut.Step(s, -0.5, dt);  // large under-speed: command at 0°
    ASSERT_NEAR(beta, std::max(0.0, 30.0 - 3.0 * k * dt), 1e-9) << "step " << k;
  }
}

TEST(PitchControlTest, StaysWithinZeroToThirtyFiveDegrees) {
  const PitchControl dut(PitchControlParams{});
  PitchControlState s = dut.SteadyState(10.0);
  for (int k = 0; k < 20000; ++k) {
    const double beta = dut.Step(s, 0.2, 1e-3);
    ASSERT_LE(beta, 35.0);
  }
  EXPECT_DOUBLE_EQ(s.actuator.y, 35.0);
  for (int k = 0; k < 20000; ++k) {
    const double beta = dut.Step(s, -0.2, 1e-3);
    ASSERT_GE(beta, 0.0);
  }
  EXPECT_DOUBLE_EQ(s.actuator.y, 0.0);
  EXPECT_DOUBLE_EQ(dut.SteadyState(50.0).actuator.y, 35.0);
}

TEST(PitchControlTest, AntiWindupLetsPitchLeaveTheLimitAtOnce) {
  const PitchControl dut(PitchControlParams{});
  PitchControlState s = dut.SteadyState(34.0);
  for (int k = 0; k < 60000; ++k) dut.Step(s, 0.05, 1e-3);  // a minute in saturation
  EXPECT_LE(s.integral_deg, 35.0);
  // A small under-speed now: without anti-windup the integrator (≈ 34 + 40·0.05·60 = 154°)
  // would hold the pitch at 35° for tens of seconds.
  dut.Step(s, -0.01, 0.1);
  EXPECT_LT(s.actuator.y, 35.0);
}

TEST(PitchControlTest, ProportionalPlusIntegralInLinearRange) {
  const PitchControlParams p;
  const PitchControl dut(p);
  PitchControlState s = dut.SteadyState(10.0);
  const double e = 0.001;
  const double dt = 1e-3;
  for (int k = 0; k < 2000; ++k) dut.Step(s, e, dt);
  // β(t) = 10 + K_p·e + K_i·e·t. The 0.15° proportional jump is rate limited for its first
  // 25 ms, during which the integrator is held: at most K_i·e·0.025 s ≈ 0.001° short.
  const double expected = 10.0 + p.kp_deg_per_pu * e + p.ki_deg_per_pu_s * e * 2.0;
  EXPECT_NEAR(s.actuator.y, expected, 2e-3);
}

TEST(PitchControlTest, BadParametersThrowWithNameAndValue) {
  PitchControlParams p;
  p.rate_down_deg_per_s = 0.0;
  try {
    const PitchControl dut(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("rate_down_deg_per_s"));
    EXPECT_THAT(e.what(), HasSubstr("got 0"));
  }
  PitchControlParams q;
  q.pitch_max_deg = -5.0;
  try {
    q.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("pitch_max_deg"));
    EXPECT_THAT(e.what(), HasSubstr("-5"));
  }
}

}  // namespace
}  // namespace hpp
