#include "core/control/first_order_lag.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hpp {
namespace {

using ::testing::HasSubstr;

// Step response y(t) = 1 − e^{−t/T} must hold at every sample instant for any dt.
void CheckStepResponse(double time_constant_s, double dt_s, int steps) {
  FirstOrderLagParams p;
  p.time_constant_s = time_constant_s;
  const FirstOrderLag dut(p);
  FirstOrderLagState s;
  for (int k = 1; k <= steps; ++k) {
    const double y = dut.Step(s, 1.0, dt_s);
    const double t_s = k * dt_s;
    EXPECT_NEAR(y, 1.0 - std::exp(-t_s / time_constant_s), 1e-12) << "k=" << k;
  }
}

TEST(FirstOrderLagTest, StepResponseExactWithDtTenthOfT) { CheckStepResponse(0.5, 0.05, 100); }

TEST(FirstOrderLagTest, StepResponseExactWithDtThreeT) { CheckStepResponse(0.5, 1.5, 10); }

TEST(FirstOrderLagTest, StableForHugeDtAndConvergesToInput) {
  const FirstOrderLag dut(FirstOrderLagParams{});  // T = 0.1 s
  FirstOrderLagState s{-3.0};
  EXPECT_NEAR(dut.Step(s, 7.0, 1000.0), 7.0, 1e-12);
  EXPECT_NEAR(dut.Step(s, 7.0, 1000.0), 7.0, 1e-12);
}

TEST(FirstOrderLagTest, OutputClampedToLimits) {
  FirstOrderLagParams p;
  p.time_constant_s = 1.0;
  p.y_min = -2.0;
  p.y_max = 0.5;
  const FirstOrderLag dut(p);
  FirstOrderLagState s;
  for (int k = 0; k < 200; ++k) {
    const double y = dut.Step(s, 10.0, 0.1);
    EXPECT_LE(y, 0.5);
  }
  EXPECT_DOUBLE_EQ(s.y, 0.5);
  // From the upper limit toward −10: first step is the exact lag from the clamped value.
  const double y = dut.Step(s, -10.0, 0.1);
  EXPECT_NEAR(y, 0.5 + (1.0 - std::exp(-0.1)) * (-10.0 - 0.5), 1e-12);
  for (int k = 0; k < 200; ++k) dut.Step(s, -10.0, 0.1);
  EXPECT_DOUBLE_EQ(s.y, -2.0);
}

TEST(FirstOrderLagTest, ZeroDtLeavesStateUnchanged) {
  const FirstOrderLag dut(FirstOrderLagParams{});
  FirstOrderLagState s{0.25};
  EXPECT_DOUBLE_EQ(dut.Step(s, 5.0, 0.0), 0.25);
  EXPECT_DOUBLE_EQ(dut.Alpha(0.0), 0.0);
}

TEST(FirstOrderLagTest, InvalidParamsThrowNamingParameterAndValue) {
  FirstOrderLagParams p;
  p.time_constant_s = -0.2;
  try {
    FirstOrderLag dut(p);
    FAIL() << "expected throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("time_constant_s"));
    EXPECT_THAT(e.what(), HasSubstr("-0.2"));
  }
  p.time_constant_s = 0.0;
  EXPECT_THROW(FirstOrderLag{p}, std::invalid_argument);
  p.time_constant_s = std::nan("");
  EXPECT_THROW(FirstOrderLag{p}, std::invalid_argument);

  FirstOrderLagParams q;
  q.y_min = 1.0;
  q.y_max = 0.0;
  try {
    FirstOrderLag dut(q);
    FAIL() << "expected throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("y_min"));
    EXPECT_THAT(e.what(), HasSubstr("y_max"));
  }
}

}  // namespace
}  // namespace hpp
