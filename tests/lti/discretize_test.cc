#include "core/lti/discretize.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/lti/balance.h"
#include "core/lti/discrete_system.h"
#include "core/lti/frob_filter.h"
#include "core/plant_control/nominal_models.h"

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

// ---- Badly scaled companion realisations (issue #13 leftover: FROB order 5 on the WPP) ----

// Q_n(s) of frob_filter.h for any order, its Butterworth polynomial built from the poles
// (Π (x² + 2 sin((2m−1)π/(2n)) x + 1), times (x + 1) for odd n, x = s/ω_c) instead of
// ButterworthCoefficients' recurrence, so that order 6 (above kFrobMaxOrder) can be tested.
TransferFunction FrobFilterFromPoles(int order, double omega_c_rad_s) {
  const Polynomial x({0.0, 1.0 / omega_c_rad_s});
  Polynomial b = order % 2 == 1 ? x + Polynomial::Constant(1.0) : Polynomial::Constant(1.0);
  for (int m = 1; m <= order / 2; ++m) {
    const double c = 2.0 * std::sin((2 * m - 1) * std::numbers::pi / (2.0 * order));
    b = b * (x * x + c * x + Polynomial::Constant(1.0));
  }
  std::vector<double> num;
  for (int i = 0; i < order; ++i) num.push_back(b.coeff(static_cast<std::size_t>(i)));
  return TransferFunction(Polynomial(std::move(num)), b);
}

// Largest relative deviation of the Tustin result from the bilinear map of the continuous
// response, H_d(e^{jωT}) against H_c(j·k·tan(ωT/2)) with k = 2/T, at 40 log-spaced ω from
// 0.01 to 0.99 times π/T. H_c is q(jω')·g(jω'), the factors evaluated separately (not the product
// polynomial that Discretize realises).
double BilinearMismatch(const DiscreteStateSpace& dut, const TransferFunction& q, const TransferFunction& g) {
  const double nyquist_rad_s = std::numbers::pi / dut.dt_s;
  double worst = 0.0;
  for (double w : LogSpace(0.01 * nyquist_rad_s, 0.99 * nyquist_rad_s, 40)) {
    const double w_c = 2.0 / dut.dt_s * std::tan(w * dut.dt_s / 2.0);
    const cd hc = q.FreqResponse(w_c) * g.FreqResponse(w_c);
    worst = std::max(worst, std::abs(dut.FreqResponse(w) - hc) / std::abs(hc));
  }
  return worst;
}

// Worst mismatch measured with balancing over the cases below: 1.8e-11 (reduced WT model),
// 2.2e-10 (full WT model), 8.8e-11 (PV, ES). Without it (companion form, FullPivLU) the
// accepted cases were off by up to 5.7e-10, and Q_5·G_n,WT (like n = 1..6 with the full WT
// model, n = 5, 6 with ES, n = 6 with PV) was refused; forced past the test it was off by 3e5.
constexpr double kBilinearTol = 1e-9;

TEST(DiscretizeTest, WppFrobOrder5TimesWtModelBuildsAndMatchesBilinearMap) {
  // The WPP controller's FROB product of Algorithm 1's choice: Q_5 (ω_c = 20 rad/s) times
  // G_n,WT = C_A1·G_A,WT,red at T = 0.1 s. Its companion form has entries up to 3.2e10.
  const TransferFunction q = MakeFrobFilter(5, 20.0);
  const TransferFunction g = ReducedPlantModel(AssetKind::kWt);
  const DiscreteStateSpace dut = Discretize(q * g, 0.1, DiscretizationMethod::kTustin);
  EXPECT_EQ(dut.order(), 8);
  EXPECT_LT(BilinearMismatch(dut, q, g), kBilinearTol);
  // The runtime block builds and has its steady state (DC gain Q(0)·G(0) = 1).
  const DiscreteSystem sys(dut);
  ASSERT_TRUE(sys.has_steady_state());
  EXPECT_NEAR(sys.DcGain(), 1.0, 1e-12);
}

TEST(DiscretizeTest, FrobFilterFromPolesMatchesRecurrence) {
  // Validates the order-6 helper above against frob_filter.cc for the orders both cover.
  for (int n = kFrobMinOrder; n <= kFrobMaxOrder; ++n) {
    const TransferFunction a = FrobFilterFromPoles(n, 20.0), b = MakeFrobFilter(n, 20.0);
    for (int i = 0; i <= n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      EXPECT_NEAR(a.den().coeff(ui), b.den().coeff(ui), 1e-12 * std::abs(b.den().coeff(ui))) << n << " " << i;
    }
  }
}

TEST(DiscretizeTest, FrobOrders1To6TimesNominalModelsMatchBilinearMap) {
  struct Model {
    const char* name;
    TransferFunction g;
  };
  const std::vector<Model> models = {{"WT reduced (controller)", ReducedPlantModel(AssetKind::kWt)},
                                     {"WT full", NominalPlantModel(AssetKind::kWt)},
                                     {"PV", NominalPlantModel(AssetKind::kPv)},
                                     {"ES", NominalPlantModel(AssetKind::kEs)}};
  for (const Model& m : models) {
    for (int n = 1; n <= 6; ++n) {
      const TransferFunction q = FrobFilterFromPoles(n, 20.0);
      if (m.g.order() + n > DiscreteSystem::kMaxOrder) continue;
      const DiscreteStateSpace dut = Discretize(q * m.g, 0.1, DiscretizationMethod::kTustin);
      EXPECT_LT(BilinearMismatch(dut, q, m.g), kBilinearTol) << m.name << ", n = " << n;
      // With prewarp at ω_c the map is ω' = k_p·tan(ωT/2), k_p = ω_c / tan(ω_c T/2).
      const DiscreteStateSpace warped = Discretize(q * m.g, 0.1, DiscretizationMethod::kTustin, 20.0);
      EXPECT_LT(std::abs(warped.FreqResponse(20.0) - q.FreqResponse(20.0) * m.g.FreqResponse(20.0)),
                kBilinearTol * std::abs(q.FreqResponse(20.0) * m.g.FreqResponse(20.0)))
          << m.name << ", n = " << n << " (prewarp)";
      // Both ZOH and Tustin keep the DC gain Q(0)·G(0) = 1 (measured within 1e-14; the ZOH
      // exponential of the unbalanced companion form missed it by 8.5e-9 for the reduced WT
      // model at n = 4 and gave −0.047 for the full one at n = 5).
      for (auto method : {DiscretizationMethod::kTustin, DiscretizationMethod::kZoh}) {
        const DiscreteSystem sys(Discretize(q * m.g, 0.1, method));
        ASSERT_TRUE(sys.has_steady_state()) << m.name << ", n = " << n << " " << ToString(method);
        EXPECT_NEAR(sys.DcGain(), 1.0, 1e-12) << m.name << ", n = " << n << " " << ToString(method);
      }
    }
  }
}

TEST(DiscretizeTest, TustinRefusesEigenvalueAtK) {
  // 1/(s − 20) at T = 0.1: k·I − A = 0.
  const TransferFunction first(Polynomial({1.0}), Polynomial({-20.0, 1.0}));
  EXPECT_THAT([&] { (void)Discretize(first, 0.1, DiscretizationMethod::kTustin); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("Tustin undefined, A has an eigenvalue at k = 20.000000")));
  // (s − 20)(s + 5)(s² + 2s + 4) = s⁴ − 13s³ − 126s² − 260s − 400: integer coefficients, so the
  // companion form is exact and k·I − A exactly singular, among other well-separated poles.
  const TransferFunction fourth(Polynomial({1.0, 2.0}), Polynomial({-400.0, -260.0, -126.0, -13.0, 1.0}));
  EXPECT_THAT([&] { (void)Discretize(fourth, 0.1, DiscretizationMethod::kTustin); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("Tustin undefined, A has an eigenvalue at k = 20.000000")));
  // With prewarp at 10 rad/s, k = 10/tan(0.5) = 18.305: the pole there is refused, not 20.
  const double kp = 10.0 / std::tan(10.0 * 0.1 / 2.0);
  const TransferFunction warped(Polynomial({1.0}), Polynomial({-kp, 1.0}));
  EXPECT_THAT([&] { (void)Discretize(warped, 0.1, DiscretizationMethod::kTustin, 10.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("eigenvalue at k = 18.30")));
  EXPECT_NO_THROW((void)Discretize(warped, 0.1, DiscretizationMethod::kTustin));
  // ZOH has no such singularity.
  EXPECT_NO_THROW((void)Discretize(fourth, 0.1, DiscretizationMethod::kZoh));
}

TEST(DiscretizeTest, TustinAcceptsEigenvalueNearButNotAtK) {
  // λ = 20·(1 − 1e-6): defined, the pole maps to z = (k + λ)/(k − λ) ≈ 2e6 (no rank test
  // false alarm at a condition number of 1e6).
  const double lambda = 20.0 * (1.0 - 1e-6);
  const TransferFunction g(Polynomial({1.0}), Polynomial({-lambda, 1.0}));
  const DiscreteStateSpace dut = Discretize(g, 0.1, DiscretizationMethod::kTustin);
  const double z = (20.0 + lambda) / (20.0 - lambda);
  EXPECT_NEAR(dut.ad(0, 0), z, 1e-9 * z);
}

TEST(DiscretizeTest, StateSpaceInputKeepsCallerCoordinates) {
  // Discretize(StateSpace) balances internally and maps back exactly: the returned Ad, Bd act
  // on the caller's state. The companion form of Q_5·G_n,WT, discretised directly, equals its
  // balanced discretisation transformed back with the same powers of 2.
  const TransferFunction g = MakeFrobFilter(5, 20.0) * ReducedPlantModel(AssetKind::kWt);
  const StateSpace companion = ToStateSpace(g);
  const Eigen::VectorXd d = BalancingScale(companion);
  const DiscreteStateSpace direct = Discretize(companion, 0.1, DiscretizationMethod::kTustin);
  const DiscreteStateSpace balanced = Discretize(ScaleStates(companion, d), 0.1, DiscretizationMethod::kTustin);
  const Eigen::MatrixXd back = d.asDiagonal() * balanced.ad * d.cwiseInverse().asDiagonal();
  EXPECT_EQ(direct.ad, back);
  EXPECT_EQ(direct.bd, Eigen::MatrixXd(d.asDiagonal() * balanced.bd));
  EXPECT_EQ(direct.cd, companion.c);
}

}  // namespace
}  // namespace hpp
