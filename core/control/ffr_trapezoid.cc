#include "core/control/ffr_trapezoid.h"

#include <cmath>

#include "core/control/param_check.h"

namespace hpp {

const char* ToString(FfrPhase phase) {
  switch (phase) {
    case FfrPhase::kIdle: return "idle";
    case FfrPhase::kRising: return "rising";
    case FfrPhase::kHolding: return "holding";
    case FfrPhase::kFalling: return "falling";
    case FfrPhase::kLatched: return "latched";
  }
  return "?";
}

void FfrTrapezoidParams::Validate() const {
  constexpr const char* kBlock = "FfrTrapezoid";
  param_check::Positive(kBlock, "f_nominal_hz", f_nominal_hz);
  param_check::Finite(kBlock, "f_nominal_hz", f_nominal_hz);
  param_check::NonNegative(kBlock, "deadband_hz", deadband_hz);
  if (!(deadband_hz < f_nominal_hz)) {
    param_check::Fail(kBlock, "deadband_hz", "< f_nominal_hz", deadband_hz);
  }
  param_check::NonNegative(kBlock, "height_up_mw", height_up_mw);
  param_check::Finite(kBlock, "height_up_mw", height_up_mw);
  param_check::NonNegative(kBlock, "height_down_mw", height_down_mw);
  param_check::Finite(kBlock, "height_down_mw", height_down_mw);
  param_check::NonNegative(kBlock, "rise_s", rise_s);
  param_check::Finite(kBlock, "rise_s", rise_s);
  param_check::NonNegative(kBlock, "duration_s", duration_s);
  param_check::Finite(kBlock, "duration_s", duration_s);
  param_check::NonNegative(kBlock, "fall_s", fall_s);
  param_check::Finite(kBlock, "fall_s", fall_s);
  param_check::NonNegative(kBlock, "rearm_s", rearm_s);
  param_check::Finite(kBlock, "rearm_s", rearm_s);
}

FfrTrapezoid::FfrTrapezoid(const FfrTrapezoidParams& params) : params_(params) {
  params_.Validate();
}

double FfrTrapezoid::Shape(double t_s, FfrPhase* phase) const {
  const double t_hold_s = params_.rise_s;
  const double t_fall_s = t_hold_s + params_.duration_s;
  const double t_end_s = t_fall_s + params_.fall_s;
  if (t_s < t_hold_s) {
    *phase = FfrPhase::kRising;
    return t_s / params_.rise_s;  // rise_s > 0 here
  }
  if (t_s < t_fall_s) {
    *phase = FfrPhase::kHolding;
    return 1.0;
  }
  if (t_s < t_end_s) {
    *phase = FfrPhase::kFalling;
    return 1.0 - (t_s - t_fall_s) / params_.fall_s;  // fall_s > 0 here
  }
  *phase = FfrPhase::kLatched;
  return 0.0;
}

double FfrTrapezoid::Step(FfrTrapezoidState& state, double f_hz, double dt_s) const {
  const double h_s = dt_s > 0.0 ? dt_s : 0.0;
  const double low_hz = params_.f_nominal_hz - params_.deadband_hz;
  const double high_hz = params_.f_nominal_hz + params_.deadband_hz;

  if (state.phase != FfrPhase::kIdle) {
    state.since_activation_s += h_s;
    if (state.phase == FfrPhase::kLatched) {
      const bool inside = f_hz >= low_hz && f_hz <= high_hz;
      if (inside && state.since_activation_s >= params_.rearm_s) state.phase = FfrPhase::kIdle;
      return 0.0;
    }
    const double s = Shape(state.since_activation_s, &state.phase);
    return state.height_mw * s;
  }

  // Armed: fire on a crossing of either threshold.
  if (f_hz < low_hz) {
    state.height_mw = params_.height_up_mw;
  } else if (f_hz > high_hz) {
    state.height_mw = -params_.height_down_mw;
  } else {
    return 0.0;
  }
  state.since_activation_s = 0.0;
  const double s = Shape(0.0, &state.phase);
  return state.height_mw * s;
}

}  // namespace hpp
