#include "core/physics/wind/wind_turbine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 1e-3;  // the asset's step

// Runs t_s at constant wind and order; checks limits and NaN at every step.
WindTurbineOutput RunChecked(const WindTurbine& dut, WindTurbineState& s, double v, double order_mw,
                      double t_s) {
  WindTurbineOutput o = dut.Output(s, v);
  for (int k = 0; k < static_cast<int>(std::lround(t_s / kDt)); ++k) {
    o = dut.Step(s, v, order_mw, kDt);
    EXPECT_TRUE(std::isfinite(o.p_mw) && std::isfinite(o.rotor_speed_pu) &&
                std::isfinite(o.pitch_deg) && std::isfinite(o.v_dc_pu));
    EXPECT_GE(o.p_mw, 0.0);
    EXPECT_GE(o.pitch_deg, 0.0);
    EXPECT_LE(o.pitch_deg, 35.0);
    EXPECT_GT(o.rotor_speed_pu, 0.5);
    EXPECT_LT(o.rotor_speed_pu, 1.15);  // a full load rejection overspeeds by ≈ 10 %
    if (::testing::Test::HasFailure()) break;
  }
  return o;
}

TEST(WindTurbineTest, AboveRatedWindDeliversRatedPower) {
  const WindTurbine dut(WindTurbineParams{});
  WindTurbineState s = dut.SteadyState(15.0, 3.5);
  const WindTurbineOutput o = RunChecked(dut, s, 15.0, 3.5, 20.0);
  EXPECT_NEAR(o.p_mw, 3.0, 3e-3);
  EXPECT_NEAR(o.p_available_mw, 3.0, 1e-12);
  EXPECT_NEAR(o.rotor_speed_pu, 1.0, 2e-3);
  EXPECT_GT(o.pitch_deg, 5.0);  // spilling the surplus of 15 m/s
  EXPECT_NEAR(o.v_dc_pu, 1.0, 1e-4);
}

TEST(WindTurbineTest, BelowRatedTracksOptimalSpeedWithZeroPitch) {
  const WindTurbine dut(WindTurbineParams{});
  const Aerodynamics& aero = dut.aerodynamics();
  const double v = 9.0;
  // Start off the optimum (10 % fast) and let the torque control pull it in.
  WindTurbineState s = dut.SteadyState(v, 3.0);
  s.drive_train.omega_wtr_pu *= 1.1;
  s.drive_train.omega_gen_pu *= 1.1;
  const WindTurbineOutput o = RunChecked(dut, s, v, 3.0, 60.0);
  const double omega_opt_pu = aero.OptimalRotorSpeedRadS(v) / aero.rated_rotor_speed_rad_s();
  EXPECT_NEAR(o.rotor_speed_pu, omega_opt_pu, 0.01 * omega_opt_pu);
  EXPECT_NEAR(o.p_mw, aero.AvailablePowerMw(v), 1e-3 * aero.AvailablePowerMw(v));
  EXPECT_DOUBLE_EQ(o.pitch_deg, 0.0);
}

TEST(WindTurbineTest, SteadyStateInitialisationIsAnEquilibrium) {
  const WindTurbine dut(WindTurbineParams{});
  for (double v : {9.0, 12.0, 15.0}) {
    for (double reserve_mw : {0.0, 0.3}) {
      const double order = dut.AvailablePowerMw(v) - reserve_mw + (reserve_mw == 0.0 ? 1.0 : 0.0);
      WindTurbineState s = dut.SteadyState(v, order);
      const WindTurbineOutput o0 = dut.Output(s, v);
      const WindTurbineOutput o = RunChecked(dut, s, v, order, 10.0);
      std::printf("[measured] v %.0f m/s reserve %.1f MW: p %.4f MW, speed %.4f pu, pitch %.3f deg\n",
                  v, reserve_mw, o.p_mw, o.rotor_speed_pu, o.pitch_deg);
      EXPECT_NEAR(o.p_mw, o0.p_mw, 1e-3) << v;
      EXPECT_NEAR(o.rotor_speed_pu, o0.rotor_speed_pu, 2e-3) << v;
      EXPECT_NEAR(o.pitch_deg, o0.pitch_deg, 0.05) << v;
    }
  }
}

TEST(WindTurbineTest, DeratedDeliversAvailableMinusReserveAndSpills) {
  const WindTurbine dut(WindTurbineParams{});
  for (double v : {9.0, 15.0}) {
    const double p_avail = dut.AvailablePowerMw(v);
    const double order = p_avail - 0.3;
    WindTurbineState s = dut.SteadyState(v, 3.5);  // free operation first
    const double free_speed = s.drive_train.omega_wtr_pu;
    const WindTurbineOutput o = RunChecked(dut, s, v, order, 40.0);
    EXPECT_NEAR(o.p_mw, order, 2e-3 * order) << v;
    EXPECT_GT(o.pitch_deg, 1.0) << v;  // the pitch spills the reserve
    // The rotor speeds up a little (to ω_ref), never far.
    EXPECT_GE(o.rotor_speed_pu, free_speed - 1e-3) << v;
    EXPECT_NEAR(o.rotor_speed_pu, dut.SpeedReferencePu(v), 2e-3) << v;
  }
}

TEST(WindTurbineTest, ReserveReleaseReaches90PercentWithinFfrRiseTime) {
  const WindTurbine dut(WindTurbineParams{});
  for (double v : {9.0, 15.0}) {
    const double p_avail = dut.AvailablePowerMw(v);
    const double derated = p_avail - 0.3;
    WindTurbineState s = dut.SteadyState(v, derated);
    const double p0 = dut.Output(s, v).p_mw;
    double t90 = -1.0;
    double prev_pitch = s.pitch.actuator.y;
    for (int k = 1; k <= 20000; ++k) {
      const WindTurbineOutput o = dut.Step(s, v, p_avail, kDt);
      ASSERT_TRUE(std::isfinite(o.p_mw));
      if (t90 < 0.0 && o.p_mw >= p0 + 0.9 * (p_avail - p0)) t90 = k * kDt;
      ASSERT_LE(o.p_mw, p_avail * (1.0 + 1e-3));
      ASSERT_GE(o.pitch_deg, 0.0);
      ASSERT_LE(o.pitch_deg, 35.0);
      ASSERT_LE(o.pitch_deg - prev_pitch, 6.0 * kDt + 1e-9);
      ASSERT_GE(o.pitch_deg - prev_pitch, -3.0 * kDt - 1e-9);
      ASSERT_GT(o.rotor_speed_pu, 0.5);
      ASSERT_LT(o.rotor_speed_pu, 1.1);
      prev_pitch = o.pitch_deg;
    }
    std::printf("[measured] reserve release at %.0f m/s (0.3 MW): 90 %% after %.3f s\n", v, t90);
    EXPECT_GT(t90, 0.0) << v;
    EXPECT_LT(t90, 1.0) << v;
    // After 20 s the turbine delivers the available power again (pitch back in).
    EXPECT_NEAR(dut.Output(s, v).p_mw, p_avail, 5e-3 * p_avail) << v;
  }
}

TEST(WindTurbineTest, OutputNeverNegativeAndNotAboveARisingOrder) {
  const WindTurbine dut(WindTurbineParams{});
  WindTurbineState s = dut.SteadyState(12.0, 0.0);
  double order = 0.0;
  for (int k = 0; k < 30000; ++k) {
    if (k % 3000 == 0) order = std::min(3.0, order + 0.3);  // staircase up
    const WindTurbineOutput o = dut.Step(s, 12.0, order, kDt);
    ASSERT_GE(o.p_mw, 0.0);
    ASSERT_LE(o.p_mw, order + 1e-6);
  }
  const WindTurbineOutput zero = RunChecked(dut, s, 12.0, 0.0, 5.0);
  EXPECT_NEAR(zero.p_mw, 0.0, 1e-6);
  const WindTurbineOutput neg = RunChecked(dut, s, 12.0, -1.0, 1.0);
  EXPECT_GE(neg.p_mw, 0.0);
}

TEST(WindTurbineTest, LowerBoundConverterStableInTheTurbineAtOneMillisecond) {
  WindTurbineParams p;
  p.converter = WtConverterParams::LowerBound();
  const WindTurbine dut(p);
  WindTurbineState s = dut.SteadyState(10.0, 1.5);
  const WindTurbineOutput o = RunChecked(dut, s, 10.0, 1.8, 10.0);
  EXPECT_NEAR(o.p_mw, 1.8, 2e-3);
}

TEST(WindTurbineTest, WindSeriesDrivesAvailablePower) {
  const WindTurbine dut(WindTurbineParams{});
  const WindSpeedSeries wind({{0.0, 9.0}, {10.0, 9.0}, {20.0, 13.0}});
  EXPECT_DOUBLE_EQ(wind.At(-1.0), 9.0);
  EXPECT_DOUBLE_EQ(wind.At(15.0), 11.0);
  EXPECT_DOUBLE_EQ(wind.At(30.0), 13.0);
  WindTurbineState s = dut.SteadyState(9.0, 3.5);
  WindTurbineOutput o;
  for (int k = 1; k <= 40000; ++k) o = dut.Step(s, wind.At(k * kDt), 3.5, kDt);
  // 13 m/s for 20 s: rated within 0.5 % (the last 0.2 % of speed error is removed slowly
  // by the pitch integrator, and the torque law P = ω³ triples it in power).
  EXPECT_NEAR(o.p_mw, 3.0, 0.015);
  EXPECT_NEAR(o.rotor_speed_pu, 1.0, 5e-3);
  EXPECT_THROW(WindSpeedSeries({}), std::invalid_argument);
  EXPECT_THROW(WindSpeedSeries({{0.0, 5.0}, {0.0, 6.0}}), std::invalid_argument);
}

TEST(WindTurbineTest, GenericLagModelFollowsCubicThroughItsLag) {
  WindTurbineParams p;
  p.available_power_model = AvailablePowerModel::kGenericLag;
  p.generic_lag_s = 2.0;
  const WindTurbine dut(p);
  const double vr = dut.aerodynamics().rated_wind_m_s();
  WindTurbineState s = dut.SteadyState(0.5 * vr, 3.5);
  EXPECT_NEAR(dut.Output(s, 0.5 * vr).p_available_mw, 3.0 / 8.0, 1e-12);
  // Wind step to rated: available power rises as 3/8 + (3 − 3/8)(1 − e^{−t/2}).
  WindTurbineOutput o;
  for (int k = 0; k < 2000; ++k) o = dut.Step(s, vr, 3.5, kDt);
  EXPECT_NEAR(o.p_available_mw, 0.375 + 2.625 * (1.0 - std::exp(-1.0)), 1e-3);
  for (int k = 0; k < 20000; ++k) o = dut.Step(s, vr, 2.0, kDt);
  EXPECT_NEAR(o.p_mw, 2.0, 1e-3);  // the order is the lower limit now
}

TEST(WindTurbineTest, BadParametersThrowWithNameAndValue) {
  WindTurbineParams p;
  p.substep_s = 0.01;
  try {
    const WindTurbine dut(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("substep_s"));
    EXPECT_THAT(e.what(), HasSubstr("0.01"));
  }
  WindTurbineParams q;
  q.converter.kp_pc_msc = -0.1;
  try {
    const WindTurbine dut(q);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("kp_pc_msc"));
  }
}

}  // namespace
}  // namespace hpp
