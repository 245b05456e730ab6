#include "core/plant_control/hpp_controller.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/plant_control/alloc_counter.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kTs = 0.1;
constexpr std::size_t kW = static_cast<std::size_t>(PlantId::kWpp);
constexpr std::size_t kS = static_cast<std::size_t>(PlantId::kSpp);
constexpr std::size_t kE = static_cast<std::size_t>(PlantId::kEss);
// First-order "plants" (closed loops of the plant controllers), time constants in s.
constexpr std::array<double, kPlantCount> kTau = {1.0, 0.8, 0.5};

PlantCapabilities Capability() {
  PlantCapabilities c{};
  c[kW] = PowerCapability{20.0, 0.0};
  c[kS] = PowerCapability{10.0, 0.0};
  c[kE] = PowerCapability{10.0, 10.0};
  return c;
}

HppControllerParams FirstOrderParams(CompensationStrategy s) {
  HppControllerParams p;
  p.strategy = s;
  p.plant_models = {TransferFunction::FirstOrderLag(kTau[0]), TransferFunction::FirstOrderLag(kTau[1]),
                    TransferFunction::FirstOrderLag(kTau[2])};
  return p;
}

struct HppSim {
  std::vector<double> t_s, y_m, r, d, f_hz;
  std::vector<HppControllerOutput> out;
};

// HPPC + three first-order plants y_i = lag_i(P*_i + offset_i) + d_i (exact ZOH), PoC y_m = Σ y_i.
// d: +2 MW on the ESS from t = 10 s (its FC response); f: 49.8 Hz from t = 10 s if f_step.
HppSim Simulate(const HppController& dut, double d_ess_mw, bool f_step, double t_end_s) {
  HppSim sim;
  const double p_ref = 24.0;
  HppControllerInput in;
  in.p_hpp_ref_mw = p_ref;
  in.request_up = Reserve{1.0, 4.0, 0.0};
  in.request_down = Reserve{1.0, 4.0, 0.0};
  in.capability = Capability();
  // Start from the dispatch of the reference (steady state).
  const ReserveDispatcher disp(dut.params().dispatch);
  const HppDispatch d0 = disp.Dispatch(p_ref, in.request_up, in.request_down, in.capability, 0.0);
  std::array<double, kPlantCount> y{}, u0{};
  for (std::size_t i = 0; i < kPlantCount; ++i) y[i] = u0[i] = d0.plant[i].p_ref_mw;
  HppControllerState st;
  dut.Reset(st, y[0] + y[1] + y[2], u0);
  const int n = static_cast<int>(std::lround(t_end_s / kTs));
  for (int k = 0; k <= n; ++k) {
    const double t = k * kTs;
    const bool after = t >= 10.0 - 1e-9;
    const double d = after ? d_ess_mw : 0.0;
    in.y_m_mw = y[0] + y[1] + y[2] + d;
    in.f_hz = (f_step && after) ? 49.8 : 50.0;
    const HppControllerOutput o = dut.Step(st, in);
    sim.t_s.push_back(t);
    sim.y_m.push_back(in.y_m_mw);
    sim.r.push_back(o.r_mw);
    sim.d.push_back(d);
    sim.f_hz.push_back(in.f_hz);
    sim.out.push_back(o);
    for (std::size_t i = 0; i < kPlantCount; ++i) {
      const double a = std::exp(-kTs / kTau[i]);
      y[i] = a * y[i] + (1.0 - a) * (o.plant[i].p_ref_mw + o.plant[i].p_offset_mw);
    }
  }
  return sim;
}

// ∫ (y_m − r) dt over [t0, t1] (MWs).
double ResponseEnergy(const HppSim& s, double t0, double t1) {
  double e = 0.0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    if (s.t_s[i] >= t0 - 1e-9 && s.t_s[i] < t1 - 1e-9) e += (s.y_m[i] - s.r[i]) * kTs;
  }
  return e;
}

TEST(HppControllerTest, DefaultModelsHaveUnitDcGainAndTheHppcTunes) {
  const auto models = DefaultPlantClosedLoopModels();
  for (const auto& g : models) EXPECT_NEAR(g.DcGain(), 1.0, 1e-9);
  const PiTuningResult r = TunedHppGains(models[kE]);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_NEAR(r.crossover_rad_s, 2.0 * M_PI * 0.05, 1e-6);
  EXPECT_NEAR(r.phase_margin_deg, 150.0, 1e-3);
  const HppController dut(HppControllerParams{});
  EXPECT_DOUBLE_EQ(dut.kp(), r.kp);
  EXPECT_DOUBLE_EQ(dut.ki(), r.ki);
}

TEST(HppControllerTest, FrrRampsAtReserveOverFullActivationTimeAndClamps) {
  HppControllerParams p = FirstOrderParams(CompensationStrategy::kOpenLoop);
  const HppController dut(p);
  HppControllerState st;
  dut.Reset(st, 0.0, {0.0, 0.0, 0.0});
  HppControllerInput in;
  in.p_hpp_ref_mw = 20.0;
  in.request_up = Reserve{0.0, 0.0, 3.0};  // 3 MW FRR up reserve → 0.01 MW/s
  in.capability = Capability();
  in.p_frr_set_mw = 10.0;  // more than allocated: clamped to 3 MW
  in.agc_active = true;
  HppControllerOutput o;
  for (int k = 0; k < 1000; ++k) {
    o = dut.Step(st, in);
    const double expected = std::min(3.0, 0.01 * kTs * (k + 1));
    ASSERT_NEAR(o.p_frr_mw, expected, 1e-9) << k;
    ASSERT_NEAR(o.r_mw, 20.0 + expected, 1e-9);
  }
  for (int k = 0; k < 3000; ++k) o = dut.Step(st, in);
  EXPECT_NEAR(o.p_frr_mw, 3.0, 1e-12);  // clamp at the allocated FRR reserve
  // The activated FRR is served by the FRR holders (WPP first by default priority).
  EXPECT_NEAR(o.plant[kW].p_ref_mw, 20.0 - 3.0 + 3.0, 1e-6);
  // AGC off: back to 0 at the same rate.
  in.agc_active = false;
  for (int k = 0; k < 1000; ++k) o = dut.Step(st, in);
  EXPECT_NEAR(o.p_frr_mw, 2.0, 1e-9);
}

TEST(HppControllerTest, FrobKeepsThePlantFcResponseAtThePoc) {
  const HppController dut(FirstOrderParams(CompensationStrategy::kFrob));
  const HppSim s = Simulate(dut, 2.0, false, 300.0);
  // y_m − r → d: the HPPC leaves the ESS's FC response alone.
  EXPECT_NEAR(s.y_m.back() - s.r.back(), 2.0, 1e-4);
  EXPECT_NEAR(s.out.back().frob_estimate_mw, 2.0, 1e-4);
  // Nothing of d is lost over the transient, in closed form: the HPPC integrator sums
  // r − (y_m − ŷ_d) and ends where it started, and d − ŷ_d (d through 1 − Q_n, n ≥ 2 zeros at
  // s = 0) sums to 0 too, so Σ(y_m − r − d)·T_s = 0 (kNone: d/K_i, the next test).
  double lost_mws = 0.0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) lost_mws += (s.y_m[i] - s.r[i] - s.d[i]) * kTs;
  EXPECT_NEAR(lost_mws, 0.0, 1e-4);
}

TEST(HppControllerTest, NoCompensationRemovesThePlantFcResponse) {
  const HppController frob(FirstOrderParams(CompensationStrategy::kFrob));
  const HppController none(FirstOrderParams(CompensationStrategy::kNone));
  const HppSim a = Simulate(frob, 2.0, false, 300.0);
  const HppSim b = Simulate(none, 2.0, false, 300.0);
  EXPECT_NEAR(b.y_m.back(), b.r.back(), 1e-3);  // counteracted: back to the reference
  EXPECT_NEAR(b.out.back().plant[kE].p_ref_mw, a.out.back().plant[kE].p_ref_mw - 2.0, 1e-3);
  // Over the first 30 s after the event, kNone keeps much less of the response.
  const double e_frob = ResponseEnergy(a, 10.0, 40.0);
  const double e_none = ResponseEnergy(b, 10.0, 40.0);
  EXPECT_NEAR(e_frob, 2.0 * 30.0, 0.05 * 60.0);
  // kNone keeps d/K_i in all (closed form: the forward-Euler integrator must end d lower, so
  // K_i·Σ(y_m − r)·T_s = d), and no more within the first 30 s (its sensitivity step response
  // does not change sign at 150° phase margin). kFrob keeps d·30 s over the same window.
  const double kept_all = ResponseEnergy(b, 10.0, 300.0);
  EXPECT_NEAR(kept_all, 2.0 / none.ki(), 1e-3 * 2.0 / none.ki());
  EXPECT_LE(e_none, kept_all + 1e-9);
  EXPECT_LT(e_none, 0.5 * e_frob) << "d/K_i = " << 2.0 / none.ki() << " MWs against d·30 s = 60 MWs";
  // kFrob is within 2 % of the open-loop (strategy #1) response energy.
  const HppController open(FirstOrderParams(CompensationStrategy::kOpenLoop));
  const double e_open = ResponseEnergy(Simulate(open, 2.0, false, 60.0), 10.0, 40.0);
  EXPECT_NEAR(e_frob, e_open, 0.02 * e_open);
}

TEST(HppControllerTest, CentralizedOffsetsEqualTheDroopClosedForm) {
  HppControllerParams p = FirstOrderParams(CompensationStrategy::kFrob);
  p.centralized = true;
  p.centralized_fc.p_rated_mw = 40.0;
  p.centralized_fc.reserve_up = {1.0, 4.0, 0.0};
  p.centralized_fc.reserve_down = {1.0, 4.0, 0.0};
  // ESS holds at most 2.5 MW of FCR, the rest goes to the WPP: a non-trivial offset split.
  p.dispatch.up_priority[static_cast<std::size_t>(Product::kFcr)] = {{PlantId::kEss, 2.5}, {PlantId::kWpp}, {PlantId::kSpp}};
  const HppController dut(p);
  const HppSim s = Simulate(dut, 0.0, true, 300.0);
  // SPEC §6 droop, full activation at 49.5 Hz, DB 0.1: P_FCR = 4·(0.2 − 0.1)/(0.5 − 0.1) = 1 MW.
  const double p_fcr = 4.0 * (0.2 - 0.1) / 0.4;
  const HppControllerOutput& o = s.out.back();
  EXPECT_NEAR(o.p_fcr_central_mw, p_fcr, 1e-12);
  EXPECT_EQ(o.p_ffr_central_mw, 0.0);  // 49.8 Hz stays inside the FFR deadband
  double sum_off = 0.0, sum_fcr = 0.0;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    sum_off += o.plant[i].p_offset_mw;
    sum_fcr += o.plant[i].up.fcr_mw;
  }
  EXPECT_NEAR(sum_off, p_fcr, 1e-12);
  EXPECT_NEAR(o.plant[kE].up.fcr_mw, 2.5, 1e-9);
  EXPECT_NEAR(o.plant[kW].up.fcr_mw, 1.5, 1e-9);
  EXPECT_NEAR(o.plant[kE].p_offset_mw, p_fcr * 2.5 / 4.0, 1e-9);
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    EXPECT_NEAR(o.plant[i].p_offset_mw, p_fcr * o.plant[i].up.fcr_mw / sum_fcr, 1e-12) << i;
  }
  // The FROB excludes the offsets, so the HPPC does not counteract them: y_m − r → P_FCR.
  EXPECT_NEAR(s.y_m.back() - s.r.back(), p_fcr, 1e-4);
  // Before the event: no offsets.
  EXPECT_EQ(s.out[50].plant[kE].p_offset_mw, 0.0);
}

TEST(HppControllerTest, BumplessResetReturnsTheReferenceSum) {
  for (CompensationStrategy strat : {CompensationStrategy::kFrob, CompensationStrategy::kNone}) {
    const HppController dut(FirstOrderParams(strat));
    HppControllerState st;
    // Meter 24.5 MW (0.5 MW of FC response running) with references summing to 24 MW: with
    // r = y_m the first step returns the references' sum (kFrob: e = ŷ_d = 0.5; kNone: e = 0).
    dut.Reset(st, 24.5, {12.0, 6.0, 6.0});
    HppControllerInput in;
    in.p_hpp_ref_mw = 24.5;
    in.y_m_mw = 24.5;
    in.capability = Capability();
    const HppControllerOutput o = dut.Step(st, in);
    EXPECT_NEAR(o.u_hpp_mw, 24.0, 1e-12);
    if (strat == CompensationStrategy::kFrob) {
      EXPECT_NEAR(o.frob_estimate_mw, 0.5, 1e-12);
    }
  }
}

TEST(HppControllerTest, ShortfallLimitsThePiWithoutWindup) {
  const HppController dut(FirstOrderParams(CompensationStrategy::kNone));
  HppControllerState st;
  dut.Reset(st, 20.0, {10.0, 5.0, 5.0});
  HppControllerInput in;
  in.capability = Capability();  // 40 MW in all
  in.request_up = Reserve{0.0, 4.0, 0.0};
  in.p_hpp_ref_mw = 60.0;  // unreachable for 200 s
  in.y_m_mw = 20.0;
  HppControllerOutput o;
  for (int k = 0; k < 2000; ++k) {
    o = dut.Step(st, in);
    in.y_m_mw = o.plant[0].p_ref_mw + o.plant[1].p_ref_mw + o.plant[2].p_ref_mw;  // instant plants
  }
  EXPECT_TRUE(o.saturated);
  EXPECT_NEAR(o.shortfall_mw, 0.0, 1e-9);  // the PI output itself sits at what can be placed
  EXPECT_LE(o.u_hpp_mw, 40.0 - 4.0 + 1e-9);  // the 4 MW FCR reserve is kept
  // Reference back within reach: the output follows within a few steps (no wound-up integral).
  in.p_hpp_ref_mw = 20.0;
  int steps = 0;
  for (; steps < 100; ++steps) {
    o = dut.Step(st, in);
    in.y_m_mw = o.plant[0].p_ref_mw + o.plant[1].p_ref_mw + o.plant[2].p_ref_mw;
    if (o.u_hpp_mw < 35.0) break;
  }
  EXPECT_LT(steps, 3);
}

TEST(HppControllerTest, ModelBasedUsesTheGivenEstimate) {
  const HppController dut(FirstOrderParams(CompensationStrategy::kModelBased));
  HppControllerState st;
  dut.Reset(st, 24.0, {12.0, 6.0, 6.0});
  HppControllerInput in;
  in.p_hpp_ref_mw = 24.0;
  in.y_m_mw = 25.0;
  in.y_d_model_mw = 1.0;
  in.capability = Capability();
  const HppControllerOutput o = dut.Step(st, in);
  EXPECT_DOUBLE_EQ(o.y_d_hat_mw, 1.0);
  EXPECT_DOUBLE_EQ(o.error_mw, 0.0);
  EXPECT_NEAR(o.u_hpp_mw, 24.0, 1e-12);
}

TEST(HppControllerTest, StepDoesNotAllocate) {
  HppControllerParams p = FirstOrderParams(CompensationStrategy::kFrob);
  p.centralized = true;
  p.centralized_fc.reserve_up.fcr_mw = 2.0;
  const HppController dut(p);
  HppControllerState st;
  dut.Reset(st, 20.0, {10.0, 5.0, 5.0});
  HppControllerInput in;
  in.p_hpp_ref_mw = 22.0;
  in.request_up = Reserve{1.0, 2.0, 1.0};
  in.y_m_mw = 20.0;
  in.f_hz = 49.8;
  in.capability = Capability();
  (void)dut.Step(st, in);
  const long before = plant_control_alloc::g_new_calls.load();
  for (int k = 0; k < 100; ++k) (void)dut.Step(st, in);
  EXPECT_EQ(plant_control_alloc::g_new_calls.load(), before);
}

TEST(HppControllerTest, BadParametersThrowWithTheirNames) {
  HppControllerParams p = FirstOrderParams(CompensationStrategy::kFrob);
  p.frr_full_activation_s = 0.0;
  EXPECT_THAT([&] { HppController dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("frr_full_activation_s")));
  p = FirstOrderParams(CompensationStrategy::kFrob);
  p.period_s = -1.0;
  EXPECT_THAT([&] { HppController dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("period_s")));
  p = FirstOrderParams(CompensationStrategy::kFrob);
  p.auto_tune = false;
  p.ki = -0.1;
  EXPECT_THAT([&] { HppController dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("ki")));
  p = FirstOrderParams(CompensationStrategy::kFrob);
  p.centralized = true;
  p.centralized_fc.p_rated_mw = -5.0;
  EXPECT_THAT([&] { HppController dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("p_rated_mw")));
}

}  // namespace
}  // namespace hpp
