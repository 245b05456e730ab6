#include "core/physics/wind/drive_train.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

// Mean angular frequency [rad/s] of θ(t) from its upward zero crossings over t_end_s.
double MeasureTwistFrequency(const DriveTrain& dut, DriveTrainState s, double dt_s,
                             double t_end_s) {
  std::vector<double> crossings;
  double prev = s.theta_rad;
  for (int k = 1; k <= static_cast<int>(t_end_s / dt_s); ++k) {
    dut.Step(s, 0.0, 0.0, dt_s);
    const double now = s.theta_rad;
    if (prev < 0.0 && now >= 0.0) {
      crossings.push_back((k - 1) * dt_s + dt_s * (-prev) / (now - prev));
    }
    prev = now;
  }
  if (crossings.size() < 3) return 0.0;
  const double period = (crossings.back() - crossings.front()) /
                        static_cast<double>(crossings.size() - 1);
  return 2.0 * std::numbers::pi / period;
}

TEST(DriveTrainTest, SteadyStateBalancesTorqueAndTwist) {
  const DriveTrain dut(DriveTrainParams{});
  const double torque_pu = 0.8;
  DriveTrainState s = dut.SteadyState(torque_pu, 0.9);
  EXPECT_DOUBLE_EQ(s.theta_rad, torque_pu / 500.0);
  for (int k = 0; k < 10000; ++k) dut.Step(s, torque_pu, torque_pu, 1e-3);
  EXPECT_NEAR(dut.ShaftTorquePu(s), torque_pu, 1e-9);
  EXPECT_NEAR(s.theta_rad, torque_pu / 500.0, 1e-12);
  EXPECT_NEAR(s.omega_wtr_pu, 0.9, 1e-9);
  EXPECT_NEAR(s.omega_gen_pu, 0.9, 1e-9);
}

TEST(DriveTrainTest, SettlesToTwistTorqueOverStiffnessAndConservesMomentum) {
  const DriveTrainParams p;
  const DriveTrain dut(p);
  DriveTrainState s;  // untwisted, both at 1 pu
  const double torque_pu = 0.6;
  const double momentum0 = 2 * p.h_wtr_s * s.omega_wtr_pu + 2 * p.h_gen_s * s.omega_gen_pu;
  for (int k = 0; k < 20000; ++k) {
    dut.Step(s, torque_pu, torque_pu, 1e-3);
    // Equal and opposite external torques: total angular momentum is constant.
    const double momentum = 2 * p.h_wtr_s * s.omega_wtr_pu + 2 * p.h_gen_s * s.omega_gen_pu;
    ASSERT_NEAR(momentum, momentum0, 1e-9);
  }
  EXPECT_NEAR(s.theta_rad, torque_pu / p.k_drt_pu_per_rad, 1e-7);
  EXPECT_NEAR(dut.ShaftTorquePu(s), torque_pu, 1e-5);
  EXPECT_NEAR(s.omega_wtr_pu, 1.0, 1e-6);
  EXPECT_NEAR(s.omega_gen_pu, 1.0, 1e-6);
}

TEST(DriveTrainTest, UndampedModeFrequencyMatchesClosedForm) {
  DriveTrainParams p;
  p.c_drt_pu = 0.0;
  const DriveTrain dut(p);
  // ω_n = sqrt(K·ω_base·(1/(2H_wtr) + 1/(2H_gen))), written out here independently.
  const double expected =
      std::sqrt(p.k_drt_pu_per_rad * p.omega_base_rad_s * (1.0 / 10.0 + 1.0 / 2.0));
  EXPECT_NEAR(dut.ModeFrequencyRadS(), expected, 1e-12);
  DriveTrainState s;
  s.theta_rad = 0.002;
  const double measured = MeasureTwistFrequency(dut, s, 1e-3, 5.0);
  std::printf("[measured] drive-train undamped mode %.3f rad/s (%.3f Hz), closed form %.3f\n",
              measured, measured / (2 * std::numbers::pi), expected);
  EXPECT_NEAR(measured / expected, 1.0, 0.01);
}

TEST(DriveTrainTest, DampedModeFrequencyAndDecayMatchClosedForm) {
  const DriveTrain dut(DriveTrainParams{});
  const double wn = dut.ModeFrequencyRadS();
  const double zeta = dut.ModeDampingRatio();
  EXPECT_NEAR(zeta, 15.0 * 0.6 / (2.0 * wn), 1e-12);
  DriveTrainState s;
  s.theta_rad = 0.002;
  const double measured = MeasureTwistFrequency(dut, s, 1e-3, 1.5);
  const double expected = wn * std::sqrt(1.0 - zeta * zeta);
  std::printf("[measured] drive-train damped mode %.3f rad/s, closed form %.3f (zeta %.3f)\n",
              measured, expected, zeta);
  EXPECT_NEAR(measured / expected, 1.0, 0.02);
  // Logarithmic decrement: successive maxima of θ shrink by e^{−2πζ/sqrt(1−ζ²)}.
  DriveTrainState d;
  d.theta_rad = 0.002;
  std::vector<double> maxima;
  double a = d.theta_rad;
  double b = a;
  for (int k = 0; k < 6000; ++k) {  // 0.6 s: two maxima after the initial one
    dut.Step(d, 0.0, 0.0, 1e-4);
    const double c = d.theta_rad;
    if (b > a && b >= c && b > 0.0) maxima.push_back(b);
    a = b;
    b = c;
  }
  ASSERT_GE(maxima.size(), 2u);
  const double expected_ratio = std::exp(-2.0 * std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(maxima[1] / maxima[0], expected_ratio, 0.02 * expected_ratio);
}

TEST(DriveTrainTest, UndampedEnergyIsConserved) {
  DriveTrainParams p;
  p.c_drt_pu = 0.0;
  const DriveTrain dut(p);
  DriveTrainState s;
  s.theta_rad = 0.003;
  s.omega_wtr_pu = 1.01;
  const double e0 = dut.EnergyPuS(s);
  for (int k = 0; k < 10000; ++k) {
    dut.Step(s, 0.0, 0.0, 1e-3);
    ASSERT_NEAR(dut.EnergyPuS(s) / e0, 1.0, 1e-5);
  }
}

TEST(DriveTrainTest, SpeedsNeverNegative) {
  const DriveTrain dut(DriveTrainParams{});
  DriveTrainState s = dut.SteadyState(0.1, 0.2);
  for (int k = 0; k < 5000; ++k) {
    dut.Step(s, -1.0, 2.0, 1e-3);  // strong braking on both masses
    ASSERT_GE(s.omega_wtr_pu, 0.0);
    ASSERT_GE(s.omega_gen_pu, 0.0);
  }
}

TEST(DriveTrainTest, BadParametersThrowWithNameAndValue) {
  DriveTrainParams p;
  p.h_gen_s = -1.0;
  try {
    const DriveTrain dut(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("h_gen_s"));
    EXPECT_THAT(e.what(), HasSubstr("-1"));
  }
  DriveTrainParams q;
  q.c_drt_pu = -0.5;
  EXPECT_THROW(q.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
