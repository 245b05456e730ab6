#pragma once
// Battery energy storage in the style of the WECC generic models REEC_C (electrical control
// with BMS/SOC) / REGC_A (converter): the active-power path only. AC power p > 0 discharges
// into the grid, p < 0 charges.
//
// Power path (order held over the step; the two-lag cascade is advanced with its exact
// solution for a held input, so samples match the continuous response at any dt):
//   p_ord,lim = clamp(P_order, −P_ch,max(SOC), +P_dis,max(SOC))
//   x  = 1/(1 + T_ord·s) · p_ord,lim     power-order (REEC_C Pref) lag, T_ord 0.01 s
//   p  = 1/(1 + T_i·s) · x               converter current lag (REGC_A), T_i 0.02 s
//   both lag states are clamped to [−P_ch,max, P_dis,max] every step (the current limit).
//   Order-to-output: 1/((1 + T_ord·s)(1 + T_i·s)); step response
//   1 − (T_ord·e^{−t/T_ord} − T_i·e^{−t/T_i})/(T_ord − T_i).
// Limits (BMS): P_dis,max = P_rated·clamp((SOC − SOC_min)/b, 0, 1),
//               P_ch,max  = P_rated·clamp((SOC_max − SOC)/b, 0, 1),
//   a linear taper over a band b (default 0.02 of SOC) so the power goes smoothly to 0 at
//   SOC_min (no discharge at SOC ≤ 0.1) and at SOC_max (no charge at SOC ≥ 0.9), like the CV
//   phase of a real BMS; b = 0 gives a hard cut-off. Inside the band the SOC approaches its
//   limit exponentially and never crosses it.
// SOC (BMS integration):
//   dSOC/dt = −P_dc/(3600·E),  P_dc = p/η_dis when p > 0 (the cells give more than the grid
//   gets), P_dc = p·η_ch when p < 0 (the cells get less than the grid gives); E in MWh,
//   η_dis = η_ch = 0.95 by default (a 90 % round trip). Integrated with the trapezoidal rule
//   over the output at the start and end of the step (each end with its own sign's
//   efficiency). If a long step would still carry the SOC past a limit, the end power is
//   reduced so the SOC lands on the limit (and the SOC is finally clamped to it).
//
// Input: power order P_order (MW, finite), step dt_s (s).
// Outputs: p (MW AC), SOC, available discharge power P_dis,max and charge power P_ch,max (MW,
// both ≥ 0) at the new SOC.

#include "core/control/first_order_lag.h"

namespace hpp {

struct BatteryParams {
  double rated_power_mw = 5.0;            // converter / current limit, both directions
  double energy_mwh = 5.0;                // usable capacity E between SOC 0 and 1
  double order_time_constant_s = 0.01;    // T_ord
  double current_time_constant_s = 0.02;  // T_i
  double charge_efficiency = 0.95;        // η_ch in (0, 1]
  double discharge_efficiency = 0.95;     // η_dis in (0, 1]
  double soc_min = 0.1;
  double soc_max = 0.9;
  double soc_taper_band = 0.02;           // b, ≥ 0 and ≤ (soc_max − soc_min)/2
  double initial_soc = 0.5;               // in [0, 1]; outside [soc_min, soc_max] it can
                                          // only move back toward the band
  void Validate() const;
};

struct BatteryState {
  FirstOrderLagState order;    // x (MW)
  FirstOrderLagState current;  // p (MW)
  double soc = 0.5;
};

struct BatteryOutput {
  double p_mw = 0.0;
  double soc = 0.0;
  double p_discharge_available_mw = 0.0;
  double p_charge_available_mw = 0.0;
};

class Battery {
 public:
  explicit Battery(const BatteryParams& params);

  // At initial_soc, settled at p0_mw (limited by the SOC limits at that SOC).
  BatteryState InitialState(double p0_mw = 0.0) const;

  BatteryOutput Step(BatteryState& state, double p_order_mw, double dt_s) const;

  double DischargeLimitMw(double soc) const;
  double ChargeLimitMw(double soc) const;
  // DC power drawn from the cells for an AC power p_mw (see the header comment).
  double DcPowerMw(double p_mw) const;

  const BatteryParams& params() const { return params_; }

 private:
  BatteryParams params_;
  FirstOrderLag order_;
  FirstOrderLag current_;
};

}  // namespace hpp
