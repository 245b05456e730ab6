#include "core/lti/pi_tuning.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;
using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// Independent evaluation of the loop L = (kp + ki/s) G(s) by direct complex arithmetic.
cd Loop(const TransferFunction& g, double kp, double ki, double w) {
  return (kp + ki / cd(0.0, w)) * g.FreqResponse(w);
}
// Phase margin: bisection on |L| = 1 between w_lo (|L| > 1) and w_hi (|L| < 1).
double IndependentPm(const TransferFunction& g, double kp, double ki) {
  double a = 1e-4, b = 1e4;
  for (int i = 0; i < 200; ++i) {
    const double m = std::sqrt(a * b);
    (std::abs(Loop(g, kp, ki, m)) > 1.0 ? a : b) = m;
  }
  return 180.0 + std::arg(Loop(g, kp, ki, a)) * 180.0 / kPi;  // arg in (−180, 180]
}
// First frequency (Hz) where |T| drops below 1/√2 (T(0) = 1 with integral action).
double IndependentBandwidthHz(const TransferFunction& g, double kp, double ki) {
  auto t = [&](double w) {
    const cd l = Loop(g, kp, ki, w);
    return std::abs(l / (1.0 + l));
  };
  double w = 1e-5;
  while (t(w * 1.01) >= 1.0 / std::sqrt(2.0)) w *= 1.01;
  double a = w, b = w * 1.01;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (a + b);
    (t(m) >= 1.0 / std::sqrt(2.0) ? a : b) = m;
  }
  return a / (2 * kPi);
}
double ClosedLoopMag(const TransferFunction& g, double kp, double ki, double w) {
  const cd l = Loop(g, kp, ki, w);
  return std::abs(l / (1.0 + l));
}

TEST(PiTuningTest, FirstOrderPlantWithNinetyDegreesHasClosedForm) {
  // For G = K/(τs + 1) and PM = 90°, the PI zero cancels the pole: Ki/Kp = 1/τ, L = Kp K/(τ s),
  // T = 1/(τ s/(Kp K) + 1), so the bandwidth is Kp K/τ: Kp = 2π f τ / K, Ki = 2π f / K.
  const double k = 2.0, tau = 0.1, f = 0.5;
  const PiTuningResult dut = TunePi(TransferFunction::FirstOrderLag(tau, k), {.bandwidth_hz = f, .phase_margin_deg = 90.0});
  ASSERT_TRUE(dut.feasible) << dut.message;
  EXPECT_NEAR(dut.kp, 2 * kPi * f * tau / k, 0.01 * 2 * kPi * f * tau / k);
  EXPECT_NEAR(dut.ki, 2 * kPi * f / k, 0.01 * 2 * kPi * f / k);
}

TEST(PiTuningTest, FeasibleTargetsMetOnFirstOrderPlant) {
  // PM 150° leaves the PI little phase (the loop must stay within −30° at crossover), so the
  // reachable closed-loop bandwidth of 1/(0.1s+1) is below 0.1 Hz; 0.05 Hz is feasible.
  const TransferFunction g = TransferFunction::FirstOrderLag(0.1);
  const PiTuningResult dut = TunePi(g, {.bandwidth_hz = 0.05, .phase_margin_deg = 150.0});
  ASSERT_TRUE(dut.feasible) << dut.message;
  EXPECT_NEAR(IndependentPm(g, dut.kp, dut.ki), 150.0, 1.5);
  EXPECT_NEAR(IndependentBandwidthHz(g, dut.kp, dut.ki), 0.05, 0.0005);
  EXPECT_GT(dut.kp, 0.0);
  EXPECT_GT(dut.ki, 0.0);
}

TEST(PiTuningTest, FeasibleTargetsMetOnSecondOrderPlant) {
  const TransferFunction g = TransferFunction::FirstOrderLag(0.01) * TransferFunction::FirstOrderLag(0.05);
  for (const PiTuningTargets targets : {PiTuningTargets{.bandwidth_hz = 0.1, .phase_margin_deg = 150.0},
                                        PiTuningTargets{.bandwidth_hz = 0.25, .phase_margin_deg = 120.0},
                                        PiTuningTargets{.bandwidth_hz = 5.0, .phase_margin_deg = 60.0}}) {
    const PiTuningResult dut = TunePi(g, targets);
    ASSERT_TRUE(dut.feasible) << dut.message;
    EXPECT_NEAR(IndependentPm(g, dut.kp, dut.ki), targets.phase_margin_deg, 0.01 * targets.phase_margin_deg);
    EXPECT_NEAR(IndependentBandwidthHz(g, dut.kp, dut.ki), targets.bandwidth_hz, 0.01 * targets.bandwidth_hz);
  }
}

TEST(PiTuningTest, DefaultTargetsAreUnreachableForPaperLikePlants) {
  // 0.25 Hz closed-loop −3 dB bandwidth with 150° phase margin cannot be had with a PI on
  // these plants (a brute-force search over (Kp, Ki) agrees); the tuner must say so, keep
  // the phase margin and return a pair below the target bandwidth.
  const TransferFunction lag01 = TransferFunction::FirstOrderLag(0.1);
  const TransferFunction two = TransferFunction::FirstOrderLag(0.01) * TransferFunction::FirstOrderLag(0.05);
  for (const TransferFunction& g : {lag01, two}) {
    const PiTuningResult dut = TunePi(g);
    EXPECT_FALSE(dut.feasible);
    EXPECT_THAT(dut.message, HasSubstr("kept the phase margin"));
    ASSERT_GT(dut.kp, 0.0);
    EXPECT_NEAR(IndependentPm(g, dut.kp, dut.ki), 150.0, 1.5);
    EXPECT_LT(IndependentBandwidthHz(g, dut.kp, dut.ki), 0.25);
  }
}

// In the crossover sense the paper's targets are reachable; check the loop independently:
// |C G| = 1 and 180° + arg(C G) = 150° at ω = 2π·0.25.
TEST(PiTuningTest, PaperTargetsMetAsCrossoverFrequency) {
  const TransferFunction g = TransferFunction::FirstOrderLag(0.2);
  PiTuningTargets targets;
  targets.definition = BandwidthDefinition::kCrossover;
  const PiTuningResult dut = TunePi(g, targets);
  ASSERT_TRUE(dut.feasible) << dut.message;
  const double w = 2.0 * std::numbers::pi * 0.25;
  const std::complex<double> l = MakePi(dut.kp, dut.ki).FreqResponse(w) * g.FreqResponse(w);
  EXPECT_NEAR(std::abs(l), 1.0, 1e-9);
  EXPECT_NEAR(180.0 + std::arg(l) * 180.0 / std::numbers::pi, 150.0, 1e-6);
  // Closed form for 1/(τs+1): φ_C = −30° + atan(ωτ); Kp = cos φ_C·|1 + jωτ|, Ki = Kp ω tan(−φ_C).
  const double phi_c = (-30.0 * std::numbers::pi / 180.0) + std::atan(w * 0.2);
  const double kp = std::cos(phi_c) * std::hypot(1.0, w * 0.2);
  EXPECT_NEAR(dut.kp, kp, 1e-9);
  EXPECT_NEAR(dut.ki, kp * w * std::tan(-phi_c), 1e-9);
  EXPECT_LT(dut.bandwidth_hz, 0.25);  // the -3 dB bandwidth of T lies below the crossover
}

TEST(PiTuningTest, UnreachableBandwidthIsFlagged) {
  // Three unit lags: the plant phase is above −30° only below ~0.18 rad/s, so with PM 150°
  // the bandwidth cannot reach 5 Hz.
  const TransferFunction lag = TransferFunction::FirstOrderLag(1.0);
  const TransferFunction g = lag * lag * lag;
  const PiTuningResult dut = TunePi(g, {.bandwidth_hz = 5.0, .phase_margin_deg = 150.0});
  EXPECT_FALSE(dut.feasible);
  EXPECT_THAT(dut.message, HasSubstr("unreachable"));
  EXPECT_THAT(dut.message, HasSubstr("kept the phase margin"));
  // The returned nearest pair still has the requested phase margin.
  ASSERT_GT(dut.kp, 0.0);
  EXPECT_NEAR(IndependentPm(g, dut.kp, dut.ki), 150.0, 1.5);
  EXPECT_LT(ClosedLoopMag(g, dut.kp, dut.ki, 2 * kPi * 5.0), 1.0 / std::sqrt(2.0));
}

TEST(PiTuningTest, UnreachablePhaseMarginIsFlagged) {
  // A negative-gain plant has phase ±180° at low frequency: no PI with positive gains fits.
  const PiTuningResult dut = TunePi(TransferFunction::FirstOrderLag(0.1, -1.0));
  EXPECT_FALSE(dut.feasible);
  EXPECT_THAT(dut.message, HasSubstr("unreachable"));
}

TEST(PiTuningTest, BadTargetsThrow) {
  const TransferFunction g = TransferFunction::FirstOrderLag(0.1);
  EXPECT_THAT([&] { (void)TunePi(g, {.bandwidth_hz = 0.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("bandwidth_hz")));
  EXPECT_THAT([&] { (void)TunePi(g, {.phase_margin_deg = 180.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("phase_margin_deg")));
}

}  // namespace
}  // namespace hpp
