#pragma once
// PV block in the style of the WECC generic models REGC_A (converter) / REEC_B (electrical
// control) with a simple array model in front: the active-power path only.
//
// Array (static, per step):
//   T_cell = T_amb + (NOCT − 20 °C)/(800 W/m²) · G                         (NOCT model)
//   P_array = P_rated · (G/G_ref) · (1 + γ·(T_cell − T_cell,ref)),  γ = −0.35 %/K
//   T_cell,ref = T_amb,ref + (NOCT − 20)/800 · G_ref
//   P_avail,static = clamp(P_array, 0, P_rated)
// i.e. P_rated is the inverter (AC) rating and the array delivers exactly P_rated at the
// reference condition G_ref = 1000 W/m², T_amb,ref = 25 °C (so T_cell,ref = 56.25 °C with
// NOCT 45 °C); colder or brighter conditions are clipped at the inverter rating.
//
// Dynamics (inputs held over the step; lags are exact ZOH, FirstOrderLag):
//   P_avail = 1/(1 + T_mppt·s) · P_avail,static         DC-voltage/MPPT tracking, T_mppt 0.1 s
//   P_cmd   = min(RateLimit(min(clamp(P_order, 0, P_rated), P_avail)), P_avail)
//             ramp limit ±ramp_rate_mw_per_s on the order (default 15 MW/s = 5 pu/s on 3 MW:
//             0 → rated in 0.2 s, fast enough for FFR full activation ≤ 0.7 s). The ramp acts
//             on the order bounded by the available power, so releasing a reserve or a rise
//             of irradiance in MPPT mode is ramp-limited, while a fall of available power
//             passes at once (the outer min): the array cannot be held up.
//   P       = clamp(1/(1 + T_i·s) · P_cmd, 0, P_avail)   converter current lag T_i 0.02 s; the
//             clamp keeps the output at or below the available power and never negative.
// Curtailed operation (P_order < P_avail) leaves an upward reserve P_avail − P.
//
// Inputs: power order P_order (MW), irradiance G (W/m², negative read as 0), ambient
// temperature T_amb (°C), step dt_s (s); all finite (the caller rejects bad samples).
// Outputs: P (MW), P_avail (MW, the tracked value), reserve up (MW), T_cell (°C).

#include "core/control/first_order_lag.h"
#include "core/control/rate_limiter.h"

namespace hpp {

struct PvBlockParams {
  double rated_mw = 3.0;                            // inverter rating P_rated
  double reference_irradiance_w_per_m2 = 1000.0;    // G_ref
  double reference_ambient_c = 25.0;                // T_amb,ref
  double noct_c = 45.0;                             // nominal operating cell temperature
  double power_temperature_coefficient_per_k = -0.0035;  // γ, in [−0.02, 0]
  double mppt_time_constant_s = 0.1;                // T_mppt
  double current_time_constant_s = 0.02;            // T_i
  double ramp_rate_mw_per_s = 15.0;                 // up and down; +inf = no limit
  void Validate() const;
};

struct PvBlockState {
  FirstOrderLagState available;  // P_avail (MW)
  RateLimiterState order;        // ramp-limited order (MW)
  FirstOrderLagState current;    // P (MW)
};

struct PvBlockInput {
  double p_order_mw = 0.0;
  double irradiance_w_per_m2 = 0.0;
  double ambient_c = 25.0;
};

struct PvBlockOutput {
  double p_mw = 0.0;
  double p_available_mw = 0.0;
  double reserve_up_mw = 0.0;
  double cell_temperature_c = 0.0;
};

class PvBlock {
 public:
  explicit PvBlock(const PvBlockParams& params);

  // Settled state for a constant input (no start-up transient).
  PvBlockState InitialState(const PvBlockInput& input) const;

  PvBlockOutput Step(PvBlockState& state, const PvBlockInput& input, double dt_s) const;

  double CellTemperatureC(double irradiance_w_per_m2, double ambient_c) const;
  double StaticAvailablePowerMw(double irradiance_w_per_m2, double ambient_c) const;

  const PvBlockParams& params() const { return params_; }

 private:
  PvBlockParams params_;
  FirstOrderLag mppt_;
  RateLimiter ramp_;
  FirstOrderLag current_;
};

}  // namespace hpp
