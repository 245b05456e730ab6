#include "core/physics/power_system.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr SimTime kStep = SimTime::FromMilliseconds(10);

PowerSystemParams WithLoadStepAtZero(double dp_pu) {
  PowerSystemParams p;
  p.events.push_back(PowerSystemEvent::LoadStep(kZeroTime, dp_pu));
  return p;
}

struct Nadir {
  double df_hz = 0.0;
  double t_s = 0.0;
};

// Runs with a constant HPP power until t_end_s, tracking the lowest Δf.
Nadir RunAndFindNadir(const PowerSystem& dut, PowerSystemState& state, double t_end_s,
                      double p_hpp_mw = 0.0) {
  Nadir n;
  while (state.t.seconds() < t_end_s - 1e-9) {
    const PowerSystemOutput out = dut.Step(state, PowerSystemInput{p_hpp_mw}, kStep);
    if (out.df_hz < n.df_hz) {
      n.df_hz = out.df_hz;
      n.t_s = state.t.seconds();
    }
  }
  return n;
}

PowerSystemOutput RunUntil(const PowerSystem& dut, PowerSystemState& state, double t_end_s,
                           double p_hpp_mw = 0.0) {
  PowerSystemOutput out = dut.Output(state, p_hpp_mw);
  while (state.t.seconds() < t_end_s - 1e-9) {
    out = dut.Step(state, PowerSystemInput{p_hpp_mw}, kStep);
  }
  return out;
}

// The SPEC's reference event: +0.05 pu load, no HPP. Expected nadir ≈ −0.49 Hz about 2.8 s
// after the step (brief/SPEC §5 "near 49.5 Hz"); tolerance 0.02 Hz and 0.3 s.
TEST(PowerSystemTest, LoadStepNadirNearSpecValue) {
  const PowerSystem dut(WithLoadStepAtZero(0.05));
  PowerSystemState state = dut.InitialState();
  const Nadir n = RunAndFindNadir(dut, state, 20.0);
  std::printf("measured nadir %.6f Hz at t = %.3f s\n", n.df_hz, n.t_s);
  EXPECT_NEAR(n.df_hz, -0.49, 0.02);
  EXPECT_NEAR(n.t_s, 2.8, 0.3);
}

TEST(PowerSystemTest, QuasiSteadyDeviationMatchesClosedForm) {
  const PowerSystem dut(WithLoadStepAtZero(0.05));
  PowerSystemState state = dut.InitialState();
  // The hydro transient-droop compensation settles slowly (see the next test), so wait 300 s.
  const PowerSystemOutput out = RunUntil(dut, state, 300.0);
  // −ΔP/(D + Σ c_i/R_i) = −0.05/(0.5 + 0.5/0.05 + 0.3/0.05) pu = −0.05/16.5·50 Hz.
  const double expected_hz = -0.05 / 16.5 * 50.0;
  std::printf("Δf at 300 s: %.9f Hz (closed form %.9f)\n", out.df_hz, expected_hz);
  EXPECT_NEAR(QuasiSteadyDeviationHz(dut.params(), 0.05), expected_hz, 1e-12);
  EXPECT_NEAR(out.df_hz, expected_hz, 1e-5);
  // Power balance in steady state: the governors and the load damping carry the step.
  const double damping_pu = -dut.params().damping_d_pu * out.df_pu;
  EXPECT_NEAR(out.p_mech_steam_pu + out.p_mech_hydro_pu + damping_pu, 0.05, 1e-5);
  // Each fleet gives share/R · |Δf| (own pu response of 1/R, scaled by its share).
  EXPECT_NEAR(out.p_mech_steam_pu, -0.5 / 0.05 * out.df_pu, 1e-5);
  EXPECT_NEAR(out.p_mech_hydro_pu, -0.3 / 0.05 * out.df_pu, 1e-5);
}

// After ~60 s Δf is within a few mHz of the quasi-steady value; what remains is the slow mode
// of the hydro transient droop (1+Tr·s)/(1+Ta·s), Ta = Rt/R·Tr = 38 s. With the fast dynamics
// settled, Δf ≈ −ΔP/(D + c_s/R + c_h/R·(1+Tr·s)/(1+Ta·s)), whose pole is at
// τ = ((D + c_s/R)·Ta + c_h/R·Tr)/(D + c_s/R + c_h/R) = (10.5·38 + 6·5)/16.5 = 26.0 s.
TEST(PowerSystemTest, SixtySecondsAfterStepIsNearQuasiSteadyAndSettlesWithSlowHydroMode) {
  const PowerSystem dut(WithLoadStepAtZero(0.05));
  PowerSystemState state = dut.InitialState();
  const double ss_hz = QuasiSteadyDeviationHz(dut.params(), 0.05);
  const double gap60 = RunUntil(dut, state, 60.0).df_hz - ss_hz;
  const double gap120 = RunUntil(dut, state, 120.0).df_hz - ss_hz;
  std::printf("Δf − Δf_ss at 60 s: %.6f Hz, at 120 s: %.6f Hz\n", gap60, gap120);
  EXPECT_LT(gap60, 0.0);  // approaches from below (still more deviation than in steady state)
  EXPECT_NEAR(gap60, 0.0, 0.006);
  const double tau_s = (10.5 * 38.0 + 6.0 * 5.0) / 16.5;
  EXPECT_NEAR(gap120 / gap60, std::exp(-60.0 / tau_s), 0.15 * std::exp(-60.0 / tau_s));  // faster modes add a little
}

TEST(PowerSystemTest, RocofAtStepIsLoadOverTwoH) {
  const PowerSystem dut(WithLoadStepAtZero(0.05));
  PowerSystemState state = dut.InitialState();
  // dt = 0 applies the event at t = 0 without integrating: RoCoF is exactly −ΔP/(2H)·f_n.
  const PowerSystemOutput at_step = dut.Step(state, PowerSystemInput{}, kZeroTime);
  EXPECT_NEAR(at_step.rocof_hz_per_s, -0.05 / (2.0 * 4.0) * 50.0, 1e-12);
  EXPECT_NEAR(at_step.rocof_hz_per_s, -0.3125, 1e-12);
  // 10 ms later the governors have barely moved: within 1 %.
  const PowerSystemOutput after = dut.Step(state, PowerSystemInput{}, kStep);
  EXPECT_NEAR(after.rocof_hz_per_s, -0.3125, 0.3125 * 0.01);
  // And Δf after 10 ms ≈ RoCoF·t.
  EXPECT_NEAR(after.df_hz, -0.3125 * 0.01, 0.3125 * 0.01 * 0.01);
}

TEST(PowerSystemTest, HppInjectionCancelsLoadStep) {
  const PowerSystem dut(WithLoadStepAtZero(0.05));
  const double p0_mw = 37.0;  // HPP pre-event output, part of the initial balance
  PowerSystemState state = dut.InitialState(p0_mw);
  // +0.05 pu on a 1000 MW base = +50 MW on top of the initial output.
  const Nadir n = RunAndFindNadir(dut, state, 30.0, p0_mw + 50.0);
  EXPECT_NEAR(n.df_hz, 0.0, 1e-12);
  const PowerSystemOutput out = dut.Output(state, p0_mw + 50.0);
  EXPECT_NEAR(out.p_hpp_pu, 0.05, 1e-15);
  EXPECT_NEAR(out.rocof_hz_per_s, 0.0, 1e-12);
}

TEST(PowerSystemTest, NoEventStaysAtNominal) {
  const PowerSystem dut{PowerSystemParams{}};
  PowerSystemState state = dut.InitialState(12.0);
  const PowerSystemOutput out = RunUntil(dut, state, 10.0, 12.0);
  EXPECT_EQ(out.f_hz, 50.0);
  EXPECT_EQ(out.p_mech_steam_pu, 0.0);
}

TEST(PowerSystemTest, AgcRestoresFrequencyAndTakesTheLoadByParticipation) {
  PowerSystemParams p = WithLoadStepAtZero(0.05);
  p.events.push_back(PowerSystemEvent::AgcOn(SimTime::FromWholeSeconds(30)));
  const PowerSystem dut(p);
  PowerSystemState state = dut.InitialState();
  PowerSystemOutput out = RunUntil(dut, state, 29.0);
  EXPECT_FALSE(out.agc_on);
  EXPECT_EQ(out.agc_dp_ref_pu, 0.0);  // off until switched on
  out = RunUntil(dut, state, 400.0);
  EXPECT_TRUE(out.agc_on);
  std::printf("AGC: Δf at 400 s %.3e Hz, ΔP_ref %.6f pu\n", out.df_hz, out.agc_dp_ref_pu);
  EXPECT_LT(std::abs(out.df_hz), 0.010);
  // At Δf = 0 the reference carries the whole load, split 0.5 : 0.3 (normalised).
  EXPECT_NEAR(out.agc_dp_ref_pu, 0.05, 1e-3);
  EXPECT_NEAR(out.p_mech_steam_pu, 0.05 * 0.5 / 0.8, 1e-3);
  EXPECT_NEAR(out.p_mech_hydro_pu, 0.05 * 0.3 / 0.8, 1e-3);
}

TEST(PowerSystemTest, AgcOffHoldsItsReference) {
  PowerSystemParams p = WithLoadStepAtZero(0.05);
  p.events.push_back(PowerSystemEvent::AgcOn(SimTime::FromWholeSeconds(10)));
  p.events.push_back(PowerSystemEvent::AgcOff(SimTime::FromWholeSeconds(40)));
  const PowerSystem dut(p);
  PowerSystemState state = dut.InitialState();
  const double held = RunUntil(dut, state, 40.0).agc_dp_ref_pu;
  EXPECT_GT(held, 0.0);
  const PowerSystemOutput out = RunUntil(dut, state, 60.0);
  EXPECT_FALSE(out.agc_on);
  EXPECT_EQ(out.agc_dp_ref_pu, held);
}

TEST(PowerSystemTest, HydroPenstockRespondsTheWrongWayFirst) {
  const PowerSystem dut(WithLoadStepAtZero(0.05));
  PowerSystemState state = dut.InitialState();
  const PowerSystemOutput early = RunUntil(dut, state, 0.5);
  EXPECT_LT(early.p_mech_hydro_pu, 0.0);  // gate opening first lowers the power (1 − Tw s)
  EXPECT_GT(early.p_mech_steam_pu, 0.0);
}

TEST(PowerSystemTest, PartialTripGivesClosedFormQuasiSteadyDeviation) {
  PowerSystemParams p;
  p.events.push_back(PowerSystemEvent::Trip(kZeroTime, GovernedUnit::kSteam, 0.1));
  const PowerSystem dut(p);
  PowerSystemState state = dut.InitialState();
  const PowerSystemOutput out = RunUntil(dut, state, 300.0);
  // Lost 10 % of the steam fleet at loading 0.8: 0.1·0.5·0.8 = 0.04 pu; remaining steam share
  // 0.45, so Δf = −0.04/(0.5 + 0.45/0.05 + 0.3/0.05).
  EXPECT_NEAR(out.lost_generation_pu, 0.04, 1e-15);
  EXPECT_NEAR(out.df_pu, -0.04 / 15.5, 1e-6);
  EXPECT_NEAR(state.steam_share, 0.45, 1e-15);
}

TEST(PowerSystemTest, EventTimeIndependentOfCallerStep) {
  PowerSystemParams p;
  p.events.push_back(PowerSystemEvent::LoadStep(SimTime::FromMicroseconds(5500), 0.05));
  const PowerSystem dut(p);
  PowerSystemState a = dut.InitialState();
  PowerSystemState b = dut.InitialState();
  dut.Step(a, PowerSystemInput{}, kStep);
  dut.Step(b, PowerSystemInput{}, SimTime::FromMicroseconds(5500));
  EXPECT_EQ(b.load_dp_pu, 0.05);  // an event at the end of a step acts at that step's end
  EXPECT_EQ(b.df_pu, 0.0);
  dut.Step(b, PowerSystemInput{}, SimTime::FromMicroseconds(4500));
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.df_pu, b.df_pu);  // same sub-step boundaries → bit-identical
  EXPECT_EQ(a.x_steam_gov, b.x_steam_gov);
  // Δf at 10 ms is the RoCoF over the 4.5 ms after the event (to first order).
  EXPECT_NEAR(a.df_pu * 50.0, -0.3125 * 0.0045, 0.3125 * 0.0045 * 0.01);
}

TEST(PowerSystemTest, SubstepConvergence) {
  PowerSystemParams coarse = WithLoadStepAtZero(0.05);
  PowerSystemParams fine = coarse;
  fine.max_substep_s = 1e-4;
  const PowerSystem dut_coarse(coarse);
  const PowerSystem dut_fine(fine);
  PowerSystemState sc = dut_coarse.InitialState();
  PowerSystemState sf = dut_fine.InitialState();
  const Nadir nc = RunAndFindNadir(dut_coarse, sc, 5.0);
  const Nadir nf = RunAndFindNadir(dut_fine, sf, 5.0);
  EXPECT_NEAR(nc.df_hz, nf.df_hz, 1e-9);  // RK4 at 1 ms is converged
}

TEST(PowerSystemTest, BadParametersThrowWithNameAndValue) {
  PowerSystemParams p;
  p.inertia_h_s = -2.5;
  try {
    PowerSystem dut(p);
    FAIL() << "expected throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("inertia_h_s"));
    EXPECT_THAT(e.what(), HasSubstr("-2.5"));
  }
  p = PowerSystemParams{};
  p.hydro_share = 0.6;
  EXPECT_THROW(PowerSystem{p}, std::invalid_argument);
  p = PowerSystemParams{};
  p.steam_droop_r_pu = 0.0;
  try {
    PowerSystem dut(p);
    FAIL() << "expected throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("steam_droop_r_pu"));
  }
  p = PowerSystemParams{};
  p.max_substep_s = 0.05;
  EXPECT_THROW(PowerSystem{p}, std::invalid_argument);
  p = PowerSystemParams{};
  p.events.push_back(PowerSystemEvent::Trip(kZeroTime, GovernedUnit::kHydro, 1.5));
  try {
    PowerSystem dut(p);
    FAIL() << "expected throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("trip_fraction"));
    EXPECT_THAT(e.what(), HasSubstr("1.5"));
  }
}

}  // namespace
}  // namespace hpp
