#pragma once
// Pitch-angle control: PI on rotor over-speed, with limits, a rate-limited actuator and
// anti-windup.
//
//   e       = ω − ω_ref                      [pu]  (positive = over-speed → pitch out)
//   β_cmd   = clamp(K_p·e + x, β_min, β_max) [deg], dx/dt = K_i·e  (conditional integration)
//   β       = rate limit of β_cmd: −R_down ≤ dβ/dt ≤ +R_up  (RateLimiter)
//
// Anti-windup: the integrator x is kept in [β_min, β_max] and does not integrate while the
// command is saturated or the actuator is rate-limited in the direction the error pushes.
// The turbine (WindTurbine) chooses ω_ref: the rated speed above rated wind, or a speed
// slightly above the optimal-tracking speed when derated below rated, so that pitching
// spills the power the converter does not take ("power control when derated").
//
// Discrete form: forward Euler for x per call, exact rate-limit step (RateLimiter).
// Input e [pu], output β [deg]; defaults 0–35°, +6/−3 °/s.

#include "core/control/rate_limiter.h"

namespace hpp {

struct PitchControlParams {
  double kp_deg_per_pu = 150.0;        // proportional gain
  double ki_deg_per_pu_s = 40.0;       // integral gain
  double pitch_min_deg = 0.0;
  double pitch_max_deg = 35.0;
  double rate_up_deg_per_s = 6.0;      // max pitching-out speed
  double rate_down_deg_per_s = 3.0;    // max pitching-in speed (magnitude)
  void Validate() const;
};

struct PitchControlState {
  double integral_deg = 0.0;     // PI integrator x
  RateLimiterState actuator;     // actuator.y = pitch angle β [deg]
};

class PitchControl {
 public:
  explicit PitchControl(const PitchControlParams& params);

  // Advances by dt_s with speed error e = ω − ω_ref [pu]; returns the pitch β [deg].
  double Step(PitchControlState& state, double speed_error_pu, double dt_s) const;

  // State holding pitch_deg with zero speed error (integrator = pitch).
  PitchControlState SteadyState(double pitch_deg) const;

  const PitchControlParams& params() const { return params_; }

 private:
  PitchControlParams params_;
  RateLimiter actuator_;
};

}  // namespace hpp
