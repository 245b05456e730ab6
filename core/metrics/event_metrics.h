#pragma once
// Metrics of a frequency event, computed from uniformly sampled time series (SPEC §8).
//
// All functions take a `Series`: sample times in seconds (strictly increasing) and values of the
// same length. They never interpolate beyond the data and throw std::invalid_argument for
// malformed input (length mismatch, non-increasing time, NaN) naming the argument.
//
// Definitions (also printed in every report):
// - nadir: minimum of the frequency over the analysis window.
// - RoCoF: largest |df/dt| of the frequency after smoothing over `rocof_window_s` (a 500 ms
//   sliding window is customary in grid codes); the slope is (f(t) - f(t - w)) / w.
// - rise time: the HPP response r(t) = p(t) - p_pre, where p_pre is the mean of p over the
//   `pre_window_s` before the event, is smoothed by a centred moving average of
//   `smoothing_s` (removes meter noise without shifting time). t0 is the first time the frequency
//   leaves the deadband [f_n - db, f_n + db] after the event; the first peak is the largest
//   r(t) within [t0, t0 + peak_window_s]; the rise time is the first t >= t0 with
//   r(t) >= 0.9 * peak, minus t0. Sign-aware: for over-frequency the response is negative and
//   the same rule applies to -r.
// - counteraction energy: a correction c(t) (change of a controller's command from its value
//   at the event) opposes the asset FC command P_d(t) where their signs differ; the energy is
//   the integral of max(0, -c(t) * sign(P_d(t))) over time, in MWh for MW inputs.
// - RMSE and largest absolute difference between two series on common sample times (estimate vs
//   ground truth, one run vs a reference run); OnCommonTimes brings two records onto one grid.

#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace hpp {

struct Series {
  std::vector<double> t_s;
  std::vector<double> v;
  void Validate(const char* name) const;
  std::size_t size() const { return t_s.size(); }
};

// Minimum value and its time within [t_from_s, t_to_s].
struct Extremum {
  double value = 0.0;
  double t_s = 0.0;
};
Extremum Minimum(const Series& s, double t_from_s, double t_to_s);

// Largest |slope| over sliding windows of `window_s` within [t_from_s, t_to_s]; returns the
// signed slope (units of v per second) at the extremum.
double MaxRateOfChange(const Series& s, double window_s, double t_from_s, double t_to_s);

// Centred moving average with a window of `width_s` (shrinks at the ends).
Series CentredMovingAverage(const Series& s, double width_s);

struct RiseTimeParams {
  double f_nominal_hz = 50.0;
  double deadband_hz = 0.1;    // FCR deadband: the response starts when f leaves it
  double pre_window_s = 5.0;   // baseline = mean power over this window before the event
  double smoothing_s = 0.2;
  double peak_window_s = 20.0;
  double fraction = 0.9;
};
struct RiseTime {
  double t_leave_deadband_s = 0.0;  // t0
  double peak_mw = 0.0;             // signed first-peak response
  double t_peak_s = 0.0;
  double rise_time_s = 0.0;
};
// `event_t_s` is the disturbance time (baseline is taken before it). Returns nullopt when the
// frequency never leaves the deadband or the response never reaches the fraction of its peak.
std::optional<RiseTime> ComputeRiseTime(const Series& frequency_hz, const Series& power_mw,
                                        double event_t_s, const RiseTimeParams& params);

// Integral of max(0, -c * sign(p_d)) dt (trapezoid on the sample grid), in MW*h when the inputs
// are MW and seconds. `correction_mw` and `p_d_mw` share the sample times.
double CounteractionEnergyMwh(const Series& correction_mw, const Series& p_d_mw);

// Root-mean-square difference over the samples with t in [t_from_s, t_to_s]; the two series
// must share sample times.
double Rmse(const Series& a, const Series& b, double t_from_s, double t_to_s);

// Largest |a - b| over the same samples as Rmse (same window, same grid, same errors).
double MaxAbsDifference(const Series& a, const Series& b, double t_from_s, double t_to_s);

// The samples of a and b at the times both hold (|t_a - t_b| <= tol_s; a's time is kept), as two
// series on one grid, ready for Rmse. Both inputs must be valid series.
std::pair<Series, Series> OnCommonTimes(const Series& a, const Series& b, double tol_s = 1e-9);

}  // namespace hpp
