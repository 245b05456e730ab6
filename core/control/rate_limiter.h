#pragma once
// Rate limiter: the output follows the input with a bounded slope.
//
//   Continuous:  dy/dt = clamp((u − y)·∞, −R_fall, +R_rise)
//   Discrete:    y[k+1] = y[k] + clamp(u[k] − y[k], −R_fall·dt, +R_rise·dt)
//
// i.e. per step the output moves toward the input by at most R_rise·dt upward and
// R_fall·dt downward and lands exactly on the input once it is within reach (no
// overshoot, no chatter). R_rise and R_fall are magnitudes (> 0) in units of the signal
// per second; +inf means no limit in that direction (an infinite rate passes the input
// through even for dt = 0). A dt ≤ 0 gives no movement for finite rates.
//
// Input u and output y share a unit; the state holds the last output. To start without a
// transient set state.y to the initial input.

#include <limits>

namespace hpp {

struct RateLimiterParams {
  double rise_per_s = std::numeric_limits<double>::infinity();  // max upward slope, > 0
  double fall_per_s = std::numeric_limits<double>::infinity();  // max downward slope magnitude, > 0
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct RateLimiterState {
  double y = 0.0;  // last output
};

class RateLimiter {
 public:
  explicit RateLimiter(const RateLimiterParams& params);

  // Moves the output toward u by at most the allowed change over dt_s, returns it.
  double Step(RateLimiterState& state, double u, double dt_s) const;

  const RateLimiterParams& params() const { return params_; }

 private:
  RateLimiterParams params_;
};

}  // namespace hpp
