#include "core/physics/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace hpp {
namespace {

TEST(RandomGeneratorTest, SameSeedSameStreamDifferentSeedDifferentStream) {
  RandomGenerator a(42);
  RandomGenerator b(42);
  RandomGenerator c(43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double xa = a.NextGaussian();
    EXPECT_EQ(xa, b.NextGaussian());
    if (xa != c.NextGaussian()) ++differ;
  }
  EXPECT_EQ(differ, 1000);
}

// A copy of a generator is a snapshot: it continues the same stream.
TEST(RandomGeneratorTest, CopyContinuesTheStream) {
  RandomGenerator a(7);
  for (int i = 0; i < 10; ++i) a.NextU64();
  RandomGenerator b = a;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RandomGeneratorTest, UniformMomentsAndRange) {
  RandomGenerator dut(1);
  const int n = 200000;
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = dut.NextUniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  // Standard error of the mean: sqrt(1/12/n) = 6.5e-4; 5 sigma.
  EXPECT_NEAR(mean, 0.5, 5 * 6.5e-4);
  EXPECT_NEAR(var, 1.0 / 12.0, 2e-3);
}

TEST(RandomGeneratorTest, GaussianMomentsAndTail) {
  RandomGenerator dut(2);
  const int n = 200000;
  double sum = 0.0;
  double sum2 = 0.0;
  double sum4 = 0.0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = dut.NextGaussian();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    if (std::abs(x) > 2.0) ++beyond2;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 0.02);
  EXPECT_NEAR(sum4 / n, 3.0, 0.1);  // kurtosis of a normal
  // P(|x| > 2) = 0.0455 for N(0,1); binomial σ ≈ 4.7e-4.
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.003);
}

TEST(RandomGeneratorTest, BernoulliFrequency) {
  RandomGenerator dut(3);
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += dut.NextBernoulli(0.1) ? 1 : 0;
  EXPECT_NEAR(hits / 100000.0, 0.1, 0.005);
  EXPECT_FALSE(dut.NextBernoulli(0.0));
  EXPECT_TRUE(dut.NextBernoulli(1.0));
}

TEST(RandomGeneratorTest, DeriveSeedSeparatesStreams) {
  EXPECT_NE(DeriveSeed(5, 0), DeriveSeed(5, 1));
  EXPECT_NE(DeriveSeed(5, 0), DeriveSeed(6, 0));
  EXPECT_EQ(DeriveSeed(5, 3), DeriveSeed(5, 3));
}

TEST(PortableMathTest, LogMatchesLibmWithinTwoUlp) {
  for (double x = 1e-300; x < 1e300; x *= 1.37) {
    const double ref = std::log(x);
    EXPECT_NEAR(PortableLog(x), ref, 2.0 * std::abs(ref) * std::numeric_limits<double>::epsilon() +
                                         1e-300)
        << "x = " << x;
  }
  for (double x = 0.5; x < 2.0; x += 0.001) {  // near 1, where the relative error matters most
    EXPECT_NEAR(PortableLog(x), std::log(x), 4e-17 + 2e-16 * std::abs(std::log(x))) << x;
  }
  EXPECT_EQ(PortableLog(1.0), 0.0);
  EXPECT_TRUE(std::isnan(PortableLog(-1.0)));
  EXPECT_EQ(PortableLog(0.0), -std::numeric_limits<double>::infinity());
}

TEST(PortableMathTest, ExpMatchesLibmWithinTwoUlp) {
  for (double x = -700.0; x < 700.0; x += 0.731) {
    const double ref = std::exp(x);
    EXPECT_NEAR(PortableExp(x), ref, 2.0 * ref * std::numeric_limits<double>::epsilon()) << x;
  }
  EXPECT_EQ(PortableExp(0.0), 1.0);
  EXPECT_EQ(PortableExp(-1000.0), 0.0);
  EXPECT_EQ(PortableExp(1000.0), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace hpp
