#include "analysis/loop_analysis.h"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/lti/frob_filter.h"
#include "core/lti/pi_tuning.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;
using Complex = std::complex<double>;
constexpr Complex kJ{0.0, 1.0};

// First-order plant 1/(τ s + 1) with a PI; G_pd = G (C_A1 = 1).
PlantLoop FirstOrderLoop(double tau_s, double kp, double ki) {
  PlantLoop loop;
  loop.g = TransferFunction::FirstOrderLag(tau_s);
  loop.g_n = loop.g;
  loop.c = MakePi(kp, ki);
  loop.g_pd = loop.g;
  return loop;
}

TEST(LoopAnalysis, MatchesClosedFormForFirstOrderPlantAndFirstOrderFilter) {
  const double tau = 0.2, kp = 0.8, ki = 4.0, wc = 20.0;
  const PlantLoop dut = FirstOrderLoop(tau, kp, ki);
  const TransferFunction q = FrobFilterOrNone(1, wc);
  for (double w : {0.05, 0.7, 3.0, 20.0, 150.0}) {
    const Complex s = kJ * w;
    const Complex g = 1.0 / (tau * s + 1.0);
    const Complex c = kp + ki / s;
    const Complex qv = 1.0 / (s / wc + 1.0);  // Q_1 = 1/(s/ω_c + 1)
    const Complex den = 1.0 + c * g;          // G_n = G
    const LoopPoint p = EvaluateLoop(dut, q, w);
    EXPECT_LT(std::abs(p.gyry - c * g / den), 1e-12) << w;
    EXPECT_LT(std::abs(p.gpdy - g * (1.0 + qv * c * g) / den), 1e-12) << w;
    EXPECT_LT(std::abs(p.gny + (1.0 - qv) * c * g / den), 1e-12) << w;
    EXPECT_LT(std::abs(p.l - (1.0 - qv) * c * g / (1.0 + qv * c * g)), 1e-12) << w;
  }
}

// With a mismatched model (G ≠ G_n) and measurement noise, solve the loop equations
//   u = C (r − fb), fb = (1 − Q) y_m + Q G_n u, y_m = y + n, y = G u + G_pd P_d
// for each input directly and compare with eqs. 10-12.
TEST(LoopAnalysis, MatchesLoopEquationsWithModelMismatch) {
  PlantLoop dut = FirstOrderLoop(0.2, 0.8, 4.0);
  dut.g = TransferFunction::FirstOrderLag(0.35, 1.1);  // true plant differs from G_n
  dut.g_pd = TransferFunction::FirstOrderLag(0.3);
  const TransferFunction q = FrobFilterOrNone(3, 15.0);
  for (double w : {0.1, 1.0, 8.0, 40.0}) {
    const Complex g = dut.g.FreqResponse(w), gn = dut.g_n.FreqResponse(w), c = dut.c.FreqResponse(w),
                  qv = q.FreqResponse(w), gpd = dut.g_pd.FreqResponse(w);
    // Eliminate u: u (1 + Q C G_n) = C r − C (1 − Q)(y + n); y = G u + G_pd P_d.
    // y (1 + Q C G_n + C (1 − Q) G) = G C r − G C (1 − Q) n + (1 + Q C G_n) G_pd P_d.
    const Complex a = 1.0 + qv * c * gn;
    auto solve_y = [&](Complex r, Complex n, Complex pd) {
      return (g * c * r - g * c * (1.0 - qv) * n + a * gpd * pd) / (a + c * (1.0 - qv) * g);
    };
    const LoopPoint p = EvaluateLoop(dut, q, w);
    EXPECT_LT(std::abs(p.gyry - solve_y(1.0, 0.0, 0.0)), 1e-12) << w;
    EXPECT_LT(std::abs(p.gny - solve_y(0.0, 1.0, 0.0)), 1e-12) << w;
    EXPECT_LT(std::abs(p.gpdy - solve_y(0.0, 0.0, 1.0)), 1e-12) << w;
  }
}

TEST(LoopAnalysis, NoFrobIsPlainFeedback) {
  const PlantLoop dut = FirstOrderLoop(0.2, 0.8, 4.0);
  const TransferFunction q0 = FrobFilterOrNone(0, 20.0);
  for (double w : {0.01, 1.0, 10.0}) {
    const Complex g = dut.g.FreqResponse(w), c = dut.c.FreqResponse(w);
    const LoopPoint p = EvaluateLoop(dut, q0, w);
    EXPECT_LT(std::abs(p.l - c * g), 1e-12);
    EXPECT_LT(std::abs(p.gpdy - g / (1.0 + c * g)), 1e-12);  // the PI rejects the FC response
    EXPECT_LT(std::abs(p.gny + c * g / (1.0 + c * g)), 1e-12);
  }
}

TEST(LoopAnalysis, FilterNearOneAcceptsFrequencyResponseAndRejectsNoise) {
  const PlantLoop dut = FirstOrderLoop(0.2, 0.8, 4.0);
  for (int n : {1, 2, 3}) {
    const TransferFunction q = FrobFilterOrNone(n, 1e6);  // Q ≈ 1 far below 1e6 rad/s
    for (double w : {0.01, 0.5, 5.0, 50.0}) {
      const LoopPoint p = EvaluateLoop(dut, q, w);
      EXPECT_NEAR(std::abs(p.gpdy), std::abs(dut.g_pd.FreqResponse(w)), 1e-3) << n << " " << w;
      EXPECT_LT(std::abs(p.gny), 1e-3) << n << " " << w;
    }
  }
}

TEST(LoopAnalysis, ClosedLoopCharacteristicDetectsInstability) {
  // G = G_n = 1/(s + 1), C = (s + 1)/s, no FROB: χ = (s + 1)(s (s + 1) + (s + 1)) = (s + 1)³.
  const PlantLoop dut = FirstOrderLoop(1.0, 1.0, 1.0);
  const StabilityResult ok = CheckClosedLoopStability(dut, FrobFilterOrNone(0, 1.0));
  EXPECT_TRUE(ok.stable);
  EXPECT_NEAR(ok.max_real_part, -1.0, 1e-4);  // triple root at −1 (loses digits)
  // C = −2: χ = (s + 1)(s (s + 1) − 2 s) = (s + 1) s (s − 1) has a root at +1.
  const PlantLoop bad = FirstOrderLoop(1.0, -2.0, 0.0);
  EXPECT_FALSE(CheckClosedLoopStability(bad, FrobFilterOrNone(0, 1.0)).stable);
  EXPECT_TRUE(CheckClosedLoopStability(dut, FrobFilterOrNone(3, 20.0)).stable);
}

TEST(LoopAnalysis, StateSpacePolesAreTheRootsOfTheCharacteristicPolynomial) {
  PlantLoop dut = FirstOrderLoop(0.2, 0.8, 4.0);
  dut.g = TransferFunction::FirstOrderLag(0.35, 1.1) * TransferFunction::FirstOrderLag(0.05);  // G ≠ G_n
  for (int n : {0, 1, 2}) {
    const TransferFunction q = FrobFilterOrNone(n, 15.0);
    const std::vector<Complex> poles = ClosedLoopPoles(dut, q);
    const std::vector<Complex> roots = ClosedLoopCharacteristic(dut, q).Roots();
    // Same multiset in a different order: every pole is near a root and every root near a pole
    // (both include the G_n poles, which the FROB structure leaves in the loop).
    for (const Complex& p : poles) {
      double best = 1e300;
      for (const Complex& r : roots) best = std::min(best, std::abs(p - r));
      EXPECT_LT(best, 1e-6 * (1.0 + std::abs(p))) << n << " pole " << p;
    }
    for (const Complex& r : roots) {
      double best = 1e300;
      for (const Complex& p : poles) best = std::min(best, std::abs(p - r));
      EXPECT_LT(best, 1e-6 * (1.0 + std::abs(r))) << n << " root " << r;
    }
  }
}

// Near-ideal loop: C G = 1/(τ_cl s) with a tiny τ_cl, so T = C G/(1 + C G) ≈ 1 and (G_n = G)
//   G_ny ≈ −(1 − Q_n),  G_Pdy/G_pd = 1 + G_ny ≈ Q_n.
// With x = ω/ω_c, |1 − Q_n|² = x^{2n}/(1 + x^{2n}): the −20 dB noise edge is x_n = (1/99)^{1/(2n)}.
PlantLoop IdealLoop() {
  const double tau = 0.2, tau_cl = 1e-5;
  return FirstOrderLoop(tau, tau / tau_cl, 1.0 / tau_cl);
}

TEST(Algorithm1, NoiseBandMatchesButterworthClosedForm) {
  const PlantLoop dut = IdealLoop();
  const double wc = 10.0;
  const std::vector<double> grid = LogSpace(1e-2, 1e2, 4001);  // ratio 1.0046 per point
  for (int n = 1; n <= 5; ++n) {
    const FrobMerit m = MeasureMerit(EvaluateLoop(dut, FrobFilterOrNone(n, wc), grid), n, 1.0, -20.0);
    const double edge = wc * std::pow(1.0 / 99.0, 1.0 / (2.0 * n));
    EXPECT_NEAR(m.noise_band_rad_s / edge, 1.0, 0.006) << n;
  }
}

// Closed-form edges for the ideal loop at ω_c = 10 rad/s (x = ω/ω_c):
//   noise (|1 − Q_n| <= 0.1):        x_n = (1/99)^{1/(2n)} = 0.1005, 0.3170, 0.4647, 0.5630, 0.6316
//   acceptance (|20 log |Q_n|| <= 1 dB, Butterworth Q_n peaks above 1 for n >= 2):
//                                    x = 0.5087, 0.3771, 0.5155, 0.7024, 0.8628
// (the acceptance values from |Q_n(jx)|² solved numerically offline; n = 1: x² = 10^0.1 − 1).
TEST(Algorithm1, StopsWhenTheAcceptanceBandWouldShrink) {
  Algorithm1Options o;
  o.omega_c_rad_s = 10.0;
  o.omega_rad_s = LogSpace(1e-2, 1e2, 801);
  const Algorithm1Result dut = RunAlgorithm1(IdealLoop(), o);
  EXPECT_EQ(dut.order, 1);  // n = 2: acceptance 5.09 -> 3.77 rad/s
  EXPECT_THAT(dut.reason, HasSubstr("acceptance band would shrink"));
  ASSERT_EQ(dut.merits.size(), 2u);
  EXPECT_NEAR(dut.merits[0].acceptance_band_rad_s / 5.087, 1.0, 0.015);
  EXPECT_NEAR(dut.merits[1].acceptance_band_rad_s / 3.771, 1.0, 0.015);
}

TEST(Algorithm1, GoesToThreeWhenTheGridSaturatesTheBands) {
  // Grid up to 3.5 rad/s: acceptance covers the grid for n = 1..3 (edges 5.09, 3.77, 5.15);
  // noise edges 1.005, 3.17, then 4.65 > 3.5 (saturated). n = 1 -> 2 -> 3 widen the noise band,
  // n = 4 changes nothing: expected n = 3.
  Algorithm1Options o;
  o.omega_c_rad_s = 10.0;
  o.omega_rad_s = LogSpace(1e-2, 3.5, 600);
  const Algorithm1Result dut = RunAlgorithm1(IdealLoop(), o);
  EXPECT_EQ(dut.order, 3);
  EXPECT_THAT(dut.reason, HasSubstr("neither band widens"));
  o.max_order = 2;
  const Algorithm1Result capped = RunAlgorithm1(IdealLoop(), o);
  EXPECT_EQ(capped.order, 2);
  EXPECT_THAT(capped.reason, HasSubstr("highest order"));
}

TEST(Algorithm1, TunesOmegaCUntilTheAcceptanceBandIsReached) {
  // |Q_1| >= −1 dB up to x = 0.509: an acceptance band of 8 rad/s needs ω_c >= 15.7 rad/s.
  Algorithm1Options o;
  o.omega_c_rad_s = 5.0;
  o.tune_omega_c = true;
  o.omega_c_max_rad_s = 100.0;
  o.fr_band_rad_s = 8.0;
  o.omega_rad_s = LogSpace(1e-2, 1e2, 801);
  const Algorithm1Result dut = RunAlgorithm1(IdealLoop(), o);
  EXPECT_GE(dut.omega_c_rad_s, 8.0 / 0.5088 * 0.99);
  EXPECT_LE(dut.omega_c_rad_s, 8.0 / 0.5088 * 1.25 * 1.01);
  EXPECT_GE(dut.merits.front().acceptance_band_rad_s, 8.0);
}

TEST(Algorithm1, RejectsBadOptions) {
  Algorithm1Options o;
  o.omega_rad_s = LogSpace(1e-2, 1e2, 10);
  o.omega_c_rad_s = -1.0;
  try {
    RunAlgorithm1(IdealLoop(), o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("omega_c_rad_s"));
    EXPECT_THAT(e.what(), HasSubstr("-1"));
  }
  o.omega_c_rad_s = 10.0;
  o.max_order = 7;
  EXPECT_THROW(
      {
        try {
          RunAlgorithm1(IdealLoop(), o);
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("max_order"));
          throw;
        }
      },
      std::invalid_argument);
}

TEST(DelayBound, EqualsTheMaximumOfTwoSineOverTheInterval) {
  // Brute force max over T of 2|sin(ωT/2)| = |e^{−jωT} − 1|.
  for (double w : {0.01, 0.3, 1.0, 1.5, 3.0, 10.0}) {
    for (auto [t1, t2] : {std::pair{0.0, 2.0}, std::pair{0.1, 0.2}, std::pair{0.5, 0.5}, std::pair{1.0, 1.3}}) {
      double brute = 0.0;
      for (int k = 0; k <= 20000; ++k) {
        const double t = t1 + (t2 - t1) * k / 20000.0;
        brute = std::max(brute, std::abs(std::exp(-kJ * w * t) - 1.0));
      }
      const double dut = DelayBound(w, t1, t2);
      EXPECT_NEAR(dut, brute, 1e-6) << w << " " << t1 << " " << t2;
      EXPECT_LE(dut, 2.0);
    }
  }
  // Beyond ω = π/T2 the whole range up to 2 is reached.
  EXPECT_DOUBLE_EQ(DelayBound(std::numbers::pi / 2.0 + 0.01, 0.0, 2.0), 2.0);
  EXPECT_THROW(DelayBound(1.0, 0.5, 0.1), std::invalid_argument);
}

TEST(RobustStability, LargeDelayWithoutFrobFailsAndWithFrobPasses) {
  // ESS-like plant with the paper's PI tuning (0.25 Hz crossover, 150°); without FROB L = C G
  // has |1 + 1/L| ≈ 2 cos(15°) < 2 = W2 at crossover for T up to 2 s: must fail.
  PlantLoop loop;
  loop.g = TransferFunction::FirstOrderLag(0.1) * TransferFunction::FirstOrderLag(0.03);
  loop.g_n = loop.g;
  loop.g_pd = TransferFunction::FirstOrderLag(0.03);
  PiTuningTargets t;
  t.bandwidth_hz = 0.25;
  t.phase_margin_deg = 150.0;
  t.definition = BandwidthDefinition::kCrossover;
  const PiTuningResult pi = TunePi(loop.g, t);
  ASSERT_TRUE(pi.feasible) << pi.message;
  loop.c = MakePi(pi.kp, pi.ki);
  const std::vector<double> grid = LogSpace(1e-3, 1e3, 600);
  std::vector<double> w2(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) w2[i] = DelayBound(grid[i], 0.0, 2.0);

  const LoopResponse none = EvaluateLoop(loop, FrobFilterOrNone(0, 20.0), grid);
  std::vector<Complex> l0;
  for (const LoopPoint& p : none.points) l0.push_back(p.l);
  const RobustCheck fail = CheckRobustStability(grid, w2, l0);
  EXPECT_FALSE(fail.pass);
  EXPECT_LT(fail.min_margin, 1.0);

  // Tiny delay without FROB: W2 ≈ ω·T2 is small where L is large: passes.
  std::vector<double> w2small(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) w2small[i] = DelayBound(grid[i], 0.0, 0.01);
  EXPECT_TRUE(CheckRobustStability(grid, w2small, l0).pass);

  // With FROB n = 3 the loop gain (1 − Q) C G/(1 + Q C G) is tiny: 2 s delay passes.
  const LoopResponse frob = EvaluateLoop(loop, FrobFilterOrNone(3, 20.0), grid);
  std::vector<Complex> l3;
  for (const LoopPoint& p : frob.points) l3.push_back(p.l);
  const RobustCheck pass = CheckRobustStability(grid, w2, l3);
  EXPECT_TRUE(pass.pass);
  EXPECT_GT(pass.min_margin_db, 0.0);
  EXPECT_THROW(CheckRobustStability(grid, w2, {}), std::invalid_argument);
}

TEST(RobustStability, MultiplicativeBoundOfAGainChange) {
  // G_k = k·G: |G_k/G − 1| = |k − 1| at every ω.
  const TransferFunction g = TransferFunction::FirstOrderLag(0.5);
  const std::vector<TransferFunction> set = {0.8 * g, 1.3 * g, 1.1 * g};
  const std::vector<double> grid = LogSpace(0.1, 100.0, 7);
  for (double w : MultiplicativeBound(set, g, grid)) EXPECT_NEAR(w, 0.3, 1e-12);
  for (double w : MultiplicativeBound(std::vector<TransferFunction>{}, g, grid)) EXPECT_EQ(w, 0.0);
  // Sampled form: |(1 + 0.5j)/1 − 1| = 0.5, |2/1 − 1| = 1.
  const std::vector<double> sampled = MultiplicativeBound({{Complex(1.0, 0.5), 2.0}, {1.0, Complex(1.0, 0.0)}}, {1.0, 1.0});
  ASSERT_EQ(sampled.size(), 2u);
  EXPECT_NEAR(sampled[0], 0.5, 1e-15);
  EXPECT_NEAR(sampled[1], 1.0, 1e-15);
  EXPECT_THROW(MultiplicativeBound({{1.0}}, {1.0, 1.0}), std::invalid_argument);
}

TEST(WtDeltaSets, CornersExcludeUnstableDcLoops) {
  WtDeltaOptions o;
  o.levels = 2;
  const WtDeltaSets dut = MakeWtDeltaSets(o);
  EXPECT_EQ(dut.total, 64);
  // δ4 ∈ {0.001, 0.099}, δ5/δ6 ∈ {0.1, 7.5/225 = 0.033, 22.5/75 = 0.3}: unstable iff δ4 = 0.099
  // and (δ5, δ6) = (7.5, 225): 1 of 2 δ4 values × 1 of 4 (δ5, δ6) pairs × 8 (δ1..δ3) = 8 sets.
  EXPECT_EQ(dut.unstable_excluded, 8);
  EXPECT_EQ(dut.sets.size(), 56u);
  for (const WtConverterParams& p : dut.sets) EXPECT_TRUE(WtConverter::DcLoopStable(p));
  ASSERT_EQ(dut.labels.size(), dut.sets.size());
  EXPECT_THAT(dut.labels.front(), HasSubstr("d4=0.001"));
  WtDeltaOptions b;
  b.bounds_only = true;
  const WtDeltaSets two = MakeWtDeltaSets(b);
  ASSERT_EQ(two.sets.size(), 2u);
  EXPECT_DOUBLE_EQ(two.sets[0].t_cc_gsc_s, 0.001);
  EXPECT_DOUBLE_EQ(two.sets[1].t_cc_gsc_s, 0.099);  // just inside the DC-loop stability boundary
  EXPECT_DOUBLE_EQ(two.sets[1].ki_vc_gsc, 225.0);
  o.delta4_max_s = 0.5;
  EXPECT_THROW(MakeWtDeltaSets(o), std::invalid_argument);
  o.delta4_max_s = 0.099;
  o.levels = 1;
  try {
    MakeWtDeltaSets(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("levels"));
  }
}

TEST(LoopAnalysis, DbIsTwentyLog10WithAFiniteFloor) {
  EXPECT_NEAR(Db(10.0), 20.0, 1e-12);
  EXPECT_NEAR(Db(0.1), -20.0, 1e-12);
  EXPECT_NEAR(Db(std::sqrt(2.0)), 10.0 * std::log10(2.0), 1e-12);
  EXPECT_EQ(Db(0.0), kDbFloor);     // log10(0) = -inf, floored
  EXPECT_EQ(Db(1e-30), kDbFloor);   // -600 dB, floored
  EXPECT_EQ(Db(std::numeric_limits<double>::infinity()), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace hpp
