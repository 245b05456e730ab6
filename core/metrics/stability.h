#pragma once
// Stability verdict of a power signal after the last event of a run (SPEC §8 robustness
// studies: "strategy #2 goes unstable at large delays").
//
// Method. The analysed span starts `settle_s` after the last event and ends at the last sample.
// The oscillation is x(t) = p(t) - m(t), with m the centred moving average of p over
// `average_width_s` (core/metrics/event_metrics.h; removes ramps exactly and slow trends
// mostly). Only t in [t_start + W/2, t_end - W/2] is used so that m never uses a shrunken window.
// That span is cut into consecutive windows of `window_s` (a shorter remainder at the end is
// dropped). Per window k the amplitude is A_k = sqrt(2) * RMS(x) over the window (= the
// amplitude of a sinusoid; white meter noise of σ gives about 1.4 σ).
//   growth ratio  g = (A_N / A_1)^(1 / (N - 1)), the mean amplitude ratio from one window to the
//                 next (1 for a sustained oscillation, < 1 damped, > 1 growing).
//   verdict       "unstable"    if g > growth_threshold (1.2) and A_N > amplitude_floor;
//                 "oscillating" if not unstable and A_N > amplitude_floor (sustained amplitude);
//                 "stable"      otherwise.
//   dominant period  2 x the mean spacing of the zero crossings of x in the last window (NaN with
//                 fewer than 3 crossings). Cheap, meaningful for a clean oscillation only.
// Thresholds: amplitude_floor is in the signal's unit and has no useful default for every
// plant; the run summary uses 1 % of the meter's rating (about 3.5 x the √2-RMS of its 0.2 %
// noise). N >= 2 windows are needed: otherwise the verdict is "too short".

#include <string>
#include <vector>

#include "core/metrics/event_metrics.h"

namespace hpp {

struct StabilityParams {
  double settle_s = 20.0;          // skip the transient of the last event, >= 0
  double average_width_s = 10.0;   // moving average that defines the trend, > 0
  double window_s = 20.0;          // amplitude window, > 0
  double growth_threshold = 1.2;   // per-window growth ratio above which it is unstable, > 1
  double amplitude_floor = 0.0;    // amplitude above which an oscillation counts, >= 0
  void Validate() const;           // throws std::invalid_argument naming the field
};

enum class StabilityVerdict { kStable, kOscillating, kUnstable, kTooShort };
const char* ToString(StabilityVerdict v);  // "stable", "oscillating", "unstable", "too short"

struct StabilityResult {
  StabilityVerdict verdict = StabilityVerdict::kTooShort;
  double t_from_s = 0.0;                 // start of the first window
  std::vector<double> amplitude;         // A_k per window
  double growth_ratio = 1.0;             // g
  double dominant_period_s = 0.0;        // NaN if not found
};

// `last_event_t_s`: time of the last event (analysis starts settle_s later).
StabilityResult AssessStability(const Series& signal, double last_event_t_s, const StabilityParams& params);

}  // namespace hpp
