#include "core/lti/polynomial.h"

#include <algorithm>
#include <complex>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;
using cd = std::complex<double>;

TEST(PolynomialTest, EvaluatesInAscendingPowers) {
  const Polynomial dut({1.0, 2.0, 3.0});  // 1 + 2x + 3x^2
  EXPECT_DOUBLE_EQ(dut.Eval(2.0), 17.0);
  const cd at_j = dut.Eval(cd(0.0, 1.0));  // 1 + 2j − 3
  EXPECT_NEAR(at_j.real(), -2.0, 1e-15);
  EXPECT_NEAR(at_j.imag(), 2.0, 1e-15);
  EXPECT_EQ(dut.degree(), 2);
}

TEST(PolynomialTest, ArithmeticMatchesPointwiseArithmetic) {
  const Polynomial p({0.5, -1.0, 2.0, 0.25});
  const Polynomial q({3.0, 1.5});
  for (const cd x : {cd(0.3, 0.0), cd(0.0, 2.0), cd(-1.2, 0.7), cd(5.0, -3.0)}) {
    EXPECT_LT(std::abs((p + q).Eval(x) - (p.Eval(x) + q.Eval(x))), 1e-12 * (1.0 + std::abs(p.Eval(x))));
    EXPECT_LT(std::abs((p - q).Eval(x) - (p.Eval(x) - q.Eval(x))), 1e-12 * (1.0 + std::abs(p.Eval(x))));
    EXPECT_LT(std::abs((p * q).Eval(x) - p.Eval(x) * q.Eval(x)), 1e-12 * (1.0 + std::abs(p.Eval(x) * q.Eval(x))));
    EXPECT_LT(std::abs((2.5 * p).Eval(x) - 2.5 * p.Eval(x)), 1e-12 * (1.0 + std::abs(p.Eval(x))));
  }
  EXPECT_EQ((p * q).degree(), 4);
}

TEST(PolynomialTest, DegreeAndTrimming) {
  EXPECT_EQ(Polynomial({1.0, 2.0, 0.0, 0.0}).degree(), 1);  // exact zeros dropped
  const Polynomial p({1.0, 2.0, 3.0});
  const Polynomial zero = p - p;
  EXPECT_TRUE(zero.IsZero());
  EXPECT_EQ(zero.degree(), -1);
  const Polynomial noisy({1.0, 2.0, 1e-16});
  EXPECT_EQ(noisy.degree(), 2);
  EXPECT_EQ(noisy.Trimmed(1e-12).degree(), 1);
  EXPECT_EQ(Polynomial::Monomial(3, 2.0).coeff(3), 2.0);
  EXPECT_EQ(Polynomial::Monomial(3, 2.0).coeff(7), 0.0);
}

TEST(PolynomialTest, RootsOfKnownFactorisation) {
  // (x − 1)(x + 2)(x^2 + 2x + 5): roots 1, −2, −1 ± 2j.
  const Polynomial dut = Polynomial({-1.0, 1.0}) * Polynomial({2.0, 1.0}) * Polynomial({5.0, 2.0, 1.0});
  std::vector<cd> roots = dut.Roots();
  ASSERT_EQ(roots.size(), 4u);
  const std::vector<cd> expected = {cd(1, 0), cd(-2, 0), cd(-1, 2), cd(-1, -2)};
  for (const cd& e : expected) {
    const auto best = std::min_element(roots.begin(), roots.end(),
                                       [&](const cd& a, const cd& b) { return std::abs(a - e) < std::abs(b - e); });
    EXPECT_LT(std::abs(*best - e), 1e-10) << "root " << e;
  }
  EXPECT_TRUE(Polynomial::Constant(3.0).Roots().empty());
}

TEST(PolynomialTest, RejectsNonFiniteCoefficientsAndZeroRoots) {
  try {
    Polynomial bad({1.0, std::numeric_limits<double>::quiet_NaN()});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("coefficient 1"));
  }
  EXPECT_THROW(Polynomial().Roots(), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
