#include "bus/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace hpp {
namespace {

constexpr int kOverflowBin = LatencyHistogram::kBinCount - 1;

double EdgeNs(int k) {  // lo * r^k, k = 0 .. kBinsPerDecade * kDecades
  return static_cast<double>(LatencyHistogram::kLowNs) *
         std::pow(10.0, static_cast<double>(k) / LatencyHistogram::kBinsPerDecade);
}

}  // namespace

double LatencyHistogram::BinLowerNs(int bin) {
  if (bin <= 0) return -std::numeric_limits<double>::infinity();
  if (bin >= kOverflowBin) return static_cast<double>(kHighNs);
  return EdgeNs(bin - 1);
}

double LatencyHistogram::BinUpperNs(int bin) {
  if (bin <= 0) return static_cast<double>(kLowNs);
  if (bin >= kOverflowBin) return std::numeric_limits<double>::infinity();
  if (bin == kOverflowBin - 1) return static_cast<double>(kHighNs);  // exact top edge
  return EdgeNs(bin);
}

int LatencyHistogram::BinOf(std::int64_t value_ns) {
  if (value_ns < kLowNs) return 0;
  if (value_ns >= kHighNs) return kOverflowBin;
  const double v = static_cast<double>(value_ns);
  int bin = 1 + static_cast<int>(std::floor(kBinsPerDecade * std::log10(v / static_cast<double>(kLowNs))));
  bin = std::clamp(bin, 1, kOverflowBin - 1);
  while (bin > 1 && v < BinLowerNs(bin)) --bin;
  while (bin < kOverflowBin - 1 && v >= BinUpperNs(bin)) ++bin;
  return bin;
}

double LatencyHistogram::RelativeErrorBound() { return std::pow(10.0, 0.5 / kBinsPerDecade) - 1.0; }

void LatencyHistogram::Add(std::int64_t value_ns) {
  ++bins_[static_cast<std::size_t>(BinOf(value_ns))];
  ++count_;
  sum_ns_ += value_ns;
  min_ns_ = std::min(min_ns_, value_ns);
  max_ns_ = std::max(max_ns_, value_ns);
}

void LatencyHistogram::Merge(const LatencyHistogram& other) {
  for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += other.bins_[i];
  count_ += other.count_;
  sum_ns_ += other.sum_ns_;
  min_ns_ = std::min(min_ns_, other.min_ns_);
  max_ns_ = std::max(max_ns_, other.max_ns_);
}

double LatencyHistogram::MeanNs() const {
  return count_ == 0 ? 0.0 : static_cast<double>(sum_ns_) / static_cast<double>(count_);
}

double LatencyHistogram::QuantileNs(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  int bin = 0;
  for (; bin < kBinCount; ++bin) {
    seen += bins_[static_cast<std::size_t>(bin)];
    if (seen >= rank) break;
  }
  double estimate;
  if (bin == 0) {
    estimate = 0.5 * static_cast<double>(kLowNs);
  } else if (bin >= kOverflowBin) {
    estimate = static_cast<double>(max_ns_);
  } else {
    estimate = std::sqrt(BinLowerNs(bin) * BinUpperNs(bin));
  }
  return std::clamp(estimate, static_cast<double>(min_ns_), static_cast<double>(max_ns_));
}

bool LatencyHistogram::FromParts(const std::array<std::uint64_t, kBinCount>& bins, std::uint64_t count,
                                 std::int64_t sum_ns, std::int64_t min_ns, std::int64_t max_ns,
                                 LatencyHistogram* out) {
  std::uint64_t total = 0;
  for (auto b : bins) total += b;
  if (total != count) return false;
  LatencyHistogram h;
  h.bins_ = bins;
  h.count_ = count;
  h.sum_ns_ = sum_ns;
  if (count > 0) {
    if (min_ns > max_ns) return false;
    h.min_ns_ = min_ns;
    h.max_ns_ = max_ns;
  }
  *out = h;
  return true;
}

}  // namespace hpp
