#pragma once
// Asset controller power path of the paper's Fig. 8, without DDS:
//
//   P_order = C_A2( C_A1(P*_i) + P_d )
//
//   1. Watchdog: the setpoint used is the last received P*_i, or safe_setpoint_mw once no new
//      setpoint has arrived for setpoint_timeout_s (≤ 0 disables: hold the last one forever).
//   2. C_A1 = first-order lag on the setpoint, time constant setpoint_lag_s (default 0.1 s),
//      exact ZOH update (first_order_lag.h).
//   3. Ramp limit (part of C_A2) on the setpoint path ONLY: the lag output passes a rate
//      limiter (ramp_up_mw_per_s / ramp_down_mw_per_s). Moving to the safe setpoint after a
//      timeout therefore follows the same lag + ramp.
//   4. Add P_d = P_FFR + P_FCR from the local frequency (asset_fc.h). P_d bypasses the ramp
//      limiter: the paper requires fast FC to be unaffected by ramp-rate limits.
//   5. Limits (rest of C_A2): clamp to [p_min_mw, p_available_mw] where p_available_mw comes
//      from the device each step. If p_available_mw < p_min_mw, the available power wins.
//   Only the sum is clamped; the lag and ramp states follow P* and are not clamped. So
//   while p_available_mw < setpoint part the order sits at the available power, and when
//   the available power recovers the order follows it at the resource's own pace (not the
//   ramp). The watchdog timer counts double seconds from Reset or the last new setpoint.
//
// FFR/FCR keep working whatever the watchdog does (the plant controller may be gone).
// Inputs (AssetControllerInput): setpoint P*_i [MW] with a flag telling whether a new one
// arrived this step, local frequency [Hz], available power [MW]; dt [s].
// Outputs (AssetControllerOutput): P_order to the device [MW], P_d [MW] and its parts, the
// setpoint part after C_A1 and ramp [MW], and the watchdog state.
//
// Run-time FC settings (sent by the plant controller) are applied with ReplaceFcSettings,
// which validates first (strong guarantee) and never touches the caller's state, so a
// running FFR shot continues. This is the only mutating call; do not call it concurrently
// with Step.

#include <limits>

#include "core/control/asset_fc.h"
#include "core/control/first_order_lag.h"
#include "core/control/rate_limiter.h"

namespace hpp {

struct AssetControllerParams {
  double setpoint_lag_s = 0.1;  // C_A1 time constant, > 0
  double ramp_up_mw_per_s = std::numeric_limits<double>::infinity();    // > 0
  double ramp_down_mw_per_s = std::numeric_limits<double>::infinity();  // > 0 (magnitude)
  double p_min_mw = 0.0;  // device lower limit (negative for storage charging), finite
  double setpoint_timeout_s = 0.0;  // ≤ 0: hold the last setpoint forever
  double safe_setpoint_mw = 0.0;    // target after a timeout, finite
  AssetFcSettings fc;               // initial FC settings
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct AssetControllerState {
  FirstOrderLagState lag;       // C_A1 output
  RateLimiterState ramp;        // ramp-limited setpoint part
  AssetFcState fc;              // FFR shot
  double setpoint_mw = 0.0;     // last received P*_i
  double since_setpoint_s = 0.0;
  bool timed_out = false;
};

struct AssetControllerInput {
  double setpoint_mw = 0.0;         // P*_i
  bool setpoint_received = false;   // a new P*_i arrived this step (resets the watchdog)
  double f_hz = 50.0;               // local frequency measurement
  double p_available_mw = std::numeric_limits<double>::infinity();  // from the device
};

struct AssetControllerOutput {
  double p_order_mw = 0.0;       // to the device
  double p_setpoint_part_mw = 0.0;  // C_A1 + ramp output, before adding P_d
  double p_d_mw = 0.0;           // P_FFR + P_FCR (ground truth for diagnostics)
  double p_ffr_mw = 0.0;
  double p_fcr_mw = 0.0;
  FfrPhase ffr_phase = FfrPhase::kIdle;
  bool watchdog_tripped = false;  // running on safe_setpoint_mw
  bool limited = false;           // the [p_min, p_available] clamp was active
};

class AssetController {
 public:
  explicit AssetController(const AssetControllerParams& params);

  // Bumpless start: the setpoint path sits at p_setpoint_mw, watchdog fresh, FFR armed.
  void Reset(AssetControllerState& state, double p_setpoint_mw) const;

  AssetControllerOutput Step(AssetControllerState& state, const AssetControllerInput& in,
                             double dt_s) const;

  // Replaces the FC settings (validated first; on throw nothing changes).
  void ReplaceFcSettings(const AssetFcSettings& settings);

  const AssetControllerParams& params() const { return params_; }
  const AssetFc& fc() const { return fc_; }

 private:
  AssetControllerParams params_;
  FirstOrderLag lag_;
  RateLimiter ramp_;
  AssetFc fc_;
};

}  // namespace hpp
