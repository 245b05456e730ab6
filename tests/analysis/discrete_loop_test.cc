// Sampled-data loop analysis (analysis/discrete_loop.h): closed forms of the ZOH plant with a
// delay, stability limits of discrete loops that are known exactly, the discrete loop against
// the PlantController as implemented, margins, and the MISO HPPC plant.

#include "analysis/discrete_loop.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "analysis/loop_analysis.h"
#include "core/lti/discrete_system.h"
#include "core/lti/pi_tuning.h"
#include "core/plant_control/nominal_models.h"
#include "core/plant_control/plant_controller.h"

namespace hpp {
namespace {

using Complex = std::complex<double>;

// 1/(τ s + 1) under ZOH at T with input delay f (0 <= f < T), closed form:
//   x[k+1] = Φ x[k] + Γ0 u[k] + Γ1 u[k−1],  Φ = e^{−T/τ},  Γ0 = 1 − e^{−(T−f)/τ},
//   Γ1 = e^{−(T−f)/τ} − Φ  ->  H(z) = (Γ0 z + Γ1) / (z (z − Φ)).
Complex LagClosedForm(double tau, double t, double f, Complex z) {
  const double phi = std::exp(-t / tau);
  const double g0 = 1.0 - std::exp(-(t - f) / tau);
  const double g1 = std::exp(-(t - f) / tau) - phi;
  return (g0 * z + g1) / (z * (z - phi));
}

TEST(ZohWithInputDelay, FirstOrderLagMatchesItsClosedForm) {
  const double tau = 0.3, t = 0.1;
  const TransferFunction g = TransferFunction::FirstOrderLag(tau);
  for (double w : {0.01, 0.5, 3.0, 20.0, 31.0}) {
    const Complex z = std::polar(1.0, w * t);
    // No delay: (1 − Φ)/(z − Φ).
    const double phi = std::exp(-t / tau);
    EXPECT_NEAR(std::abs(ZohWithInputDelay(g, t, 0.0).Eval(z) - (1.0 - phi) / (z - phi)), 0.0, 1e-12) << w;
    // Fractional delay 40 ms, and 1.4 periods (one more z^-1).
    EXPECT_NEAR(std::abs(ZohWithInputDelay(g, t, 0.04).Eval(z) - LagClosedForm(tau, t, 0.04, z)), 0.0, 1e-12) << w;
    EXPECT_NEAR(std::abs(ZohWithInputDelay(g, t, 0.14).Eval(z) - LagClosedForm(tau, t, 0.04, z) / z), 0.0, 1e-12)
        << w;
    // A whole period is exactly z^-1 times the plain ZOH model.
    EXPECT_NEAR(std::abs(ZohWithInputDelay(g, t, t).Eval(z) - (1.0 - phi) / (z - phi) / z), 0.0, 1e-12) << w;
  }
}

TEST(ZohWithInputDelay, StepResponseIsTheContinuousOneAtTheSamples) {
  const double tau = 0.25, t = 0.1, delay = 0.06;
  const DiscreteSystem sys(ZohWithInputDelay(TransferFunction::FirstOrderLag(tau, 2.0), t, delay));
  DiscreteSystemState st;
  for (int k = 0; k < 40; ++k) {
    const double y = sys.Step(st, 1.0);  // unit step at t = 0
    const double tk = k * t;
    const double expect = tk < delay ? 0.0 : 2.0 * (1.0 - std::exp(-(tk - delay) / tau));
    EXPECT_NEAR(y, expect, 1e-12) << "k = " << k;
  }
}

TEST(ZohWithInputDelay, RejectsBadArguments) {
  const TransferFunction g = TransferFunction::FirstOrderLag(0.1);
  EXPECT_THROW(ZohWithInputDelay(g, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ZohWithInputDelay(g, 0.1, -0.01), std::invalid_argument);
  EXPECT_THROW(ZohWithInputDelay(g, 0.1, std::nan("")), std::invalid_argument);
}

// Integrator plant 1/s with a proportional controller (no FROB, k_i = 0). With an input delay
// f in [0, T): x[k+1] = x[k] + (T − f) u[k] + f u[k−1], u = −k_p x, so
//   χ(z) = z² + (k_p (T − f) − 1) z + k_p f.
// f = 0: stable iff k_p T < 2; f = T (z² − z + k_p T): stable iff k_p T < 1; for 0 < f and
// k_p T < 2 the binding Jury condition is k_p f < 1.
DiscreteLoop IntegratorLoop(double kp, double t, double delay) {
  DiscreteLoop loop;
  loop.plant = ZohWithInputDelay(TransferFunction(Polynomial{1.0}, Polynomial{0.0, 1.0}), t, delay);
  loop.controller = MakeDiscreteController(kp, 0.0, t, 0, 20.0, {}, {}, DiscretizationMethod::kTustin, 0.0,
                                           FrobInputTiming::kHeldAverage);
  return loop;
}

TEST(DiscreteLoop, StabilityFlipsAtTheKnownGain) {
  const double t = 0.1;
  EXPECT_TRUE(CheckDiscreteStability(IntegratorLoop(0.99 * 2.0 / t, t, 0.0)).stable);
  EXPECT_FALSE(CheckDiscreteStability(IntegratorLoop(1.01 * 2.0 / t, t, 0.0)).stable);
  EXPECT_TRUE(CheckDiscreteStability(IntegratorLoop(0.99 / t, t, t)).stable);
  EXPECT_FALSE(CheckDiscreteStability(IntegratorLoop(1.01 / t, t, t)).stable);
  // On the boundary the spectral radius is 1.
  EXPECT_NEAR(CheckDiscreteStability(IntegratorLoop(1.0 / t, t, t)).max_abs_pole, 1.0, 1e-9);
  EXPECT_NEAR(CheckDiscreteStability(IntegratorLoop(2.0 / t, t, 0.0)).max_abs_pole, 1.0, 1e-9);
}

TEST(DiscreteLoop, StabilityFlipsAtTheKnownDelay) {
  // k_p = 15, T = 0.1: the critical fractional delay is 1/k_p = 66.7 ms.
  const double t = 0.1, kp = 15.0;
  EXPECT_TRUE(CheckDiscreteStability(IntegratorLoop(kp, t, 0.0)).stable);
  EXPECT_TRUE(CheckDiscreteStability(IntegratorLoop(kp, t, 0.065)).stable);
  EXPECT_FALSE(CheckDiscreteStability(IntegratorLoop(kp, t, 0.068)).stable);
  EXPECT_NEAR(CheckDiscreteStability(IntegratorLoop(kp, t, 1.0 / kp)).max_abs_pole, 1.0, 1e-9);
}

TEST(DiscreteLoop, FrequencyResponseMatchesTheClosedLoopStateSpace) {
  // G_yry(e^{jωT}) from the loop formulas equals the realised closed loop r -> y_m.
  const TransferFunction g = NominalPlantModel(AssetKind::kEs);
  const PiTuningResult pi = TunedPlantGains(g);
  DiscreteLoop loop;
  loop.plant = ZohWithInputDelay(g, 0.1, 0.06);
  loop.controller = MakeDiscreteController(pi.kp, pi.ki, 0.1, 3, 20.0, {g}, {1.0}, DiscretizationMethod::kTustin, 0.0,
                                           FrobInputTiming::kHeldAverage);
  const DiscreteStateSpace cl = DiscreteClosedLoop(loop);
  for (double w : {0.01, 0.3, 1.5, 8.0, 25.0}) {
    EXPECT_NEAR(std::abs(EvaluateDiscreteLoop(loop, w).gyry - cl.FreqResponse(w)), 0.0, 1e-9) << w;
  }
}

// The discrete loop model against the controller as implemented: PlantController (Tustin FROB,
// forward-Euler PI, the chosen FROB input timing) stepped at T on a continuous plant simulated in
// 1 ms ZOH sub-steps, whose command takes effect `delay` after it is computed; the meter sample
// y_m[k] is the plant output at kT. Its response to a reference step must be the closed-loop
// state space's (both exact for piecewise-constant inputs).
void ExpectControllerMatchesModel(CompensationStrategy strategy, FrobInputTiming timing, double delay) {
  const double t = 0.1, dt = 0.001;
  const TransferFunction g = NominalPlantModel(AssetKind::kEs);
  PlantControllerParams pp;
  pp.period_s = t;
  pp.strategy = strategy;
  pp.nominal_model = g;
  pp.frob_input_timing = timing;
  const PlantController ctrl(pp);
  const DiscreteSystem fine(Discretize(g, dt, DiscretizationMethod::kZoh));
  DiscreteSystemState xs;
  PlantControllerState cs;
  ctrl.Reset(cs, 0.0, 0.0);

  DiscreteLoop loop;
  loop.plant = ZohWithInputDelay(g, t, delay);
  loop.controller = MakeDiscreteController(ctrl.kp(), ctrl.ki(), t, strategy == CompensationStrategy::kFrob ? 3 : 0,
                                           20.0, {g}, {1.0}, DiscretizationMethod::kTustin, 0.0, timing);
  const DiscreteStateSpace model = DiscreteClosedLoop(loop);  // order > DiscreteSystem's 12: step by hand
  Eigen::VectorXd ms = Eigen::VectorXd::Zero(model.order());

  const int sub = static_cast<int>(std::lround(t / dt));
  const int lag = static_cast<int>(std::lround(delay / dt));
  std::vector<double> applied(static_cast<std::size_t>(lag), 0.0);  // commands in flight, 1 ms slots
  double y = 0.0;  // plant output at the current sample instant
  double max_err = 0.0, max_y = 0.0;
  for (int k = 0; k < 150; ++k) {
    PlantControllerInput in;
    in.p_ref_mw = 1.0;
    in.y_m_mw = y;
    in.u_min_mw = -1e9;
    in.u_max_mw = 1e9;
    const double u = ctrl.Step(cs, in).u_mw;
    const double y_model = (model.cd * ms)(0, 0);
    ms = model.ad * ms + model.bd * 1.0;
    max_err = std::max(max_err, std::abs(y - y_model));
    max_y = std::max(max_y, std::abs(y));
    for (int i = 0; i < sub; ++i) {
      applied.push_back(u);
      const double u_now = applied.front();
      applied.erase(applied.begin());
      fine.Step(xs, u_now);
    }
    y = fine.Output(xs, 0.0);
  }
  EXPECT_GT(max_y, 0.9);          // the step was followed
  EXPECT_LT(max_err, 1e-9 * max_y) << "strategy " << ToString(strategy) << " delay " << delay;
}

TEST(DiscreteLoop, MatchesThePlantControllerAsImplemented) {
  ExpectControllerMatchesModel(CompensationStrategy::kFrob, FrobInputTiming::kHeldAverage, 0.06);
  ExpectControllerMatchesModel(CompensationStrategy::kFrob, FrobInputTiming::kHeldAverage, 0.0);
  ExpectControllerMatchesModel(CompensationStrategy::kFrob, FrobInputTiming::kPreviousCommand, 0.13);
  ExpectControllerMatchesModel(CompensationStrategy::kNone, FrobInputTiming::kHeldAverage, 0.06);
}

TEST(LoopMargins, MatchTheClosedFormOfAnIntegratorWithDelay) {
  // L = ω_c/s · e^{−sτ}: crossover ω_c, PM = 90° − ω_c τ, phase crossover π/(2τ) with
  // GM = 20 log10(π/(2τ ω_c)).
  const double wc = 2.0, tau = 0.3;
  const std::vector<double> w = LogSpace(0.01, 100.0, 20000);
  std::vector<Complex> l;
  for (double x : w) l.push_back(wc / Complex(0.0, x) * std::exp(Complex(0.0, -x * tau)));
  const LoopMargins m = ComputeMargins(w, l);
  ASSERT_TRUE(m.has_gain_crossover);
  ASSERT_TRUE(m.has_phase_crossover);
  EXPECT_NEAR(m.crossover_rad_s, wc, 1e-3);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - wc * tau * 180.0 / std::numbers::pi, 0.01);
  EXPECT_NEAR(m.delay_margin_s, (std::numbers::pi / 2.0 - wc * tau) / wc, 1e-3);
  EXPECT_NEAR(m.phase_crossover_rad_s, std::numbers::pi / (2.0 * tau), 1e-2);
  EXPECT_NEAR(m.gain_margin_db, 20.0 * std::log10(std::numbers::pi / (2.0 * tau * wc)), 0.01);
}

// MISO HPPC plant: weights that select one plant, or split between identical plants, give the
// SISO loop; a zero-gain plant with a nonzero weight changes nothing in the frequency response.
TEST(HppcMiso, ReducesToSisoWhenOtherPlantsDoNotContribute) {
  const double t = 0.1;
  auto plant_loop = [&](AssetKind kind, double gain) {
    const TransferFunction g = gain * NominalPlantModel(kind);
    const PiTuningResult pi = TunedPlantGains(NominalPlantModel(kind));
    DiscreteLoop l;
    l.plant = ZohWithInputDelay(g, t, 0.06);
    l.controller = MakeDiscreteController(pi.kp, pi.ki, t, 3, 20.0, {NominalPlantModel(kind)}, {1.0},
                                          DiscretizationMethod::kTustin, 0.0, FrobInputTiming::kHeldAverage);
    return DiscreteClosedLoop(l);
  };
  const DiscreteStateSpace pv = plant_loop(AssetKind::kPv, 1.0), es = plant_loop(AssetKind::kEs, 1.0);
  const DiscreteStateSpace pv0 = plant_loop(AssetKind::kPv, 0.0);
  const DiscreteStateSpace siso = HppcDiscretePlant({es}, {1.0});
  const DiscreteStateSpace select = HppcDiscretePlant({pv, pv, es}, {0.0, 0.0, 1.0});
  const DiscreteStateSpace split = HppcDiscretePlant({es, es}, {0.5, 0.5});
  const DiscreteStateSpace zero_gain = HppcDiscretePlant({pv0, es}, {0.7, 1.0});
  const DiscreteStateSpace mixed = HppcDiscretePlant({pv, es}, {0.5, 0.5});
  double mixed_diff = 0.0;
  for (double w : {0.01, 0.2, 1.0, 5.0, 20.0}) {
    const Complex ref = siso.FreqResponse(w);
    EXPECT_NEAR(std::abs(select.FreqResponse(w) - ref), 0.0, 1e-12) << w;
    EXPECT_NEAR(std::abs(split.FreqResponse(w) - ref), 0.0, 1e-12) << w;
    EXPECT_NEAR(std::abs(zero_gain.FreqResponse(w) - ref), 0.0, 1e-12) << w;
    mixed_diff = std::max(mixed_diff, std::abs(mixed.FreqResponse(w) - ref));
    // One HPPC period to reach the plant: z^-1 T_ES.
    EXPECT_NEAR(std::abs(ref - es.FreqResponse(w) / std::polar(1.0, w * t)), 0.0, 1e-12) << w;
  }
  EXPECT_GT(mixed_diff, 1e-3);  // a real second plant does change it
  // Continuous counterpart.
  const TransferFunction a = NominalPlantModel(AssetKind::kPv), b = NominalPlantModel(AssetKind::kEs);
  for (double w : {0.01, 1.0, 10.0}) {
    EXPECT_NEAR(std::abs(WeightedSum({a, b}, {0.0, 1.0}).FreqResponse(w) - b.FreqResponse(w)), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(WeightedSum({b, b}, {0.25, 0.75}).FreqResponse(w) - b.FreqResponse(w)), 0.0, 1e-12);
  }
  EXPECT_THROW(WeightedSum({a, b}, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(HppcDiscretePlant({es}, {-1.0}), std::invalid_argument);
  EXPECT_THROW(HppcDiscretePlant({es}, {1.0, 1.0}), std::invalid_argument);
}

TEST(LockstepLoopDelay, IsThreeAssetHopsOfTheDefaultTiming) {
  EXPECT_NEAR(LockstepLoopDelay(0.01, 0.02), 0.06, 1e-12);
  EXPECT_NEAR(LockstepLoopDelay(0.02, 0.02), 0.06, 1e-12);
  EXPECT_NEAR(LockstepLoopDelay(0.01, 0.05), 0.15, 1e-12);
  EXPECT_THROW(LockstepLoopDelay(0.0, 0.02), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
