#include "core/lti/discretize.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/lti/frob_filter.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;
using cd = std::complex<double>;

// Unit-step response at samples k = 0..n-1 by plain matrix recursion (independent of
// DiscreteSystem).
std::vector<double> StepResponse(const DiscreteStateSpace& sys, int n) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.order());
  std::vector<double> y;
  for (int k = 0; k < n; ++k) {
    y.push_back((sys.cd * x)(0, 0) + sys.dd(0, 0));
    x = sys.ad * x + sys.bd;
  }
  return y;
}

constexpr double kTau = 0.5;
const TransferFunction kLag = TransferFunction::FirstOrderLag(kTau);
constexpr double kWn = 4.0, kZeta = 0.3;
const TransferFunction kSecond(Polynomial({kWn * kWn}), Polynomial({kWn * kWn, 2 * kZeta * kWn, 1.0}));

double LagStep(double t) { return 1.0 - std::exp(-t / kTau); }
double SecondStep(double t) {
  const double wd = kWn * std::sqrt(1 - kZeta * kZeta);
  return 1.0 - std::exp(-kZeta * kWn * t) * (std::cos(wd * t) + kZeta / std::sqrt(1 - kZeta * kZeta) * std::sin(wd * t));
}

TEST(DiscretizeTest, ZohStepResponsesAreExactAtSamples) {
  const double dt = 0.05;
  const auto lag = StepResponse(Discretize(kLag, dt, DiscretizationMethod::kZoh), 200);
  const auto second = StepResponse(Discretize(kSecond, dt, DiscretizationMethod::kZoh), 200);
  for (int k = 0; k < 200; ++k) {
    EXPECT_NEAR(lag[static_cast<std::size_t>(k)], LagStep(k * dt), 1e-9) << k;
    EXPECT_NEAR(second[static_cast<std::size_t>(k)], SecondStep(k * dt), 1e-9) << k;
  }
}

TEST(DiscretizeTest, TustinStepResponsesCloseForSmallStep) {
  // Bilinear map (trapezoidal rule): the sampled step u[k] = 1 (k >= 0) acts like a step
  // half a sample early, so y[k] is first-order close to y(kT) (error about T/2·y') and
  // second-order close to y(kT + T/2). For dt = tau/100 (and wn·dt = 0.008) we accept
  // 0.6·dt/tau (0.6·wn·dt) against y(kT) and 1e-4 ≈ (dt/tau)^2 against y(kT + T/2).
  const double dt = kTau / 100.0;
  const auto lag = StepResponse(Discretize(kLag, dt, DiscretizationMethod::kTustin), 500);
  for (int k = 0; k < 500; ++k) {
    const double y = lag[static_cast<std::size_t>(k)];
    EXPECT_LT(std::abs(y - LagStep(k * dt)), 0.6 * dt / kTau) << k;
    EXPECT_LT(std::abs(y - LagStep((k + 0.5) * dt)), 1e-4) << k;
  }
  const double dt2 = 0.002;
  const auto second = StepResponse(Discretize(kSecond, dt2, DiscretizationMethod::kTustin), 2000);
  for (int k = 0; k < 2000; ++k) {
    const double y = second[static_cast<std::size_t>(k)];
    EXPECT_LT(std::abs(y - SecondStep(k * dt2)), 0.6 * kWn * dt2) << k;
    EXPECT_LT(std::abs(y - SecondStep((k + 0.5) * dt2)), 1e-4) << k;
  }
}

TEST(DiscretizeTest, TustinIsExactBilinearSubstitution) {
  const double dt = 0.1;
  const auto dut = Discretize(kSecond * kLag, dt, DiscretizationMethod::kTustin);
  for (const cd z : {cd(0.5, 0.2), cd(-0.3, 0.9), cd(2.0, -1.0)}) {
    const cd s = 2.0 / dt * (z - 1.0) / (z + 1.0);
    EXPECT_LT(std::abs(dut.Eval(z) - (kSecond * kLag).Eval(s)), 1e-12 * std::abs((kSecond * kLag).Eval(s)));
  }
}

TEST(DiscretizeTest, TustinPrewarpMatchesAtPrewarpFrequency) {
  const double dt = 0.1, wp = 5.0;
  const auto warped = Discretize(kSecond, dt, DiscretizationMethod::kTustin, wp);
  const auto plain = Discretize(kSecond, dt, DiscretizationMethod::kTustin);
  const cd g = kSecond.FreqResponse(wp);
  EXPECT_NEAR(std::abs(warped.FreqResponse(wp)), std::abs(g), 1e-12 * std::abs(g));
  EXPECT_NEAR(std::arg(warped.FreqResponse(wp)), std::arg(g), 1e-12);
  // Without prewarp the same point is visibly off (frequency warping of the bilinear map).
  EXPECT_GT(std::abs(plain.FreqResponse(wp) - g), 1e-2 * std::abs(g));
}

TEST(DiscretizeTest, DiscretisedFrobFilterKeepsUnitDcGain) {
  const TransferFunction q3 = MakeFrobFilter(3, 20.0);
  for (auto m : {DiscretizationMethod::kZoh, DiscretizationMethod::kTustin}) {
    const auto dut = Discretize(q3, 0.1, m);
    EXPECT_NEAR(dut.Eval(1.0).real(), 1.0, 1e-12) << ToString(m);
    EXPECT_NEAR(dut.Eval(1.0).imag(), 0.0, 1e-12) << ToString(m);
  }
}

TEST(DiscretizeTest, BadArgumentsThrow) {
  EXPECT_THAT([] { (void)Discretize(kLag, 0.0, DiscretizationMethod::kZoh); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("dt_s")));
  // Prewarp at or above Nyquist (π/0.1 ≈ 31.4 rad/s).
  EXPECT_THAT([] { (void)Discretize(kLag, 0.1, DiscretizationMethod::kTustin, 40.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("prewarp_rad_s")));
  EXPECT_EQ(ParseDiscretizationMethod("zoh"), DiscretizationMethod::kZoh);
  EXPECT_EQ(ParseDiscretizationMethod(ToString(DiscretizationMethod::kTustin)), DiscretizationMethod::kTustin);
  EXPECT_THAT([] { (void)ParseDiscretizationMethod("euler"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("euler")));
}

}  // namespace
}  // namespace hpp
