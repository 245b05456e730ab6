#include "core/physics/wind/drive_train.h"

#include <algorithm>
#include <cmath>

#include "core/physics/wind/wind_check.h"

namespace hpp {

void DriveTrainParams::Validate() const {
  constexpr const char* kBlock = "DriveTrain";
  wind_check::PositiveFinite(kBlock, "h_wtr_s", h_wtr_s);
  wind_check::PositiveFinite(kBlock, "h_gen_s", h_gen_s);
  wind_check::PositiveFinite(kBlock, "k_drt_pu_per_rad", k_drt_pu_per_rad);
  wind_check::NonNegativeFinite(kBlock, "c_drt_pu", c_drt_pu);
  wind_check::PositiveFinite(kBlock, "omega_base_rad_s", omega_base_rad_s);
  wind_check::PositiveFinite(kBlock, "max_substep_s", max_substep_s);
}

DriveTrain::DriveTrain(const DriveTrainParams& params) : params_(params) {
  params_.Validate();
}

double DriveTrain::ShaftTorquePu(const DriveTrainState& state) const {
  return params_.k_drt_pu_per_rad * state.theta_rad +
         params_.c_drt_pu * (state.omega_wtr_pu - state.omega_gen_pu);
}

double DriveTrain::Step(DriveTrainState& state, double t_aero_pu, double t_gen_pu,
                        double dt_s) const {
  if (!(dt_s > 0.0)) return ShaftTorquePu(state);
  const int n = static_cast<int>(std::ceil(dt_s / params_.max_substep_s - 1e-9));
  const double h = dt_s / n;
  const double inv_2hw = 1.0 / (2.0 * params_.h_wtr_s);
  const double inv_2hg = 1.0 / (2.0 * params_.h_gen_s);
  for (int i = 0; i < n; ++i) {
    const double t_shaft = ShaftTorquePu(state);
    state.omega_wtr_pu = std::max(0.0, state.omega_wtr_pu + h * inv_2hw * (t_aero_pu - t_shaft));
    state.omega_gen_pu = std::max(0.0, state.omega_gen_pu + h * inv_2hg * (t_shaft - t_gen_pu));
    state.theta_rad += h * params_.omega_base_rad_s * (state.omega_wtr_pu - state.omega_gen_pu);
  }
  return ShaftTorquePu(state);
}

DriveTrainState DriveTrain::SteadyState(double torque_pu, double speed_pu) const {
  DriveTrainState s;
  s.omega_wtr_pu = speed_pu;
  s.omega_gen_pu = speed_pu;
  s.theta_rad = torque_pu / params_.k_drt_pu_per_rad;
  return s;
}

double DriveTrain::EnergyPuS(const DriveTrainState& state) const {
  return params_.h_wtr_s * state.omega_wtr_pu * state.omega_wtr_pu +
         params_.h_gen_s * state.omega_gen_pu * state.omega_gen_pu +
         params_.k_drt_pu_per_rad * state.theta_rad * state.theta_rad /
             (2.0 * params_.omega_base_rad_s);
}

double DriveTrain::ModeFrequencyRadS() const {
  const double inv_sum = 1.0 / (2.0 * params_.h_wtr_s) + 1.0 / (2.0 * params_.h_gen_s);
  return std::sqrt(params_.k_drt_pu_per_rad * params_.omega_base_rad_s * inv_sum);
}

double DriveTrain::ModeDampingRatio() const {
  const double inv_sum = 1.0 / (2.0 * params_.h_wtr_s) + 1.0 / (2.0 * params_.h_gen_s);
  return params_.c_drt_pu * inv_sum / (2.0 * ModeFrequencyRadS());
}

}  // namespace hpp
