#include "core/physics/wind/pitch_control.h"

#include <algorithm>

#include "core/physics/wind/wind_check.h"

namespace hpp {

void PitchControlParams::Validate() const {
  constexpr const char* kBlock = "PitchControl";
  wind_check::NonNegativeFinite(kBlock, "kp_deg_per_pu", kp_deg_per_pu);
  wind_check::NonNegativeFinite(kBlock, "ki_deg_per_pu_s", ki_deg_per_pu_s);
  wind_check::InRange(kBlock, "pitch_min_deg", pitch_min_deg, -10.0, 90.0);
  wind_check::InRange(kBlock, "pitch_max_deg", pitch_max_deg, pitch_min_deg, 90.0);
  wind_check::PositiveFinite(kBlock, "rate_up_deg_per_s", rate_up_deg_per_s);
  wind_check::PositiveFinite(kBlock, "rate_down_deg_per_s", rate_down_deg_per_s);
}

namespace {
RateLimiterParams ActuatorParams(const PitchControlParams& p) {
  p.Validate();
  RateLimiterParams r;
  r.rise_per_s = p.rate_up_deg_per_s;
  r.fall_per_s = p.rate_down_deg_per_s;
  return r;
}
}  // namespace

PitchControl::PitchControl(const PitchControlParams& params)
    : params_(params), actuator_(ActuatorParams(params)) {}

double PitchControl::Step(PitchControlState& state, double speed_error_pu, double dt_s) const {
  const double lo = params_.pitch_min_deg;
  const double hi = params_.pitch_max_deg;
  const double unclamped = params_.kp_deg_per_pu * speed_error_pu + state.integral_deg;
  const double cmd = std::clamp(unclamped, lo, hi);
  const double beta = actuator_.Step(state.actuator, cmd, dt_s);
  // "Rate-limited" = the actuator did not reach the command within this step.
  constexpr double kTrailDeg = 1e-9;
  const bool blocked_up = unclamped >= hi || beta < cmd - kTrailDeg;
  const bool blocked_down = unclamped <= lo || beta > cmd + kTrailDeg;
  const bool integrate = (speed_error_pu > 0.0 && !blocked_up) ||
                         (speed_error_pu < 0.0 && !blocked_down);
  if (integrate && dt_s > 0.0) {
    state.integral_deg = std::clamp(
        state.integral_deg + params_.ki_deg_per_pu_s * speed_error_pu * dt_s, lo, hi);
  }
  return beta;
}

PitchControlState PitchControl::SteadyState(double pitch_deg) const {
  PitchControlState s;
  const double beta = std::clamp(pitch_deg, params_.pitch_min_deg, params_.pitch_max_deg);
  s.integral_deg = beta;
  s.actuator.y = beta;
  return s;
}

}  // namespace hpp
