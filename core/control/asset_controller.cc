#include "core/control/asset_controller.h"

#include <algorithm>

#include "core/control/param_check.h"

namespace hpp {

namespace {

constexpr const char* kBlock = "AssetController";

FirstOrderLagParams MakeLagParams(const AssetControllerParams& p) {
  p.Validate();
  FirstOrderLagParams lp;
  lp.time_constant_s = p.setpoint_lag_s;
  return lp;
}

RateLimiterParams MakeRampParams(const AssetControllerParams& p) {
  return RateLimiterParams{p.ramp_up_mw_per_s, p.ramp_down_mw_per_s};
}

}  // namespace

void AssetControllerParams::Validate() const {
  param_check::Positive(kBlock, "setpoint_lag_s", setpoint_lag_s);
  param_check::Finite(kBlock, "setpoint_lag_s", setpoint_lag_s);
  param_check::Positive(kBlock, "ramp_up_mw_per_s", ramp_up_mw_per_s);
  param_check::Positive(kBlock, "ramp_down_mw_per_s", ramp_down_mw_per_s);
  param_check::Finite(kBlock, "p_min_mw", p_min_mw);
  param_check::NotNan(kBlock, "setpoint_timeout_s", setpoint_timeout_s);
  param_check::Finite(kBlock, "safe_setpoint_mw", safe_setpoint_mw);
  fc.Validate();
}

AssetController::AssetController(const AssetControllerParams& params)
    : params_(params),
      lag_(MakeLagParams(params)),
      ramp_(MakeRampParams(params)),
      fc_(params.fc) {}

void AssetController::Reset(AssetControllerState& state, double p_setpoint_mw) const {
  state = AssetControllerState{};
  state.lag.y = p_setpoint_mw;
  state.ramp.y = p_setpoint_mw;
  state.setpoint_mw = p_setpoint_mw;
}

AssetControllerOutput AssetController::Step(AssetControllerState& state,
                                            const AssetControllerInput& in, double dt_s) const {
  AssetControllerOutput out;

  // 1. Watchdog.
  if (in.setpoint_received) {
    state.setpoint_mw = in.setpoint_mw;
    state.since_setpoint_s = 0.0;
    state.timed_out = false;
  } else {
    if (dt_s > 0.0) state.since_setpoint_s += dt_s;
    if (params_.setpoint_timeout_s > 0.0 && state.since_setpoint_s >= params_.setpoint_timeout_s) {
      state.timed_out = true;
    }
  }
  const double target_mw = state.timed_out ? params_.safe_setpoint_mw : state.setpoint_mw;
  out.watchdog_tripped = state.timed_out;

  // 2.–3. C_A1 then the ramp limit, setpoint path only.
  const double lagged_mw = lag_.Step(state.lag, target_mw, dt_s);
  out.p_setpoint_part_mw = ramp_.Step(state.ramp, lagged_mw, dt_s);

  // 4. Fast FC, not ramp-limited.
  const AssetFcOutput fc = fc_.Step(state.fc, in.f_hz, dt_s);
  out.p_d_mw = fc.p_d_mw;
  out.p_ffr_mw = fc.p_ffr_mw;
  out.p_fcr_mw = fc.p_fcr_mw;
  out.ffr_phase = fc.ffr_phase;

  // 5. Device limits; the available power wins over p_min.
  const double sum_mw = out.p_setpoint_part_mw + out.p_d_mw;
  const double clamped_mw = std::min(std::max(sum_mw, params_.p_min_mw), in.p_available_mw);
  out.limited = clamped_mw != sum_mw;
  out.p_order_mw = clamped_mw;
  return out;
}

void AssetController::ReplaceFcSettings(const AssetFcSettings& settings) {
  AssetFc replacement(settings);  // validates; throws before anything changes
  params_.fc = settings;
  fc_ = replacement;
}

}  // namespace hpp
