#pragma once
// Single-bus power system: aggregated swing equation, a reheat steam fleet, a hydro fleet, a
// non-governed remainder and secondary control (AGC). Per unit on a system base (default
// 1000 MW, f_n = 50 Hz); Δf in pu of f_n. After Das et al. (the paper's ref. for the grid) and
// SPEC §5.
//
// Swing (load self-regulation D):
//   2H·dΔf/dt = ΔP_m,steam + ΔP_m,hydro + ΔP_HPP − ΔP_L − P_lost − D·Δf
// Each governed fleet i (share c_i of the system base, droop R_i) sees, in pu of its OWN rating,
//   u_i = −Δf/R_i + a_i·ΔP_ref/c_i
// and delivers ΔP_m,i = c_i·y_i (system pu), so its droop contribution scales with its share.
// Reheat steam (own pu):   y = 1/(1+Tg·s) · 1/(1+Tch·s) · (1+F_HP·Trh·s)/(1+Trh·s) · u
//   states x_gov, x_ch, x_rh with Tg·ẋ_gov = u − x_gov, Tch·ẋ_ch = x_gov − x_ch,
//   Trh·ẋ_rh = x_ch − x_rh, y = F_HP·x_ch + (1 − F_HP)·x_rh.
// Hydro (own pu):          y = 1/(1+Tg·s) · (1+Tr·s)/(1+(Rt/R)·Tr·s) · (1−Tw·s)/(1+0.5·Tw·s) · u
//   states x_servo, x_td, x_pen with Ta = (Rt/R)·Tr:
//   Tg·ẋ_servo = u − x_servo; Ta·ẋ_td = x_servo − x_td; g = (Tr/Ta)·x_servo + (1 − Tr/Ta)·x_td;
//   0.5·Tw·ẋ_pen = g − x_pen; y = 3·x_pen − 2·g (the non-minimum-phase penstock).
// AGC (integral, on when switched on):  dΔP_ref/dt = −Ki·Δf ; held (frozen) while off.
//   Distributed by participation a_i (default = shares, normalised over fleets still in service).
// Non-governed share 1 − c_steam − c_hydro: no primary response (its inertia is in H).
//
// Discretisation: classical RK4 with the inputs (ΔP_HPP, ΔP_L) held over each sub-step; a
// Step of dt is split into sub-steps of at most max_substep_s (default 1 ms), and scheduled
// events split the sub-steps so each event acts exactly at its SimTime.
//
// Events: load step (+ = more load, pu), AGC on/off, trip of a fraction of a fleet. A trip of
// fraction φ of fleet i removes its output c_i·φ·(loading_i + y_i) at once (added to P_lost)
// and scales its share to c_i·(1 − φ); its remaining units keep their state.
//
// Inputs per step: HPP PoC active power in MW. ΔP_HPP = (P_HPP − P_HPP,0)/S_base where
// P_HPP,0 is the value given to InitialState (the HPP's pre-event output is part of the
// initial balance).
// Outputs: f_hz, Δf (pu and Hz), RoCoF (Hz/s, instantaneous dΔf/dt·f_n at the end of the step
// with the last input), mechanical power deviations per fleet (system pu), AGC state.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/time/sim_time.h"

namespace hpp {

enum class GovernedUnit { kSteam = 0, kHydro = 1 };

struct PowerSystemEvent {
  enum class Kind { kLoadStep, kAgcOn, kAgcOff, kUnitTrip };
  SimTime at;
  Kind kind = Kind::kLoadStep;
  double load_step_pu = 0.0;                   // kLoadStep: + = extra load (system pu)
  GovernedUnit unit = GovernedUnit::kSteam;    // kUnitTrip: which fleet
  double trip_fraction = 1.0;                  // kUnitTrip: fraction of that fleet, (0, 1]

  static PowerSystemEvent LoadStep(SimTime t, double dp_pu);
  static PowerSystemEvent AgcOn(SimTime t);
  static PowerSystemEvent AgcOff(SimTime t);
  static PowerSystemEvent Trip(SimTime t, GovernedUnit unit, double fraction = 1.0);
};

struct PowerSystemParams {
  double base_mw = 1000.0;            // system base S_base
  double f_nominal_hz = 50.0;         // f_n
  double inertia_h_s = 4.0;           // H on the system base
  double damping_d_pu = 0.5;          // D, pu power per pu frequency (1 %/Hz at 50 Hz)

  double steam_share = 0.5;           // c_steam of the system base
  double steam_droop_r_pu = 0.05;     // R
  double steam_governor_time_constant_s = 0.2;  // Tg
  double steam_chest_time_constant_s = 0.3;     // Tch
  double steam_reheat_time_constant_s = 7.0;    // Trh
  double steam_hp_fraction = 0.3;               // F_HP in [0, 1]
  double steam_loading_pu = 0.8;      // pre-event output, pu of own rating (only for trips)

  double hydro_share = 0.3;           // c_hydro
  double hydro_droop_r_pu = 0.05;     // R (permanent droop)
  double hydro_servo_time_constant_s = 0.5;     // Tg
  double hydro_transient_droop_pu = 0.38;       // Rt
  double hydro_reset_time_s = 5.0;              // Tr
  double hydro_water_time_s = 1.0;              // Tw
  double hydro_loading_pu = 0.8;      // pre-event output, pu of own rating (only for trips)

  double agc_gain_ki = 0.5;           // Ki, pu power / (pu frequency · s)
  // AGC participation of the fleets (≥ 0, normalised over fleets in service, sum > 0).
  // Negative = use the fleet's share (the default).
  double agc_participation_steam = -1.0;
  double agc_participation_hydro = -1.0;

  double max_substep_s = 1e-3;        // RK4 sub-step bound, (0, 0.01]

  // Scheduled events; need not be sorted (the block keeps a sorted copy).
  std::vector<PowerSystemEvent> events;

  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct PowerSystemState {
  SimTime t;                 // time of this state
  std::size_t next_event = 0;  // index into the block's sorted event list

  double df_pu = 0.0;        // Δf
  double x_steam_gov = 0.0, x_steam_ch = 0.0, x_steam_rh = 0.0;       // own pu
  double x_hydro_servo = 0.0, x_hydro_td = 0.0, x_hydro_pen = 0.0;    // own pu
  double agc_dp_ref_pu = 0.0;  // ΔP_ref (system pu)
  bool agc_on = false;

  double load_dp_pu = 0.0;     // ΔP_L applied so far
  double lost_generation_pu = 0.0;  // P_lost from trips
  double steam_share = 0.0;    // shares still in service (set by InitialState)
  double hydro_share = 0.0;

  double p_hpp_initial_mw = 0.0;  // P_HPP,0
  double last_p_hpp_mw = 0.0;     // last input (for outputs)
};

struct PowerSystemInput {
  double p_hpp_mw = 0.0;  // HPP PoC active power, held over the step
};

struct PowerSystemOutput {
  double f_hz = 50.0;
  double df_pu = 0.0;
  double df_hz = 0.0;
  double rocof_hz_per_s = 0.0;
  double p_mech_steam_pu = 0.0;  // ΔP_m of the steam fleet, system pu
  double p_mech_hydro_pu = 0.0;  // ΔP_m of the hydro fleet, system pu
  double p_hpp_pu = 0.0;         // ΔP_HPP, system pu
  double load_dp_pu = 0.0;
  double lost_generation_pu = 0.0;
  double agc_dp_ref_pu = 0.0;
  bool agc_on = false;
};

class PowerSystem {
 public:
  explicit PowerSystem(const PowerSystemParams& params);

  // Steady state at t0 (Δf = 0, all deviations zero) with the HPP delivering p_hpp_initial_mw.
  PowerSystemState InitialState(double p_hpp_initial_mw = 0.0, SimTime t0 = kZeroTime) const;

  // Advances the state from state.t to state.t + dt (dt ≥ 0), applying every scheduled event
  // with time ≤ the end of the step at its exact time. Events before state.t that were not
  // applied yet act at the start. Returns the outputs at the end of the step. No allocation.
  PowerSystemOutput Step(PowerSystemState& state, const PowerSystemInput& input, SimTime dt) const;

  // Applies one event now (operator commands that arrive at run time). Throws
  // std::invalid_argument for a bad load step or trip fraction.
  void ApplyEvent(PowerSystemState& state, const PowerSystemEvent& event) const;

  // Outputs for the state as it is, with HPP power p_hpp_mw.
  PowerSystemOutput Output(const PowerSystemState& state, double p_hpp_mw) const;

  const PowerSystemParams& params() const { return params_; }

 private:
  struct Derivative;
  Derivative Rates(const PowerSystemState& s, double p_hpp_pu) const;
  void RungeKuttaStep(PowerSystemState& s, double p_hpp_pu, double h_s) const;
  double SteamOutputOwnPu(const PowerSystemState& s) const;
  double HydroGateOwnPu(const PowerSystemState& s) const;
  double HydroOutputOwnPu(const PowerSystemState& s) const;

  PowerSystemParams params_;  // events sorted by time (stable)
};

// Quasi-steady frequency deviation after a load step (primary control only, no AGC, no
// trips): Δf = −ΔP_L / (D + Σ c_i/R_i), in pu and in Hz.
double QuasiSteadyDeviationPu(const PowerSystemParams& params, double load_step_pu);
double QuasiSteadyDeviationHz(const PowerSystemParams& params, double load_step_pu);

}  // namespace hpp
