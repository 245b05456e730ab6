#include "core/lti/transfer_function.h"

#include <algorithm>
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

double RelErr(cd a, cd b) { return std::abs(a - b) / std::max(1e-300, std::abs(b)); }

const TransferFunction kG1(Polynomial({2.0, 1.0}), Polynomial({1.0, 3.0, 2.0}));  // (s+2)/(2s²+3s+1)
const TransferFunction kG2(Polynomial({5.0}), Polynomial({5.0, 0.4}));             // 5/(0.4s+5)

TEST(TransferFunctionTest, SeriesParallelFeedbackMatchComplexArithmetic) {
  const TransferFunction series = kG1 * kG2;
  const TransferFunction parallel = kG1 + kG2;
  const TransferFunction diff = kG1 - kG2;
  const TransferFunction fb = Feedback(kG1, kG2);
  const TransferFunction unity = Feedback(kG1);
  for (double w : {0.01, 0.3, 1.0, 7.0, 120.0}) {
    const cd s(0.0, w);
    const cd a = kG1.Eval(s);
    const cd b = kG2.Eval(s);
    EXPECT_LT(RelErr(series.FreqResponse(w), a * b), 1e-12) << w;
    EXPECT_LT(RelErr(parallel.FreqResponse(w), a + b), 1e-12) << w;
    EXPECT_LT(RelErr(diff.FreqResponse(w), a - b), 1e-12) << w;
    EXPECT_LT(RelErr(fb.FreqResponse(w), a / (1.0 + a * b)), 1e-12) << w;
    EXPECT_LT(RelErr(unity.FreqResponse(w), a / (1.0 + a)), 1e-12) << w;
  }
  EXPECT_EQ(series.order(), 3);
  EXPECT_THROW(Feedback(TransferFunction::Gain(-1.0), TransferFunction::Gain(1.0)), std::invalid_argument);
}

TEST(TransferFunctionTest, DcGainAndPoleAtOrigin) {
  EXPECT_DOUBLE_EQ(kG1.DcGain(), 2.0);
  EXPECT_DOUBLE_EQ((kG1 * kG2).DcGain(), 2.0);
  EXPECT_DOUBLE_EQ(Feedback(kG1).DcGain(), 2.0 / 3.0);
  const TransferFunction integrator(Polynomial({1.0}), Polynomial({0.0, 1.0}));
  EXPECT_THROW((void)integrator.DcGain(), std::domain_error);
}

TEST(TransferFunctionTest, PolesOfUnderdampedSecondOrder) {
  const double wn = 3.0, zeta = 0.3;
  const TransferFunction dut(Polynomial({wn * wn}), Polynomial({wn * wn, 2 * zeta * wn, 1.0}));
  const auto poles = dut.Poles();
  ASSERT_EQ(poles.size(), 2u);
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  for (const cd& p : poles) {
    EXPECT_NEAR(p.real(), -zeta * wn, 1e-12);
    EXPECT_NEAR(std::abs(p.imag()), wd, 1e-12);
  }
  EXPECT_NEAR(poles[0].imag() + poles[1].imag(), 0.0, 1e-12);  // a conjugate pair
  const auto zeros = kG1.Zeros();
  ASSERT_EQ(zeros.size(), 1u);
  EXPECT_NEAR(zeros[0].real(), -2.0, 1e-12);
}

TEST(TransferFunctionTest, ImproperOrDegenerateThrows) {
  try {
    TransferFunction bad(Polynomial({1.0, 0.0, 1.0}), Polynomial({1.0, 1.0}));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("proper"));
  }
  EXPECT_THROW(TransferFunction(Polynomial({1.0}), Polynomial()), std::invalid_argument);
  EXPECT_THAT([] { (void)TransferFunction::FirstOrderLag(-0.2); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("time_constant_s")));
}

TEST(TransferFunctionTest, StateSpaceRoundTrip) {
  // Strictly proper, biproper (D != 0) and static cases.
  const TransferFunction strict(Polynomial({1.0, 3.0, 2.0}), Polynomial({6.0, 5.0, 4.0, 2.0}));
  const TransferFunction biproper(Polynomial({1.0, -2.0, 3.0}), Polynomial({4.0, 1.0, 0.5}));
  const TransferFunction gain = TransferFunction::Gain(-1.5);
  for (const TransferFunction& g : {strict, biproper, gain}) {
    const StateSpace dut = ToStateSpace(g);
    EXPECT_EQ(dut.order(), g.order());
    for (const cd s : {cd(0.0, 0.5), cd(0.0, 10.0), cd(-0.3, 2.0), cd(1.0, 0.0)}) {
      EXPECT_LT(RelErr(dut.Eval(s), g.Eval(s)), 1e-12) << s;
    }
  }
}

TEST(TransferFunctionTest, BodeOfFirstOrderLagAndUnwrappedPhase) {
  const double tau = 0.2;
  const auto dut = ComputeBode(TransferFunction::FirstOrderLag(tau), {0.01 / tau, 1.0 / tau, 100.0 / tau});
  EXPECT_NEAR(dut.mag_db[1], -10.0 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(dut.phase_deg[1], -45.0, 1e-12);
  EXPECT_NEAR(dut.mag_db[2], -20.0 * std::log10(std::sqrt(1.0 + 1e4)), 1e-9);
  // Four equal lags: the phase goes continuously from 0 to near −360°.
  const TransferFunction lag = TransferFunction::FirstOrderLag(1.0);
  const auto four = ComputeBode(lag * lag * lag * lag, LogSpace(0.01, 1000.0, 200));
  for (std::size_t i = 1; i < four.phase_deg.size(); ++i) {
    EXPECT_LT(four.phase_deg[i], four.phase_deg[i - 1]);
    EXPECT_LT(four.phase_deg[i - 1] - four.phase_deg[i], 20.0);
  }
  EXPECT_NEAR(four.phase_deg.back(), -4.0 * std::atan(1000.0) * 180.0 / std::numbers::pi, 1e-9);
}

TEST(TransferFunctionTest, LogSpaceGrid) {
  const auto dut = LogSpace(0.1, 1000.0, 5);
  ASSERT_EQ(dut.size(), 5u);
  EXPECT_DOUBLE_EQ(dut.front(), 0.1);
  EXPECT_DOUBLE_EQ(dut.back(), 1000.0);
  for (std::size_t i = 1; i < dut.size(); ++i) EXPECT_NEAR(dut[i] / dut[i - 1], 10.0, 1e-12);
  EXPECT_THROW(LogSpace(0.0, 1.0, 5), std::invalid_argument);
  EXPECT_THROW(LogSpace(1.0, 0.5, 5), std::invalid_argument);
  EXPECT_THROW(LogSpace(1.0, 2.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
