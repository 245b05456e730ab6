#include "core/control/fcr_droop.h"

#include <algorithm>
#include <cmath>

#include "core/control/param_check.h"

namespace hpp {

namespace {
constexpr const char* kBlock = "FcrDroop";
}  // namespace

void FcrDroopParams::Validate() const {
  param_check::Positive(kBlock, "f_nominal_hz", f_nominal_hz);
  param_check::Finite(kBlock, "f_nominal_hz", f_nominal_hz);
  param_check::NonNegative(kBlock, "deadband_hz", deadband_hz);
  if (!(deadband_hz < f_nominal_hz)) {
    param_check::Fail(kBlock, "deadband_hz", "< f_nominal_hz", deadband_hz);
  }
  param_check::Positive(kBlock, "droop_pu", droop_pu);
  param_check::Finite(kBlock, "droop_pu", droop_pu);
  param_check::Positive(kBlock, "p_rated_mw", p_rated_mw);
  param_check::Finite(kBlock, "p_rated_mw", p_rated_mw);
  param_check::NonNegative(kBlock, "reserve_up_mw", reserve_up_mw);
  param_check::Finite(kBlock, "reserve_up_mw", reserve_up_mw);
  param_check::NonNegative(kBlock, "reserve_down_mw", reserve_down_mw);
  param_check::Finite(kBlock, "reserve_down_mw", reserve_down_mw);
}

FcrDroop::FcrDroop(const FcrDroopParams& params) : params_(params) { params_.Validate(); }

double FcrDroop::Compute(double f_hz) const {
  // Thresholds are compared in frequency (f against f_n ∓ DB) rather than via |f − f_n| − DB,
  // so a frequency given exactly at the deadband edge is inside it despite rounding.
  const double low_hz = params_.f_nominal_hz - params_.deadband_hz;
  const double high_hz = params_.f_nominal_hz + params_.deadband_hz;
  double p_mw = 0.0;
  const double slope_mw_per_hz = params_.p_rated_mw / (params_.f_nominal_hz * params_.droop_pu);
  if (f_hz < low_hz) {
    p_mw = (low_hz - f_hz) * slope_mw_per_hz;  // Δf < 0: −(|Δf| − DB)·(−1) > 0
  } else if (f_hz > high_hz) {
    p_mw = -(f_hz - high_hz) * slope_mw_per_hz;
  } else {
    return 0.0;  // inside the closed deadband (NaN also lands here)
  }
  return std::clamp(p_mw, -params_.reserve_down_mw, params_.reserve_up_mw);
}

double FcrDroop::DroopForFullActivation(double f_nominal_hz, double deadband_hz,
                                        double p_rated_mw, double reserve_mw, double f_full_hz) {
  param_check::Positive(kBlock, "f_nominal_hz", f_nominal_hz);
  param_check::NonNegative(kBlock, "deadband_hz", deadband_hz);
  param_check::Positive(kBlock, "p_rated_mw", p_rated_mw);
  param_check::Positive(kBlock, "reserve_mw", reserve_mw);
  const double beyond_hz = std::abs(f_nominal_hz - f_full_hz) - deadband_hz;
  if (!(beyond_hz > 0.0)) {
    param_check::Fail(kBlock, "f_full_hz", "outside f_nominal_hz ± deadband_hz", f_full_hz);
  }
  return beyond_hz * p_rated_mw / (f_nominal_hz * reserve_mw);
}

}  // namespace hpp
