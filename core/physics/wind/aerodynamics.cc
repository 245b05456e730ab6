#include "core/physics/wind/aerodynamics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/physics/wind/wind_check.h"

namespace hpp {

void AerodynamicsParams::Validate() const {
  constexpr const char* kBlock = "Aerodynamics";
  wind_check::PositiveFinite(kBlock, "rated_power_mw", rated_power_mw);
  wind_check::PositiveFinite(kBlock, "rotor_radius_m", rotor_radius_m);
  wind_check::PositiveFinite(kBlock, "air_density_kg_m3", air_density_kg_m3);
}

double PowerCoefficient(double tip_speed_ratio, double pitch_deg) {
  if (!(tip_speed_ratio > 0.0)) return 0.0;
  const double beta = std::max(pitch_deg, 0.0);
  const double inv_lambda_i =
      1.0 / (tip_speed_ratio + 0.08 * beta) - 0.035 / (beta * beta * beta + 1.0);
  const double cp = 0.5176 * (116.0 * inv_lambda_i - 0.4 * beta - 5.0) *
                        std::exp(-21.0 * inv_lambda_i) +
                    0.0068 * tip_speed_ratio;
  return std::max(cp, 0.0);
}

Aerodynamics::Aerodynamics(const AerodynamicsParams& params) : params_(params) {
  params_.Validate();
  area_m2_ = std::numbers::pi * params_.rotor_radius_m * params_.rotor_radius_m;
  // Golden-section search for the maximum of Cp(λ, 0) on [2, 16] (unimodal there).
  const double inv_phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = 2.0;
  double b = 16.0;
  double c = b - inv_phi * (b - a);
  double d = a + inv_phi * (b - a);
  for (int i = 0; i < 100; ++i) {
    if (PowerCoefficient(c, 0.0) > PowerCoefficient(d, 0.0)) {
      b = d;
    } else {
      a = c;
    }
    c = b - inv_phi * (b - a);
    d = a + inv_phi * (b - a);
  }
  lambda_opt_ = 0.5 * (a + b);
  cp_max_ = PowerCoefficient(lambda_opt_, 0.0);
  const double half_rho_a = 0.5 * params_.air_density_kg_m3 * area_m2_;
  v_rated_m_s_ = std::cbrt(params_.rated_power_mw * 1e6 / (half_rho_a * cp_max_));
  omega_rated_rad_s_ = lambda_opt_ * v_rated_m_s_ / params_.rotor_radius_m;
}

double Aerodynamics::TipSpeedRatio(double rotor_speed_rad_s, double wind_m_s) const {
  if (!(wind_m_s > 0.0)) return 0.0;
  return rotor_speed_rad_s * params_.rotor_radius_m / wind_m_s;
}

double Aerodynamics::AeroPowerMw(double wind_m_s, double rotor_speed_rad_s,
                                 double pitch_deg) const {
  if (!(wind_m_s > 0.0)) return 0.0;
  const double cp = PowerCoefficient(TipSpeedRatio(rotor_speed_rad_s, wind_m_s), pitch_deg);
  const double v3 = wind_m_s * wind_m_s * wind_m_s;
  return 0.5 * params_.air_density_kg_m3 * area_m2_ * v3 * cp * 1e-6;
}

double Aerodynamics::AvailablePowerMw(double wind_m_s) const {
  if (!(wind_m_s > 0.0)) return 0.0;
  const double v3 = wind_m_s * wind_m_s * wind_m_s;
  const double p_mw = 0.5 * params_.air_density_kg_m3 * area_m2_ * v3 * cp_max_ * 1e-6;
  return std::min(params_.rated_power_mw, p_mw);
}

double Aerodynamics::GenericAvailablePowerMw(double wind_m_s) const {
  if (!(wind_m_s > 0.0)) return 0.0;
  const double r = std::min(1.0, wind_m_s / v_rated_m_s_);
  return params_.rated_power_mw * r * r * r;
}

double Aerodynamics::OptimalRotorSpeedRadS(double wind_m_s) const {
  if (!(wind_m_s > 0.0)) return 0.0;
  return lambda_opt_ * wind_m_s / params_.rotor_radius_m;
}

}  // namespace hpp
