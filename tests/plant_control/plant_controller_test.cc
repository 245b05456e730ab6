#include "core/plant_control/plant_controller.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/lti/discrete_system.h"
#include "core/lti/discretize.h"
#include "tests/plant_control/alloc_counter.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kTs = 0.1;
constexpr double kTau = 0.2;  // first-order test plant, tunable for 0.25 Hz / 150°

PlantControllerParams FirstOrderParams(CompensationStrategy s) {
  PlantControllerParams p;
  p.strategy = s;
  p.nominal_model = TransferFunction::FirstOrderLag(kTau);
  return p;
}

// Continuous first-order plant y' = (u − y)/τ under a zero-order hold (exact), plus an FC
// response d(t) = +2 MW from t = 10 s at the PoC meter: y_m = y + d.
struct SimResult {
  std::vector<double> t_s, y_m, r, d, u, y_d_hat;
};

SimResult SimulateFirstOrder(const PlantController& dut, double d_step_mw, double r0, double r1,
                             double t_ref_step_s, double t_end_s = 30.0) {
  PlantControllerState st;
  double y = r0;
  dut.Reset(st, y, r0);
  const double a = std::exp(-kTs / kTau);
  SimResult out;
  const int n = static_cast<int>(std::lround(t_end_s / kTs));
  for (int k = 0; k <= n; ++k) {
    const double t = k * kTs;
    const double d = t >= 10.0 - 1e-9 ? d_step_mw : 0.0;
    PlantControllerInput in;
    in.p_ref_mw = t >= t_ref_step_s - 1e-9 ? r1 : r0;
    in.y_m_mw = y + d;
    in.u_min_mw = -100.0;
    in.u_max_mw = 100.0;
    const PlantControllerOutput o = dut.Step(st, in);
    out.t_s.push_back(t);
    out.y_m.push_back(in.y_m_mw);
    out.r.push_back(in.p_ref_mw);
    out.d.push_back(d);
    out.u.push_back(o.u_mw);
    out.y_d_hat.push_back(o.y_d_hat_mw);
    y = a * y + (1.0 - a) * o.u_mw;
  }
  return out;
}

// Largest |y_m − r − d| for t >= t_from.
double MaxDeviationFromRPlusD(const SimResult& s, double t_from) {
  double m = 0.0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    if (s.t_s[i] >= t_from - 1e-9) m = std::max(m, std::abs(s.y_m[i] - s.r[i] - s.d[i]));
  }
  return m;
}

TEST(PlantControllerTest, StrategyNamesRoundTrip) {
  for (CompensationStrategy s : {CompensationStrategy::kFrob, CompensationStrategy::kOpenLoop,
                                 CompensationStrategy::kModelBased, CompensationStrategy::kNone}) {
    EXPECT_EQ(ParseCompensationStrategy(ToString(s)), s);
  }
  EXPECT_STREQ(ToString(CompensationStrategy::kOpenLoop), "open_loop");
  EXPECT_THAT([] { (void)ParseCompensationStrategy("frobb"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("frobb")));
}

TEST(PlantControllerTest, FrobKeepsTheFcResponse) {
  const PlantController dut(FirstOrderParams(CompensationStrategy::kFrob));
  const SimResult s = SimulateFirstOrder(dut, 2.0, 5.0, 5.0, 0.0, 60.0);
  // What the PoC loses of d over the whole transient is zero, in closed form: the integrator
  // sums r − (y_m − ŷ_d) and ends where it started (u → r), so Σ(y_m − r − ŷ_d)·T_s = 0; and
  // d − ŷ_d is d through 1 − Q_n = f_n sⁿ/B_n(s/ω_c), whose n ≥ 2 zeros at s = 0 make its step
  // response sum to 0 as well. Hence Σ(y_m − r − d)·T_s = 0. Without FROB it is −d/K_i
  // (NoCompensationCounteractsTheFcResponse).
  double lost_mws = 0.0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) lost_mws += (s.y_m[i] - s.r[i] - s.d[i]) * kTs;
  EXPECT_NEAR(lost_mws, 0.0, 1e-6);
  // The deviation is a transient of the filter: gone (below 1e-3 of d) well before the end.
  EXPECT_LT(MaxDeviationFromRPlusD(s, 30.0), 2e-3);
  // Exact steady state: ŷ_d → d, y_m − r → d.
  EXPECT_NEAR(s.y_d_hat.back(), 2.0, 1e-6);
  EXPECT_NEAR(s.y_m.back() - s.r.back(), 2.0, 1e-6);
}

TEST(PlantControllerTest, NoCompensationCounteractsTheFcResponse) {
  const PlantController dut(FirstOrderParams(CompensationStrategy::kNone));
  const SimResult s = SimulateFirstOrder(dut, 2.0, 5.0, 5.0, 0.0, 90.0);
  // The PI pulls the PoC back to the reference: the FC response is removed (the 150° margin
  // leaves a slow integral tail, time constant ≈ 6 s, hence the long run).
  EXPECT_NEAR(s.y_m.back(), s.r.back(), 1e-4);
  EXPECT_NEAR(s.u.back(), 5.0 - 2.0, 1e-4);
  // Already 20 s after the step more than 95 % of d is gone.
  EXPECT_LT(std::abs(s.y_m[300] - s.r[300]), 0.05 * 2.0);
  EXPECT_EQ(s.y_d_hat.back(), 0.0);
  // What the PoC kept of d, in closed form: the forward-Euler integrator I += K_i·(r − y_m)·T_s
  // ends d lower (u: 5 → 3 MW, the proportional part back at 0), so Σ(y_m − r)·T_s = d/K_i.
  double kept_mws = 0.0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) kept_mws += (s.y_m[i] - s.r[i]) * kTs;
  EXPECT_NEAR(kept_mws, 2.0 / dut.ki(), 1e-3);
}

TEST(PlantControllerTest, OpenLoopDeviationEqualsTheFcResponseExactly) {
  const PlantController dut(FirstOrderParams(CompensationStrategy::kOpenLoop));
  const SimResult s = SimulateFirstOrder(dut, 2.0, 5.0, 5.0, 0.0);
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    EXPECT_NEAR(s.y_m[i] - s.r[i], s.d[i], 1e-12) << s.t_s[i];
    EXPECT_DOUBLE_EQ(s.u[i], 5.0);
  }
}

TEST(PlantControllerTest, FrobTracksLikeNoneWhenThePlantEqualsTheModel) {
  // Plant simulated exactly as the FROB's model with kPreviousCommand: Tustin-discretised G_n
  // fed with u[k−1].
  PlantControllerParams pf = FirstOrderParams(CompensationStrategy::kFrob);
  pf.frob_input_timing = FrobInputTiming::kPreviousCommand;
  PlantControllerParams pn = FirstOrderParams(CompensationStrategy::kNone);
  pn.frob_input_timing = FrobInputTiming::kPreviousCommand;
  const PlantController frob(pf);
  const PlantController none(pn);
  const DiscreteSystem plant(Discretize(TransferFunction::FirstOrderLag(kTau), kTs,
                                        DiscretizationMethod::kTustin));
  std::vector<double> y_runs[2];
  const PlantController* duts[2] = {&frob, &none};
  for (int r = 0; r < 2; ++r) {
    PlantControllerState st;
    duts[r]->Reset(st, 0.0, 0.0);
    DiscreteSystemState px;
    plant.Reset(px);
    double u_prev = 0.0;
    for (int k = 0; k < 1000; ++k) {
      PlantControllerInput in;
      in.p_ref_mw = k >= 10 ? 5.0 : 0.0;
      in.y_m_mw = plant.Step(px, u_prev);
      in.u_min_mw = -100.0;
      in.u_max_mw = 100.0;
      const PlantControllerOutput o = duts[r]->Step(st, in);
      if (r == 0) {
        EXPECT_NEAR(o.frob_estimate_mw, 0.0, 1e-9) << k;
      }
      y_runs[r].push_back(in.y_m_mw);
      u_prev = o.u_mw;
    }
  }
  for (std::size_t k = 0; k < y_runs[0].size(); ++k) EXPECT_NEAR(y_runs[0][k], y_runs[1][k], 1e-9) << k;
  EXPECT_NEAR(y_runs[0].back(), 5.0, 1e-4);
}

// Largest |y_m,frob − y_m,none| over a 5 MW reference step at t = 1 s, continuous ZOH plant, d = 0.
double TrackingMismatch(FrobInputTiming timing) {
  PlantControllerParams pf = FirstOrderParams(CompensationStrategy::kFrob);
  pf.frob_input_timing = timing;
  PlantControllerParams pn = FirstOrderParams(CompensationStrategy::kNone);
  pn.frob_input_timing = timing;
  const SimResult a = SimulateFirstOrder(PlantController(pf), 0.0, 0.0, 5.0, 1.0);
  const SimResult b = SimulateFirstOrder(PlantController(pn), 0.0, 0.0, 5.0, 1.0);
  double max_diff = 0.0;
  for (std::size_t i = 0; i < a.y_m.size(); ++i) max_diff = std::max(max_diff, std::abs(a.y_m[i] - b.y_m[i]));
  return max_diff;
}

TEST(PlantControllerTest, FrobTrackingAgainstContinuousPlantIsCloseToNone) {
  // Continuous plant under ZOH: the FROB model is not exact here (sampling), so kFrob and
  // kNone differ during the step transient. Measured: 0.158 MW (held average, default) and
  // 0.404 MW (previous command) on the 5 MW step.
  const double held = TrackingMismatch(FrobInputTiming::kHeldAverage);
  const double prev = TrackingMismatch(FrobInputTiming::kPreviousCommand);
  EXPECT_LT(held, 0.04 * 5.0);
  EXPECT_GT(held, 0.0);
  EXPECT_LT(held, 0.5 * prev);  // the held-average timing halves the mismatch at least
  const PlantController dut(FirstOrderParams(CompensationStrategy::kFrob));
  const SimResult s = SimulateFirstOrder(dut, 0.0, 0.0, 5.0, 1.0, 90.0);
  EXPECT_NEAR(s.y_m.back(), 5.0, 1e-4);
}

TEST(PlantControllerTest, ModelBasedUsesTheGivenEstimate) {
  const PlantController dut(FirstOrderParams(CompensationStrategy::kModelBased));
  PlantControllerState st;
  dut.Reset(st, 5.0, 5.0);
  PlantControllerInput in;
  in.p_ref_mw = 5.0;
  in.y_m_mw = 7.0;
  in.y_d_model_mw = 2.0;
  in.u_min_mw = 0.0;
  in.u_max_mw = 100.0;
  const PlantControllerOutput o = dut.Step(st, in);
  EXPECT_DOUBLE_EQ(o.y_d_hat_mw, 2.0);
  EXPECT_DOUBLE_EQ(o.feedback_mw, 5.0);
  EXPECT_DOUBLE_EQ(o.error_mw, 0.0);
  EXPECT_DOUBLE_EQ(o.u_mw, 5.0);  // no error: the PI holds the command
  EXPECT_NE(o.frob_estimate_mw, 0.0);  // the FROB diagnostics still run
}

TEST(PlantControllerTest, AntiWindupLeavesTheAvailabilityLimitQuickly) {
  PlantControllerParams p = FirstOrderParams(CompensationStrategy::kNone);
  const PlantController dut(p);
  p.anti_windup = AntiWindup::kNone;
  const PlantController windup(p);
  int steps_to_leave[2] = {0, 0};
  const PlantController* duts[2] = {&dut, &windup};
  const double a = std::exp(-kTs / kTau);
  for (int r = 0; r < 2; ++r) {
    PlantControllerState st;
    duts[r]->Reset(st, 2.0, 2.0);
    double y = 2.0;
    bool left = false;
    for (int k = 0; k < 600 && !left; ++k) {
      PlantControllerInput in;
      in.p_ref_mw = k < 200 ? 5.0 : 2.0;  // 20 s above the 3 MW available, then back
      in.y_m_mw = y;
      in.u_min_mw = 0.0;
      in.u_max_mw = 3.0;
      const PlantControllerOutput o = duts[r]->Step(st, in);
      EXPECT_LE(o.u_mw, 3.0);
      if (k > 50 && k < 200) {
        EXPECT_TRUE(o.saturated);
        EXPECT_DOUBLE_EQ(o.u_mw, 3.0);
      }
      if (k >= 200 && o.u_mw < 3.0) {
        steps_to_leave[r] = k - 200;
        left = true;
      }
      y = a * y + (1.0 - a) * o.u_mw;
    }
    if (!left) steps_to_leave[r] = 1000;
  }
  EXPECT_LE(steps_to_leave[0], 1);        // clamping: leaves at once
  EXPECT_GT(steps_to_leave[1], 20);       // integrating through the limit: stuck > 2 s
}

TEST(PlantControllerTest, BumplessResetReturnsUNowOnTheFirstStep) {
  for (CompensationStrategy s : {CompensationStrategy::kFrob, CompensationStrategy::kNone,
                                 CompensationStrategy::kModelBased, CompensationStrategy::kOpenLoop}) {
    const PlantController dut(FirstOrderParams(s));
    PlantControllerState st;
    // Command 3.5 MW while the meter reads 4 MW (e.g. an FC response of 0.5 MW is running).
    dut.Reset(st, 4.0, s == CompensationStrategy::kOpenLoop ? 4.0 : 3.5, 0.5);
    PlantControllerInput in;
    in.p_ref_mw = 4.0;
    in.y_m_mw = 4.0;
    in.y_d_model_mw = 0.5;
    in.u_min_mw = 0.0;
    in.u_max_mw = 10.0;
    const PlantControllerOutput o = dut.Step(st, in);
    EXPECT_NEAR(o.u_mw, s == CompensationStrategy::kOpenLoop ? 4.0 : 3.5, 1e-12)
        << ToString(s);
    if (s == CompensationStrategy::kFrob) {
      EXPECT_NEAR(o.frob_estimate_mw, 0.5, 1e-12);
    }
  }
}

TEST(PlantControllerTest, ExplicitGainsAreUsedAndAutoTuneReportsResult) {
  PlantControllerParams p = FirstOrderParams(CompensationStrategy::kNone);
  const PlantController tuned(p);
  EXPECT_TRUE(tuned.tuning().feasible);
  EXPECT_DOUBLE_EQ(tuned.kp(), tuned.tuning().kp);
  EXPECT_DOUBLE_EQ(tuned.ki(), tuned.tuning().ki);
  p.auto_tune = false;
  p.kp = 0.5;
  p.ki = 2.0;
  const PlantController dut(p);
  EXPECT_DOUBLE_EQ(dut.kp(), 0.5);
  EXPECT_DOUBLE_EQ(dut.ki(), 2.0);
  // One step from rest with error 1: u = kp·1 + I (I = 0).
  PlantControllerState st;
  dut.Reset(st, 0.0, 0.0);
  PlantControllerInput in;
  in.p_ref_mw = 1.0;
  in.u_min_mw = -10.0;
  in.u_max_mw = 10.0;
  EXPECT_NEAR(dut.Step(st, in).u_mw, 0.5, 1e-12);
  EXPECT_NEAR(dut.Step(st, in).u_mw, 0.5 + 2.0 * kTs, 1e-12);  // y_m still 0
}

TEST(PlantControllerTest, StepDoesNotAllocate) {
  const PlantController dut(PlantControllerParams{});  // WT-free default: ESS model
  PlantControllerState st;
  dut.Reset(st, 1.0, 1.0);
  PlantControllerInput in;
  in.p_ref_mw = 2.0;
  in.y_m_mw = 1.0;
  in.u_max_mw = 10.0;
  const long before = plant_control_alloc::g_new_calls.load();
  for (int k = 0; k < 100; ++k) (void)dut.Step(st, in);
  EXPECT_EQ(plant_control_alloc::g_new_calls.load(), before);
}

TEST(PlantControllerTest, BuildsOnTheReducedModelOfEveryAssetKind) {
  for (AssetKind kind : {AssetKind::kWt, AssetKind::kPv, AssetKind::kEs}) {
    PlantControllerParams p;
    p.nominal_model = ReducedPlantModel(kind);
    const PlantController dut(p);
    EXPECT_TRUE(dut.tuning().feasible) << ToString(kind);
    // Steady state with no FC response: the FROB estimate is 0 and the command holds.
    PlantControllerState st;
    dut.Reset(st, 3.0, 3.0);
    PlantControllerInput in;
    in.p_ref_mw = 3.0;
    in.y_m_mw = 3.0;
    in.u_max_mw = 10.0;
    PlantControllerOutput o;
    for (int k = 0; k < 20; ++k) o = dut.Step(st, in);
    EXPECT_NEAR(o.frob_estimate_mw, 0.0, 1e-9) << ToString(kind);
    EXPECT_NEAR(o.u_mw, 3.0, 1e-9) << ToString(kind);
  }
}

TEST(PlantControllerTest, BadParametersThrowWithTheirNames) {
  PlantControllerParams p;
  p.period_s = -0.1;
  EXPECT_THAT([&] { PlantController dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("period_s")));
  p = {};
  p.frob_omega_c_rad_s = 40.0;  // above π/0.1
  EXPECT_THAT([&] { PlantController dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("omega_c")));
  p = {};
  p.auto_tune = false;
  p.kp = -1.0;
  EXPECT_THAT([&] { PlantController dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("kp")));
  p = {};
  p.nominal_model = TransferFunction::FirstOrderLag(2.0);  // 150° at 0.25 Hz infeasible
  EXPECT_THAT([&] { PlantController dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("auto_tune")));
}

}  // namespace
}  // namespace hpp
