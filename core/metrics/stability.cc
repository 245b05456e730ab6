#include "core/metrics/stability.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hpp {
namespace {

[[noreturn]] void Bad(const char* field, const std::string& rule, double got) {
  throw std::invalid_argument(std::string("StabilityParams: ") + field + " must be " + rule + ", got " +
                              std::to_string(got));
}

}  // namespace

void StabilityParams::Validate() const {
  if (!(settle_s >= 0.0)) Bad("settle_s", ">= 0", settle_s);
  if (!(average_width_s > 0.0)) Bad("average_width_s", "> 0", average_width_s);
  if (!(window_s > 0.0)) Bad("window_s", "> 0", window_s);
  if (!(growth_threshold > 1.0)) Bad("growth_threshold", "> 1", growth_threshold);
  if (!(amplitude_floor >= 0.0)) Bad("amplitude_floor", ">= 0", amplitude_floor);
}

const char* ToString(StabilityVerdict v) {
  switch (v) {
    case StabilityVerdict::kStable: return "stable";
    case StabilityVerdict::kOscillating: return "oscillating";
    case StabilityVerdict::kUnstable: return "unstable";
    case StabilityVerdict::kTooShort: return "too short";
  }
  return "?";
}

StabilityResult AssessStability(const Series& signal, double last_event_t_s, const StabilityParams& p) {
  p.Validate();
  signal.Validate("AssessStability signal");
  StabilityResult out;
  out.dominant_period_s = std::numeric_limits<double>::quiet_NaN();
  if (signal.size() < 3) return out;
  const double half = 0.5 * p.average_width_s;
  const double t_begin = std::max(last_event_t_s + p.settle_s, signal.t_s.front()) + half;
  const double t_end = signal.t_s.back() - half;
  out.t_from_s = t_begin;
  if (!(t_end > t_begin)) return out;
  const auto n_windows = static_cast<std::size_t>(std::floor((t_end - t_begin) / p.window_s + 1e-9));
  if (n_windows < 2) return out;

  const Series trend = CentredMovingAverage(signal, p.average_width_s);
  std::vector<double> sum_sq(n_windows, 0.0);
  std::vector<std::size_t> count(n_windows, 0);
  // Zero crossings of the last window.
  const double last_from = t_begin + static_cast<double>(n_windows - 1) * p.window_s;
  std::vector<double> crossings;
  double prev_x = 0.0, prev_t = 0.0;
  bool have_prev = false;
  for (std::size_t i = 0; i < signal.size(); ++i) {
    const double t = signal.t_s[i];
    if (t < t_begin) continue;
    const auto k = static_cast<std::size_t>((t - t_begin) / p.window_s);
    if (k >= n_windows) break;
    const double x = signal.v[i] - trend.v[i];
    sum_sq[k] += x * x;
    ++count[k];
    if (t >= last_from) {
      if (have_prev && ((prev_x < 0.0 && x >= 0.0) || (prev_x > 0.0 && x <= 0.0))) {
        crossings.push_back(prev_t + (t - prev_t) * prev_x / (prev_x - x));
      }
      prev_x = x;
      prev_t = t;
      have_prev = true;
    }
  }
  out.amplitude.resize(n_windows);
  for (std::size_t k = 0; k < n_windows; ++k) {
    out.amplitude[k] = count[k] > 0 ? std::sqrt(2.0 * sum_sq[k] / static_cast<double>(count[k])) : 0.0;
  }
  const double a_first = out.amplitude.front(), a_last = out.amplitude.back();
  if (a_first > 0.0) {
    out.growth_ratio = std::pow(a_last / a_first, 1.0 / static_cast<double>(n_windows - 1));
  } else {
    out.growth_ratio = a_last > 0.0 ? std::numeric_limits<double>::infinity() : 1.0;
  }
  if (crossings.size() >= 3) {
    out.dominant_period_s = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  }
  if (out.growth_ratio > p.growth_threshold && a_last > p.amplitude_floor) {
    out.verdict = StabilityVerdict::kUnstable;
  } else if (a_last > p.amplitude_floor) {
    out.verdict = StabilityVerdict::kOscillating;
  } else {
    out.verdict = StabilityVerdict::kStable;
  }
  return out;
}

}  // namespace hpp
