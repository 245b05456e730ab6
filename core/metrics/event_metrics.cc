#include "core/metrics/event_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hpp {
namespace {

void RequireSameGrid(const Series& a, const Series& b, const char* what) {
  if (a.t_s != b.t_s) {
    throw std::invalid_argument(std::string(what) + ": the two series must share sample times");
  }
}

double Sign(double x) { return (x > 0.0) - (x < 0.0); }

}  // namespace

void Series::Validate(const char* name) const {
  if (t_s.size() != v.size()) {
    throw std::invalid_argument(std::string(name) + ": " + std::to_string(t_s.size()) +
                                " times but " + std::to_string(v.size()) + " values");
  }
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i]) || !std::isfinite(v[i])) {
      throw std::invalid_argument(std::string(name) + ": non-finite sample at index " +
                                  std::to_string(i));
    }
    if (i > 0 && !(t_s[i] > t_s[i - 1])) {
      throw std::invalid_argument(std::string(name) + ": time not increasing at index " +
                                  std::to_string(i));
    }
  }
}

Extremum Minimum(const Series& s, double t_from_s, double t_to_s) {
  s.Validate("Minimum");
  Extremum best{std::numeric_limits<double>::infinity(), 0.0};
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.t_s[i] < t_from_s || s.t_s[i] > t_to_s) continue;
    if (s.v[i] < best.value) best = {s.v[i], s.t_s[i]};
  }
  if (!std::isfinite(best.value)) throw std::invalid_argument("Minimum: no sample in the window");
  return best;
}

double MaxRateOfChange(const Series& s, double window_s, double t_from_s, double t_to_s) {
  s.Validate("MaxRateOfChange");
  if (!(window_s > 0.0)) {
    throw std::invalid_argument("MaxRateOfChange: window_s must be > 0, got " +
                                std::to_string(window_s));
  }
  double best = 0.0;
  std::size_t j = 0;  // trailing index: largest j with t_j <= t_i - window
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.t_s[i] < t_from_s || s.t_s[i] > t_to_s) continue;
    while (j + 1 < s.size() && s.t_s[j + 1] <= s.t_s[i] - window_s) ++j;
    if (s.t_s[j] > s.t_s[i] - window_s || j >= i) continue;
    const double slope = (s.v[i] - s.v[j]) / (s.t_s[i] - s.t_s[j]);
    if (std::abs(slope) > std::abs(best)) best = slope;
  }
  return best;
}

Series CentredMovingAverage(const Series& s, double width_s) {
  s.Validate("CentredMovingAverage");
  if (!(width_s >= 0.0)) {
    throw std::invalid_argument("CentredMovingAverage: width_s must be >= 0, got " +
                                std::to_string(width_s));
  }
  Series out{s.t_s, std::vector<double>(s.size())};
  // Window edges get a nanosecond of slack so that float rounding of the sample times cannot
  // make a symmetric window lopsided.
  const double half = 0.5 * width_s + 1e-9;
  std::size_t lo = 0, hi = 0;  // window [lo, hi)
  double sum = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    while (hi < s.size() && s.t_s[hi] <= s.t_s[i] + half) sum += s.v[hi++];
    while (lo < hi && s.t_s[lo] < s.t_s[i] - half) sum -= s.v[lo++];
    out.v[i] = sum / static_cast<double>(hi - lo);
  }
  return out;
}

std::optional<RiseTime> ComputeRiseTime(const Series& frequency_hz, const Series& power_mw,
                                        double event_t_s, const RiseTimeParams& p) {
  frequency_hz.Validate("ComputeRiseTime frequency_hz");
  power_mw.Validate("ComputeRiseTime power_mw");
  if (!(p.fraction > 0.0 && p.fraction <= 1.0)) {
    throw std::invalid_argument("RiseTimeParams: fraction must be in (0, 1], got " +
                                std::to_string(p.fraction));
  }
  // Baseline before the event.
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < power_mw.size(); ++i) {
    if (power_mw.t_s[i] >= event_t_s - p.pre_window_s && power_mw.t_s[i] < event_t_s) {
      sum += power_mw.v[i];
      ++n;
    }
  }
  if (n == 0) throw std::invalid_argument("ComputeRiseTime: no power samples before the event");
  const double baseline = sum / n;

  // t0: frequency leaves the deadband after the event; the sign tells the response direction.
  std::optional<double> t0;
  double direction = 0.0;
  for (std::size_t i = 0; i < frequency_hz.size(); ++i) {
    if (frequency_hz.t_s[i] < event_t_s) continue;
    const double df = frequency_hz.v[i] - p.f_nominal_hz;
    if (std::abs(df) > p.deadband_hz) {
      t0 = frequency_hz.t_s[i];
      direction = -Sign(df);  // under-frequency -> positive (more) power
      break;
    }
  }
  if (!t0) return std::nullopt;

  const Series smooth = CentredMovingAverage(power_mw, p.smoothing_s);
  RiseTime out;
  out.t_leave_deadband_s = *t0;
  double peak = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < smooth.size(); ++i) {
    const double t = smooth.t_s[i];
    if (t < *t0 || t > *t0 + p.peak_window_s) continue;
    const double r = direction * (smooth.v[i] - baseline);
    if (r > peak) {
      peak = r;
      out.t_peak_s = t;
    }
  }
  if (!(peak > 0.0)) return std::nullopt;
  out.peak_mw = direction * peak;
  for (std::size_t i = 0; i < smooth.size(); ++i) {
    const double t = smooth.t_s[i];
    if (t < *t0) continue;
    if (direction * (smooth.v[i] - baseline) >= p.fraction * peak) {
      out.rise_time_s = t - *t0;
      return out;
    }
  }
  return std::nullopt;
}

double CounteractionEnergyMwh(const Series& correction_mw, const Series& p_d_mw) {
  correction_mw.Validate("CounteractionEnergyMwh correction_mw");
  p_d_mw.Validate("CounteractionEnergyMwh p_d_mw");
  RequireSameGrid(correction_mw, p_d_mw, "CounteractionEnergyMwh");
  auto opposing = [&](std::size_t i) {
    return std::max(0.0, -correction_mw.v[i] * Sign(p_d_mw.v[i]));
  };
  double mws = 0.0;
  for (std::size_t i = 1; i < correction_mw.size(); ++i) {
    mws += 0.5 * (opposing(i) + opposing(i - 1)) * (correction_mw.t_s[i] - correction_mw.t_s[i - 1]);
  }
  return mws / 3600.0;
}

namespace {

// Calls f(a_i - b_i) for every sample in [t_from_s, t_to_s]; returns how many there were.
template <typename F>
int ForEachDifference(const Series& a, const Series& b, double t_from_s, double t_to_s, const char* what, F f) {
  const std::string name(what);
  a.Validate((name + " a").c_str());
  b.Validate((name + " b").c_str());
  RequireSameGrid(a, b, what);
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.t_s[i] < t_from_s || a.t_s[i] > t_to_s) continue;
    f(a.v[i] - b.v[i]);
    ++n;
  }
  if (n == 0) throw std::invalid_argument(name + ": no sample in the window");
  return n;
}

}  // namespace

double Rmse(const Series& a, const Series& b, double t_from_s, double t_to_s) {
  double sum = 0.0;
  const int n = ForEachDifference(a, b, t_from_s, t_to_s, "Rmse", [&](double d) { sum += d * d; });
  return std::sqrt(sum / n);
}

double MaxAbsDifference(const Series& a, const Series& b, double t_from_s, double t_to_s) {
  double worst = 0.0;
  ForEachDifference(a, b, t_from_s, t_to_s, "MaxAbsDifference",
                    [&](double d) { worst = std::max(worst, std::abs(d)); });
  return worst;
}

std::pair<Series, Series> OnCommonTimes(const Series& a, const Series& b, double tol_s) {
  a.Validate("OnCommonTimes a");
  b.Validate("OnCommonTimes b");
  std::pair<Series, Series> out;
  std::size_t j = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    while (j < b.size() && b.t_s[j] < a.t_s[i] - tol_s) ++j;
    if (j >= b.size()) break;
    if (std::abs(b.t_s[j] - a.t_s[i]) > tol_s) continue;
    out.first.t_s.push_back(a.t_s[i]);
    out.first.v.push_back(a.v[i]);
    out.second.t_s.push_back(a.t_s[i]);
    out.second.v.push_back(b.v[j]);
  }
  return out;
}

}  // namespace hpp
