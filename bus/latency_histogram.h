#pragma once
// Fixed-size, mergeable histogram of latencies (SPEC R-T3: one-way latency per link class).
//
// Bins: an underflow bin [0, lo), then kBinsPerDecade log-spaced bins per decade from lo = 1 µs
// to hi = 100 s (8 decades), then an overflow bin [hi, inf). Bin i >= 1 covers
//   [lo * r^(i-1), lo * r^i),   r = 10^(1/kBinsPerDecade).
// A value v is put in bin 1 + floor(kBinsPerDecade * log10(v / lo)) (integer boundaries are
// checked exactly against the bin edges, so a value never lands one bin off by rounding).
// Negative values (clock skew between hosts) count in the underflow bin.
//
// Quantile q (nearest rank: the k-th smallest value, k = max(1, ceil(q * count))) is reported as
// the geometric centre lo * r^(i-1/2) of the bin that holds rank k, clamped to the exact [min, max].
// For a true quantile inside [lo, hi) the relative error is therefore at most
//   sqrt(r) - 1 = 10^(1/(2 kBinsPerDecade)) - 1  (3.66 % for 32 bins per decade).
// Count, sum (exact, integer ns), min and max are exact; mean = sum / count.
// Merge adds bins and counts: Merge(h(A), h(B)) == h(A ∪ B) exactly.
//
// Inputs: latencies in integer ns. Outputs: Quantile/Mean/Max in ns. No allocation, no I/O.

#include <array>
#include <cstdint>
#include <limits>

namespace hpp {

class LatencyHistogram {
 public:
  static constexpr int kBinsPerDecade = 32;
  static constexpr int kDecades = 8;
  static constexpr std::int64_t kLowNs = 1'000;                 // 1 µs
  static constexpr std::int64_t kHighNs = 100'000'000'000;      // 100 s
  static constexpr int kBinCount = kBinsPerDecade * kDecades + 2;  // + underflow + overflow

  void Add(std::int64_t value_ns);
  void Merge(const LatencyHistogram& other);

  std::uint64_t count() const { return count_; }
  std::int64_t sum_ns() const { return sum_ns_; }
  // 0 when empty.
  std::int64_t min_ns() const { return count_ == 0 ? 0 : min_ns_; }
  std::int64_t max_ns() const { return count_ == 0 ? 0 : max_ns_; }
  double MeanNs() const;
  // q in [0, 1]; 0 when empty.
  double QuantileNs(double q) const;
  const std::array<std::uint64_t, kBinCount>& bins() const { return bins_; }

  // Bin index of a value, and the edges of bin i (lower inclusive, upper exclusive; the
  // underflow bin is [INT64_MIN, lo), the overflow bin [hi, INT64_MAX]).
  static int BinOf(std::int64_t value_ns);
  static double BinLowerNs(int bin);
  static double BinUpperNs(int bin);
  // Worst relative error of a quantile inside [lo, hi): sqrt(r) - 1.
  static double RelativeErrorBound();

  // Rebuilds a histogram from its parts (deserialisation). Returns false (and leaves *out
  // untouched) when the parts are inconsistent: bins do not sum to count, min > max.
  static bool FromParts(const std::array<std::uint64_t, kBinCount>& bins, std::uint64_t count, std::int64_t sum_ns,
                        std::int64_t min_ns, std::int64_t max_ns, LatencyHistogram* out);

  friend bool operator==(const LatencyHistogram&, const LatencyHistogram&) = default;

 private:
  std::array<std::uint64_t, kBinCount> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t sum_ns_ = 0;
  std::int64_t min_ns_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t max_ns_ = std::numeric_limits<std::int64_t>::min();
};

}  // namespace hpp
