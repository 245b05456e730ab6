#include "core/control/ffr_trapezoid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 0.01;

FfrTrapezoidParams Example() {
  FfrTrapezoidParams p;  // defaults: 50 Hz, DB 0.3 Hz, 1/5/5 s, rearm 900 s
  p.height_up_mw = 4.0;
  p.height_down_mw = 3.0;
  return p;
}

// Runs a constant frequency for `seconds`, returns the outputs of every step.
std::vector<double> RunConstant(const FfrTrapezoid& dut, FfrTrapezoidState& s, double f_hz,
                        double seconds) {
  std::vector<double> out;
  const int n = static_cast<int>(std::lround(seconds / kDt));
  for (int k = 0; k < n; ++k) out.push_back(dut.Step(s, f_hz, kDt));
  return out;
}

TEST(FfrTrapezoidTest, UnderFrequencyShapeRiseHoldFall) {
  const FfrTrapezoid dut(Example());
  FfrTrapezoidState s;
  EXPECT_EQ(dut.Step(s, 50.0, kDt), 0.0);
  EXPECT_EQ(s.phase, FfrPhase::kIdle);
  // Activation step: t = 0.
  EXPECT_NEAR(dut.Step(s, 49.6, kDt), 0.0, 1e-12);
  EXPECT_EQ(s.phase, FfrPhase::kRising);
  // Steps after activation: output n·dt/rise·H; full height within one dt of rise_s.
  const auto y = RunConstant(dut, s, 49.6, 12.0);  // y[i] at t = (i+1)·dt
  for (int i = 0; i < 98; ++i) EXPECT_NEAR(y[i], 4.0 * (i + 1) * kDt / 1.0, 1e-9) << i;
  int first_full = -1;
  for (int i = 0; i < static_cast<int>(y.size()); ++i) {
    if (y[i] >= 4.0 - 1e-9) { first_full = i; break; }
  }
  EXPECT_NEAR((first_full + 1) * kDt, 1.0, kDt + 1e-9);
  // Holding for duration_s: from t = 1 s to t = 6 s at full height.
  int hold_steps = 0;
  for (double v : y) hold_steps += (std::abs(v - 4.0) < 1e-9) ? 1 : 0;
  EXPECT_NEAR(hold_steps * kDt, 5.0, kDt + 1e-9);
  // Falling slope: height/fall_s per second = 0.8 MW/s → 0.008 MW per step.
  for (int i = 620; i < 1090; ++i) EXPECT_NEAR(y[i - 1] - y[i], 4.0 / 5.0 * kDt, 1e-9) << i;
  // Back to zero at t = 11 s and latched.
  EXPECT_NEAR(y[1150], 0.0, 1e-12);
  EXPECT_EQ(s.phase, FfrPhase::kLatched);
}

TEST(FfrTrapezoidTest, OverFrequencyGivesNegativeShape) {
  const FfrTrapezoid dut(Example());
  FfrTrapezoidState s;
  dut.Step(s, 50.31, kDt);
  const auto y = RunConstant(dut, s, 50.31, 12.0);
  double min_y = 0.0;
  for (double v : y) {
    EXPECT_LE(v, 0.0);
    min_y = std::min(min_y, v);
  }
  EXPECT_NEAR(min_y, -3.0, 1e-9);
  EXPECT_NEAR(y[299], -3.0, 1e-9);  // holding at t = 3 s
}

TEST(FfrTrapezoidTest, NeverFiresInsideDeadband) {
  const FfrTrapezoid dut(Example());
  FfrTrapezoidState s;
  for (int k = 0; k <= 600; ++k) {
    const double f = std::min(49.7 + 0.6 * k / 600.0, 50.3);  // sweep the closed band
    EXPECT_EQ(dut.Step(s, f, kDt), 0.0) << f;
  }
  EXPECT_EQ(dut.Step(s, 49.7, kDt), 0.0);
  EXPECT_EQ(dut.Step(s, 50.3, kDt), 0.0);
  EXPECT_EQ(s.phase, FfrPhase::kIdle);
}

TEST(FfrTrapezoidTest, OneShotPerEventSecondDipDuringLatchDoesNothing) {
  const FfrTrapezoid dut(Example());
  FfrTrapezoidState s;
  RunConstant(dut, s, 49.5, 12.0);  // full shot
  ASSERT_EQ(s.phase, FfrPhase::kLatched);
  RunConstant(dut, s, 50.0, 30.0);  // recovers
  const auto second = RunConstant(dut, s, 49.5, 20.0);  // new dip at t ≈ 42 s < 900 s
  for (double v : second) EXPECT_EQ(v, 0.0);
  // A crossing in the other direction during the shot is ignored too.
  FfrTrapezoidState t;
  RunConstant(dut, t, 49.5, 2.0);
  const auto other = RunConstant(dut, t, 50.5, 2.0);
  for (double v : other) EXPECT_GT(v, 0.0);
}

TEST(FfrTrapezoidTest, RearmsOnlyAfterRearmTimeAndBackInsideDeadband) {
  auto p = Example();
  p.rearm_s = 60.0;
  const FfrTrapezoid dut(p);
  FfrTrapezoidState s;
  dut.Step(s, 49.5, kDt);  // activation at t = 0
  RunConstant(dut, s, 49.5, 70.0);  // still below the band at 70 s: stays latched
  EXPECT_EQ(s.phase, FfrPhase::kLatched);
  RunConstant(dut, s, 50.0, 0.5);   // back inside after rearm_s → armed
  EXPECT_EQ(s.phase, FfrPhase::kIdle);
  EXPECT_NEAR(dut.Step(s, 49.5, kDt), 0.0, 1e-12);
  EXPECT_EQ(s.phase, FfrPhase::kRising);
  const auto y = RunConstant(dut, s, 49.5, 3.0);
  EXPECT_NEAR(y.back(), 4.0, 1e-9);

  // Inside the band but before rearm_s: not re-armed.
  FfrTrapezoidState u;
  dut.Step(u, 49.5, kDt);
  RunConstant(dut, u, 50.0, 59.0);  // t ≈ 59 s since activation
  EXPECT_EQ(u.phase, FfrPhase::kLatched);
  RunConstant(dut, u, 50.0, 1.5);   // passes 60 s
  EXPECT_EQ(u.phase, FfrPhase::kIdle);
}

TEST(FfrTrapezoidTest, ZeroRiseGivesFullHeightOnActivationStep) {
  auto p = Example();
  p.rise_s = 0.0;
  const FfrTrapezoid dut(p);
  FfrTrapezoidState s;
  EXPECT_DOUBLE_EQ(dut.Step(s, 49.0, kDt), 4.0);
  EXPECT_EQ(s.phase, FfrPhase::kHolding);
}

TEST(FfrTrapezoidTest, InvalidParamsThrowNamingParameterAndValue) {
  struct Case {
    void (*set)(FfrTrapezoidParams&);
    const char* name;
    const char* value;
  };
  const Case cases[] = {
      {[](FfrTrapezoidParams& p) { p.deadband_hz = 50.0; }, "deadband_hz", "50"},
      {[](FfrTrapezoidParams& p) { p.rise_s = -1.0; }, "rise_s", "-1"},
      {[](FfrTrapezoidParams& p) { p.duration_s = -5.0; }, "duration_s", "-5"},
      {[](FfrTrapezoidParams& p) { p.fall_s = -0.5; }, "fall_s", "-0.5"},
      {[](FfrTrapezoidParams& p) { p.rearm_s = -900.0; }, "rearm_s", "-900"},
      {[](FfrTrapezoidParams& p) { p.height_up_mw = -4.0; }, "height_up_mw", "-4"},
      {[](FfrTrapezoidParams& p) { p.f_nominal_hz = 0.0; }, "f_nominal_hz", "0"},
  };
  for (const auto& c : cases) {
    auto p = Example();
    c.set(p);
    try {
      FfrTrapezoid dut(p);
      ADD_FAILURE() << "expected throw for " << c.name;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.name));
      EXPECT_THAT(e.what(), HasSubstr(c.value));
    }
  }
}

}  // namespace
}  // namespace hpp
