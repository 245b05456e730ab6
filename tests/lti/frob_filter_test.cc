#include "core/lti/frob_filter.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

TEST(FrobFilterTest, UnitDcGainForAllOrders) {
  for (int n = 1; n <= 5; ++n) {
    const TransferFunction dut = MakeFrobFilter(n, 20.0);
    EXPECT_EQ(dut.order(), n);
    EXPECT_DOUBLE_EQ(dut.DcGain(), 1.0) << n;
  }
}

TEST(FrobFilterTest, ThirdOrderMatchesSpecPolynomial) {
  // SPEC: Q_3 = (1 + 2x + 2x^2) / (1 + 2x + 2x^2 + x^3), x = s / wc.
  const double wc = 20.0;
  const TransferFunction dut = MakeFrobFilter(3, wc);
  for (double w : {1.0, 20.0, 300.0}) {
    const std::complex<double> x(0.0, w / wc);
    const std::complex<double> expected = (1.0 + 2.0 * x + 2.0 * x * x) / (1.0 + 2.0 * x + 2.0 * x * x + x * x * x);
    EXPECT_LT(std::abs(dut.FreqResponse(w) - expected), 1e-14);
  }
}

TEST(FrobFilterTest, HighPassComplementIsMinus3dBAtCutoff) {
  for (double wc : {5.0, 20.0}) {
    for (int n = 1; n <= 5; ++n) {
      const TransferFunction dut = MakeFrobFilter(n, wc);
      EXPECT_NEAR(std::abs(1.0 - dut.FreqResponse(wc)), 1.0 / std::sqrt(2.0), 1e-9) << n << " " << wc;
    }
  }
}

TEST(FrobFilterTest, EstimationErrorFallsLikeOmegaToTheN) {
  const double wc = 20.0, w = wc / 100.0;
  for (int n = 1; n <= 5; ++n) {
    const TransferFunction dut = MakeFrobFilter(n, wc);
    const double expected = std::pow(w / wc, n);
    EXPECT_NEAR(std::abs(1.0 - dut.FreqResponse(w)) / expected, 1.0, 1e-3) << n;
  }
}

TEST(FrobFilterTest, HighFrequencyRollOffIsFirstOrder) {
  const double wc = 20.0;
  for (int n = 2; n <= 5; ++n) {
    const TransferFunction dut = MakeFrobFilter(n, wc);
    const double m1 = std::abs(dut.FreqResponse(1e3 * wc));
    const double m2 = std::abs(dut.FreqResponse(1e4 * wc));
    EXPECT_NEAR(m1 / m2, 10.0, 1e-2) << n;  // −20 dB/decade
    EXPECT_LT(m1, 1e-2) << n;
  }
  // n = 1 is a plain first-order low-pass.
  EXPECT_NEAR(std::abs(MakeFrobFilter(1, wc).FreqResponse(1e3 * wc)), 1.0 / std::sqrt(1.0 + 1e6), 1e-12);
}

TEST(FrobFilterTest, BadParametersThrowNamingThem) {
  for (int bad : {0, 6, -1}) {
    EXPECT_THAT([&] { (void)MakeFrobFilter(bad, 20.0); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("order")));
  }
  for (double bad : {0.0, -3.0}) {
    EXPECT_THAT([&] { (void)MakeFrobFilter(3, bad); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("omega_c_rad_s")));
  }
}

TEST(FrobFilterTest, CutoffMustStayBelowNyquist) {
  EXPECT_NO_THROW(CheckFrobCutoff(20.0, 0.1));  // π/0.1 ≈ 31.4 rad/s
  EXPECT_THAT([] { CheckFrobCutoff(40.0, 0.1); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("31.41")));
  EXPECT_THAT([] { CheckFrobCutoff(40.0, 0.1); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("got 40")));
}

}  // namespace
}  // namespace hpp
