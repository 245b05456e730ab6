#pragma once
// Assembled Type 4 wind turbine (default 3 MW): aerodynamics + two-mass drive train +
// turbine control (torque and pitch) + converter active-power chain (δ1…δ6).
//
// Signal flow per internal sub-step h (≤ substep_s, default 0.25 ms; the converter splits h
// further into its own ≤ 0.1 ms sub-steps), all in pu of rating:
//   ω_ref   = min(1, (1 + speed_margin_pu)·ω_opt(v)/ω_rated)   pitch speed reference
//   β       = PitchControl(ω_gen − ω_ref)                        [deg]
//   P_aero  = ½ρAv³Cp(λ(ω_wtr, v), β),   T_aero = P_aero/ω_wtr
//   P_tc    = min(1, ω_gen³)                                     torque control (optimal
//             tracking: in pu, k_opt·ω³ reaches 1 at ω = 1 because ω_rated = λ_opt·v_rated/R)
//   P_conv* = min(P_order, P_tc)                                 converter order
//   P_out   = WtConverter(P_conv*),  T_gen = P_msc/ω_gen
//   DriveTrain(T_aero, T_gen)
// Free operation (P_order ≥ P_avail): below rated the rotor settles at ω_opt (λ_opt, β = 0);
// above rated the pitch holds ω = 1 pu and P = 1 pu. Derated (P_order < P_avail): the
// rotor speeds up to ω_ref (a little above ω_opt, or rated) and the pitch spills the excess.
// Releasing the reserve (raising P_order) is met by the converter at once from kinetic
// energy; the pitch then moves back in. The effective wind speed is assumed known to the
// turbine controller (ideal wind estimator). Torques use ω clamped to ≥ min_speed_pu.
//
// Generic lag model (available_power_model = kGenericLag): no mechanics; the available
// power P_rated·min(1,(v/v_rated)³) passes a lag generic_lag_s and caps the converter order;
// the reported speed is min(1, ω_opt/ω_rated) and the pitch 0.
//
// Inputs per step: wind speed v [m/s] (constant or from a caller's series, see
// WindSpeedSeries), power order from the asset controller [MW], dt [s].
// Outputs: p_mw (grid side, in [0, order]), p_available_mw, rotor speed [pu], pitch [deg],
// v_dc [pu].

#include <utility>
#include <vector>

#include "core/control/first_order_lag.h"
#include "core/physics/wind/aerodynamics.h"
#include "core/physics/wind/drive_train.h"
#include "core/physics/wind/pitch_control.h"
#include "core/physics/wind/wt_converter.h"

namespace hpp {

enum class AvailablePowerModel { kCpCurve, kGenericLag };

struct WindTurbineParams {
  AerodynamicsParams aerodynamics;  // rated_power_mw sets the turbine rating
  DriveTrainParams drive_train;     // omega_base_rad_s is replaced by the rated rotor speed
  PitchControlParams pitch;
  WtConverterParams converter;
  AvailablePowerModel available_power_model = AvailablePowerModel::kCpCurve;
  double generic_lag_s = 1.0;      // lag of the generic available-power model
  double speed_margin_pu = 0.02;   // derated below rated: ω_ref = (1 + margin)·ω_opt
  double min_speed_pu = 0.3;       // floor used to turn power into torque
  double substep_s = 0.25e-3;      // internal step of the coupled model
  void Validate() const;
};

struct WindTurbineState {
  DriveTrainState drive_train;
  PitchControlState pitch;
  WtConverterState converter;
  FirstOrderLagState generic_available;  // generic model: lagged P_avail [pu]
};

struct WindTurbineOutput {
  double p_mw = 0.0;            // grid-side active power
  double p_available_mw = 0.0;  // available power at this wind
  double rotor_speed_pu = 0.0;  // ω_wtr
  double pitch_deg = 0.0;
  double v_dc_pu = 1.0;
};

class WindTurbine {
 public:
  explicit WindTurbine(const WindTurbineParams& params);

  // Equilibrium for constant wind v and order p_order_mw (P = min(order, P_avail)):
  // speed and pitch from the control laws above (pitch by bisection on P_aero = P).
  WindTurbineState SteadyState(double wind_m_s, double p_order_mw) const;

  // Advances by dt_s with v and the order held; allocation-free.
  WindTurbineOutput Step(WindTurbineState& state, double wind_m_s, double p_order_mw,
                         double dt_s) const;

  // Output of a state without advancing it.
  WindTurbineOutput Output(const WindTurbineState& state, double wind_m_s) const;

  // Pitch speed reference ω_ref [pu] for wind v.
  double SpeedReferencePu(double wind_m_s) const;
  double AvailablePowerMw(double wind_m_s) const;
  double rated_power_mw() const { return params_.aerodynamics.rated_power_mw; }
  const Aerodynamics& aerodynamics() const { return aero_; }
  const DriveTrain& drive_train() const { return drive_train_; }
  const WtConverter& converter() const { return converter_; }
  const WindTurbineParams& params() const { return params_; }

 private:
  WindTurbineParams params_;
  Aerodynamics aero_;
  DriveTrain drive_train_;
  PitchControl pitch_;
  WtConverter converter_;
  FirstOrderLag generic_lag_;
};

// Piecewise-linear wind speed series (t_s, v_m_s), held constant outside its span.
class WindSpeedSeries {
 public:
  // Points sorted by strictly increasing time, at least one, speeds >= 0.
  explicit WindSpeedSeries(std::vector<std::pair<double, double>> points);
  double At(double t_s) const;

 private:
  std::vector<std::pair<double, double>> points_;
};

}  // namespace hpp
