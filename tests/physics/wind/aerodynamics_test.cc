#include "core/physics/wind/aerodynamics.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

TEST(AerodynamicsTest, CpMaximumNearDocumentedOptimum) {
  const Aerodynamics dut(AerodynamicsParams{});
  // Header documents λ_opt ≈ 8.1 and Cp_max ≈ 0.48 for β = 0.
  EXPECT_NEAR(dut.optimal_tip_speed_ratio(), 8.1, 0.1);
  EXPECT_NEAR(dut.max_power_coefficient(), 0.48, 0.005);
  const double lo = dut.optimal_tip_speed_ratio();
  // A maximum: lower on both sides, and the slope vanishes there (central difference).
  EXPECT_LT(PowerCoefficient(lo - 1.0, 0.0), dut.max_power_coefficient());
  EXPECT_LT(PowerCoefficient(lo + 1.0, 0.0), dut.max_power_coefficient());
  const double slope = (PowerCoefficient(lo + 1e-4, 0.0) - PowerCoefficient(lo - 1e-4, 0.0)) / 2e-4;
  EXPECT_NEAR(slope, 0.0, 1e-4);
}

TEST(AerodynamicsTest, CpZeroForNonPositiveLambdaAndNeverNegative) {
  EXPECT_EQ(PowerCoefficient(0.0, 0.0), 0.0);
  EXPECT_EQ(PowerCoefficient(-3.0, 0.0), 0.0);
  // At λ = 30 the fit is negative (1/λ_i < 0): clamped to zero, no motoring.
  EXPECT_EQ(PowerCoefficient(30.0, 0.0), 0.0);
  for (double lambda = 0.5; lambda < 20.0; lambda += 0.5) {
    for (double beta = 0.0; beta <= 35.0; beta += 5.0) {
      EXPECT_GE(PowerCoefficient(lambda, beta), 0.0);
    }
  }
  const Aerodynamics dut(AerodynamicsParams{});
  EXPECT_EQ(dut.AeroPowerMw(0.0, 2.0, 0.0), 0.0);
  EXPECT_EQ(dut.AeroPowerMw(-5.0, 2.0, 0.0), 0.0);
  EXPECT_EQ(dut.AvailablePowerMw(-1.0), 0.0);
}

TEST(AerodynamicsTest, CpFallsWithPitch) {
  EXPECT_GT(PowerCoefficient(8.0, 0.0), PowerCoefficient(8.0, 5.0));
  EXPECT_GT(PowerCoefficient(8.0, 5.0), PowerCoefficient(8.0, 10.0));
  EXPECT_GT(PowerCoefficient(8.0, 10.0), PowerCoefficient(8.0, 20.0));
}

TEST(AerodynamicsTest, AvailablePowerIsRatedAtAndAboveRatedWind) {
  const Aerodynamics dut(AerodynamicsParams{});
  EXPECT_GT(dut.rated_wind_m_s(), 11.0);
  EXPECT_LT(dut.rated_wind_m_s(), 12.0);
  EXPECT_NEAR(dut.AvailablePowerMw(dut.rated_wind_m_s()), 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(dut.AvailablePowerMw(15.0), 3.0);
  EXPECT_DOUBLE_EQ(dut.AvailablePowerMw(25.0), 3.0);
  EXPECT_LT(dut.AvailablePowerMw(dut.rated_wind_m_s() - 0.1), 3.0);
  // Rated speed is where the optimal-tracking speed meets rated wind.
  EXPECT_NEAR(dut.OptimalRotorSpeedRadS(dut.rated_wind_m_s()), dut.rated_rotor_speed_rad_s(),
              1e-12);
}

TEST(AerodynamicsTest, AvailablePowerIsCubicBelowRated) {
  const AerodynamicsParams p;
  const Aerodynamics dut(p);
  const double v = 8.0;
  const double area = std::numbers::pi * p.rotor_radius_m * p.rotor_radius_m;
  const double expected_mw = 0.5 * p.air_density_kg_m3 * area * v * v * v *
                             dut.max_power_coefficient() * 1e-6;
  EXPECT_NEAR(dut.AvailablePowerMw(v), expected_mw, 1e-12);
  EXPECT_NEAR(dut.AvailablePowerMw(6.0) / dut.AvailablePowerMw(9.0), std::pow(6.0 / 9.0, 3),
              1e-12);
  // Running the rotor at the optimal speed extracts exactly the available power...
  EXPECT_NEAR(dut.AeroPowerMw(v, dut.OptimalRotorSpeedRadS(v), 0.0), dut.AvailablePowerMw(v),
              1e-9);
  // ...and any other speed extracts less.
  EXPECT_LT(dut.AeroPowerMw(v, 0.8 * dut.OptimalRotorSpeedRadS(v), 0.0),
            dut.AvailablePowerMw(v));
  EXPECT_LT(dut.AeroPowerMw(v, 1.2 * dut.OptimalRotorSpeedRadS(v), 0.0),
            dut.AvailablePowerMw(v));
}

TEST(AerodynamicsTest, GenericModelIsCubicAndCapped) {
  const Aerodynamics dut(AerodynamicsParams{});
  const double vr = dut.rated_wind_m_s();
  EXPECT_NEAR(dut.GenericAvailablePowerMw(0.5 * vr), 3.0 / 8.0, 1e-12);
  EXPECT_DOUBLE_EQ(dut.GenericAvailablePowerMw(vr), 3.0);
  EXPECT_DOUBLE_EQ(dut.GenericAvailablePowerMw(20.0), 3.0);
  EXPECT_EQ(dut.GenericAvailablePowerMw(0.0), 0.0);
}

TEST(AerodynamicsTest, BadParametersThrowWithNameAndValue) {
  AerodynamicsParams p;
  p.rotor_radius_m = -2.5;
  try {
    const Aerodynamics dut(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("rotor_radius_m"));
    EXPECT_THAT(e.what(), HasSubstr("-2.5"));
  }
  AerodynamicsParams q;
  q.air_density_kg_m3 = 0.0;
  EXPECT_THROW(q.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
