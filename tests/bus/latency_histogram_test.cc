// LatencyHistogram: bin edges, the closed-form percentile error bound, exact count/sum/min/max,
// and merge == histogram of the union.
#include "bus/latency_histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace hpp {
namespace {

// Nearest-rank quantile of a sorted sample (the definition the histogram estimates).
std::int64_t NearestRank(const std::vector<std::int64_t>& sorted, double q) {
  const auto k = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size()))));
  return sorted[k - 1];
}

TEST(LatencyHistogram, TheErrorBoundIsHalfABinInLogSpace) {
  // r = 10^(1/32); the geometric centre is at most sqrt(r) away from any value of its bin.
  EXPECT_NEAR(LatencyHistogram::RelativeErrorBound(), std::pow(10.0, 1.0 / 64.0) - 1.0, 1e-15);
  EXPECT_NEAR(LatencyHistogram::RelativeErrorBound(), 0.0366329, 1e-7);
  EXPECT_EQ(LatencyHistogram::kBinCount, 8 * 32 + 2);
}

TEST(LatencyHistogram, EveryValueLiesInItsBinAndItsCentreIsWithinTheBound) {
  const double bound = LatencyHistogram::RelativeErrorBound();
  // Log-spaced values from 1 µs to 100 s plus the exact bin edges.
  std::vector<std::int64_t> values;
  for (double v = 1000.0; v < 1e11; v *= 1.0137) values.push_back(static_cast<std::int64_t>(v));
  for (int k = 0; k < 8 * 32; ++k) {
    values.push_back(static_cast<std::int64_t>(std::ceil(LatencyHistogram::BinLowerNs(k + 1))));
  }
  for (std::int64_t v : values) {
    const int bin = LatencyHistogram::BinOf(v);
    ASSERT_GE(bin, 1) << v;
    ASSERT_LE(bin, LatencyHistogram::kBinCount - 2) << v;
    const double x = static_cast<double>(v);
    EXPECT_GE(x, LatencyHistogram::BinLowerNs(bin)) << v;
    EXPECT_LT(x, LatencyHistogram::BinUpperNs(bin)) << v;
    const double centre = std::sqrt(LatencyHistogram::BinLowerNs(bin) * LatencyHistogram::BinUpperNs(bin));
    EXPECT_LE(std::abs(centre - x) / x, bound * (1.0 + 1e-9)) << v;
  }
  EXPECT_EQ(LatencyHistogram::BinOf(999), 0);
  EXPECT_EQ(LatencyHistogram::BinOf(1000), 1);
  EXPECT_EQ(LatencyHistogram::BinOf(-5), 0) << "negative latency (clock skew) underflows";
  EXPECT_EQ(LatencyHistogram::BinOf(100'000'000'000), LatencyHistogram::kBinCount - 1);
  EXPECT_EQ(LatencyHistogram::BinOf(99'999'999'999), LatencyHistogram::kBinCount - 2);
}

TEST(LatencyHistogram, PercentilesOfAUniformSampleAreWithinTheBound) {
  // 1, 2, ..., 1000 ms: nearest-rank p50 = 500 ms, p99 = 990 ms, max = 1000 ms, mean = 500.5 ms.
  LatencyHistogram dut;
  std::vector<std::int64_t> values;
  for (int i = 1; i <= 1000; ++i) values.push_back(std::int64_t{i} * 1'000'000);
  for (auto v : values) dut.Add(v);
  // Values on a bin edge are exactly sqrt(r) - 1 off: allow for the rounding of that.
  const double bound = LatencyHistogram::RelativeErrorBound() * (1.0 + 1e-9);
  EXPECT_EQ(dut.count(), 1000u);
  EXPECT_NEAR(dut.QuantileNs(0.50), 500e6, 500e6 * bound);
  EXPECT_NEAR(dut.QuantileNs(0.99), 990e6, 990e6 * bound);
  EXPECT_DOUBLE_EQ(dut.QuantileNs(1.0), 1000e6) << "p100 is clamped to the exact max";
  EXPECT_NEAR(dut.QuantileNs(0.0), 1e6, 1e6 * bound) << "p0 = the smallest value";
  EXPECT_EQ(dut.max_ns(), 1'000'000'000);
  EXPECT_EQ(dut.min_ns(), 1'000'000);
  EXPECT_DOUBLE_EQ(dut.MeanNs(), 500.5e6);
  // Any quantile against the nearest-rank value of the sorted sample.
  for (double q = 0.01; q < 1.0; q += 0.01) {
    const double exact = static_cast<double>(NearestRank(values, q));
    EXPECT_NEAR(dut.QuantileNs(q), exact, exact * bound) << "q = " << q;
  }
}

TEST(LatencyHistogram, ASkewedSampleOverSixDecades) {
  // v_i = 1 µs * 10^(6 i / N): log-uniform over 1 µs .. 1 s.
  LatencyHistogram dut;
  std::vector<std::int64_t> values;
  const int n = 5000;
  for (int i = 0; i < n; ++i) values.push_back(static_cast<std::int64_t>(1000.0 * std::pow(10.0, 6.0 * i / n)));
  for (auto v : values) dut.Add(v);
  std::sort(values.begin(), values.end());
  const double bound = LatencyHistogram::RelativeErrorBound() * (1.0 + 1e-9);
  for (double q : {0.1, 0.5, 0.9, 0.99, 0.999}) {
    const double exact = static_cast<double>(NearestRank(values, q));
    EXPECT_NEAR(dut.QuantileNs(q), exact, exact * bound) << "q = " << q;
  }
}

TEST(LatencyHistogram, EmptyUnderflowAndOverflow) {
  LatencyHistogram dut;
  EXPECT_EQ(dut.count(), 0u);
  EXPECT_EQ(dut.QuantileNs(0.5), 0.0);
  EXPECT_EQ(dut.MeanNs(), 0.0);
  EXPECT_EQ(dut.max_ns(), 0);
  dut.Add(0);
  dut.Add(200'000'000'000);  // 200 s
  EXPECT_EQ(dut.bins().front(), 1u);
  EXPECT_EQ(dut.bins().back(), 1u);
  EXPECT_DOUBLE_EQ(dut.QuantileNs(1.0), 200e9);
  EXPECT_DOUBLE_EQ(dut.QuantileNs(0.5), 500.0) << "underflow reported as lo / 2";
}

TEST(LatencyHistogram, MergeOfTwoEqualsTheHistogramOfTheUnion) {
  LatencyHistogram a, b, all;
  for (int i = 0; i < 700; ++i) {
    const auto v = static_cast<std::int64_t>(2000.0 * std::pow(1.03, i % 350));
    a.Add(v);
    all.Add(v);
  }
  for (int i = 0; i < 300; ++i) {
    const std::int64_t v = 40'000'000 + 77'777 * i;
    b.Add(v);
    all.Add(v);
  }
  LatencyHistogram dut = a;
  dut.Merge(b);
  EXPECT_EQ(dut, all);
  EXPECT_EQ(dut.count(), 1000u);
  for (double q : {0.5, 0.99, 1.0}) EXPECT_DOUBLE_EQ(dut.QuantileNs(q), all.QuantileNs(q));
  LatencyHistogram empty;
  dut.Merge(empty);
  EXPECT_EQ(dut, all) << "merging an empty histogram changes nothing";
  empty.Merge(all);
  EXPECT_EQ(empty, all);
}

TEST(LatencyHistogram, FromPartsRejectsInconsistentParts) {
  LatencyHistogram h;
  h.Add(5000);
  h.Add(7000);
  LatencyHistogram dut;
  ASSERT_TRUE(LatencyHistogram::FromParts(h.bins(), h.count(), h.sum_ns(), h.min_ns(), h.max_ns(), &dut));
  EXPECT_EQ(dut, h);
  EXPECT_FALSE(LatencyHistogram::FromParts(h.bins(), 3, h.sum_ns(), h.min_ns(), h.max_ns(), &dut));
  EXPECT_FALSE(LatencyHistogram::FromParts(h.bins(), 2, h.sum_ns(), 9000, 5000, &dut));
}

}  // namespace
}  // namespace hpp
