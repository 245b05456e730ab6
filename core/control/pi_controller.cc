#include "core/control/pi_controller.h"

#include <algorithm>
#include <cmath>

#include "core/control/param_check.h"

namespace hpp {

void PiControllerParams::Validate() const {
  constexpr const char* kBlock = "PiController";
  param_check::NonNegative(kBlock, "kp", kp);
  param_check::Finite(kBlock, "kp", kp);
  param_check::NonNegative(kBlock, "ki", ki);
  param_check::Finite(kBlock, "ki", ki);
  param_check::NotNan(kBlock, "u_min", u_min);
  param_check::NotNan(kBlock, "u_max", u_max);
  param_check::Ordered(kBlock, "u_min", u_min, "u_max", u_max);
  param_check::NonNegative(kBlock, "tracking_gain_per_s", tracking_gain_per_s);
  param_check::Finite(kBlock, "tracking_gain_per_s", tracking_gain_per_s);
  if (anti_windup == AntiWindup::kBackCalculation && tracking_gain_per_s == 0.0 && kp == 0.0 &&
      ki > 0.0) {
    param_check::Fail(kBlock, "tracking_gain_per_s",
                      "> 0 for back-calculation when kp = 0 (default Ki/Kp undefined)",
                      tracking_gain_per_s);
  }
}

PiController::PiController(const PiControllerParams& params) : params_(params) {
  params_.Validate();
  if (params_.tracking_gain_per_s > 0.0) {
    kt_per_s_ = params_.tracking_gain_per_s;
  } else if (params_.kp > 0.0) {
    kt_per_s_ = params_.ki / params_.kp;
  } else {
    kt_per_s_ = 0.0;  // ki = kp = 0: nothing to integrate
  }
}

PiControllerOutput PiController::StepWithDiagnostics(PiControllerState& state, double e,
                                                     double dt_s) const {
  return StepWithLimits(state, e, dt_s, params_.u_min, params_.u_max);
}

PiControllerOutput PiController::StepWithLimits(PiControllerState& state, double e, double dt_s,
                                                double u_min, double u_max) const {
  // Inverted limits (u_min > u_max) collapse to u_max: the tighter upper bound wins.
  u_min = std::min(u_min, u_max);
  PiControllerOutput out;
  out.u_unsaturated = params_.kp * e + state.integral;
  out.u = std::clamp(out.u_unsaturated, u_min, u_max);
  out.saturated = out.u != out.u_unsaturated;
  const double h = dt_s > 0.0 ? dt_s : 0.0;
  const double increment = params_.ki * e * h;

  switch (params_.anti_windup) {
    case AntiWindup::kNone:
      state.integral += increment;
      break;
    case AntiWindup::kClamping: {
      const bool pushes_up = out.u_unsaturated > u_max && increment > 0.0;
      const bool pushes_down = out.u_unsaturated < u_min && increment < 0.0;
      if (!pushes_up && !pushes_down) state.integral += increment;
      break;
    }
    case AntiWindup::kBackCalculation: {
      const double bleed = -std::expm1(-kt_per_s_ * h);
      state.integral += increment + bleed * (out.u - out.u_unsaturated);
      break;
    }
  }
  return out;
}

double PiController::Step(PiControllerState& state, double e, double dt_s) const {
  return StepWithDiagnostics(state, e, dt_s).u;
}

void PiController::Reset(PiControllerState& state, double u_now, double e_now) const {
  const double u = std::clamp(u_now, params_.u_min, params_.u_max);
  state.integral = u - params_.kp * e_now;
}

}  // namespace hpp
