#pragma once
// Rotor aerodynamics of a 3 MW horizontal-axis wind turbine.
//
//   P_aero = ½·ρ·A·v³·Cp(λ, β),   A = π·R²,   λ = ω·R / v  (tip-speed ratio)
//
// Cp(λ, β) is the usual exponential fit of a three-bladed rotor (β = pitch in degrees):
//   1/λ_i = 1/(λ + 0.08·β) − 0.035/(β³ + 1)
//   Cp    = 0.5176·(116/λ_i − 0.4·β − 5)·exp(−21/λ_i) + 0.0068·λ
// Its maximum at β = 0 is Cp_max ≈ 0.48 at λ_opt ≈ 8.1 (found numerically at construction,
// see optimal_tip_speed_ratio()). Handling of the edges: λ ≤ 0 or v ≤ 0 gives Cp = 0 and
// P = 0; negative Cp (very high λ or β) is clamped to 0, so the rotor never motors; a
// negative pitch is treated as 0.
//
// Default rotor: R = 46 m, ρ = 1.225 kg/m³, rated 3 MW. Rated wind (where ½ρAv³Cp_max
// reaches rated) v_rated = (P_rated/(½ρA·Cp_max))^(1/3) ≈ 11.5 m/s; rated rotor speed
// ω_rated = λ_opt·v_rated/R ≈ 2.03 rad/s ≈ 19.4 rpm, so that the optimal-tracking curve
// reaches rated power exactly at rated speed.
//
// Available power (two models, chosen in WindTurbineParams):
//   Cp curve:     P_avail(v) = min(P_rated, max_λ ½ρAv³Cp(λ,0)) = min(P_rated, ½ρAv³Cp_max)
//   generic lag:  P_gen(v) = P_rated·min(1, (v/v_rated)³), passed through a lag by the caller.
// No cut-in / cut-out logic: operation between about 4 and 25 m/s is assumed.
//
// Inputs: wind speed v [m/s], rotor speed ω [rad/s], pitch β [deg]. Outputs in MW.

namespace hpp {

struct AerodynamicsParams {
  double rated_power_mw = 3.0;
  double rotor_radius_m = 46.0;
  double air_density_kg_m3 = 1.225;
  void Validate() const;
};

// Cp(λ, β) as above, clamped to >= 0; λ dimensionless, β in degrees.
double PowerCoefficient(double tip_speed_ratio, double pitch_deg);

class Aerodynamics {
 public:
  explicit Aerodynamics(const AerodynamicsParams& params);

  // λ = ω·R/v (0 for v <= 0).
  double TipSpeedRatio(double rotor_speed_rad_s, double wind_m_s) const;
  // ½ρAv³Cp(λ, β) in MW, >= 0.
  double AeroPowerMw(double wind_m_s, double rotor_speed_rad_s, double pitch_deg) const;
  // Cp-curve available power min(P_rated, ½ρAv³Cp_max) in MW.
  double AvailablePowerMw(double wind_m_s) const;
  // Generic model before its lag: P_rated·min(1, (v/v_rated)³) in MW.
  double GenericAvailablePowerMw(double wind_m_s) const;
  // Rotor speed at λ_opt for wind v: λ_opt·v/R [rad/s] (not capped at rated).
  double OptimalRotorSpeedRadS(double wind_m_s) const;

  double optimal_tip_speed_ratio() const { return lambda_opt_; }
  double max_power_coefficient() const { return cp_max_; }
  double rated_wind_m_s() const { return v_rated_m_s_; }
  double rated_rotor_speed_rad_s() const { return omega_rated_rad_s_; }
  double swept_area_m2() const { return area_m2_; }
  const AerodynamicsParams& params() const { return params_; }

 private:
  AerodynamicsParams params_;
  double area_m2_ = 0.0;
  double lambda_opt_ = 0.0;
  double cp_max_ = 0.0;
  double v_rated_m_s_ = 0.0;
  double omega_rated_rad_s_ = 0.0;
};

}  // namespace hpp
