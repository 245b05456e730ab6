#include "core/physics/wind/wind_turbine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/physics/wind/wind_check.h"

namespace hpp {

void WindTurbineParams::Validate() const {
  constexpr const char* kBlock = "WindTurbine";
  aerodynamics.Validate();
  drive_train.Validate();
  pitch.Validate();
  converter.Validate();
  wind_check::PositiveFinite(kBlock, "generic_lag_s", generic_lag_s);
  wind_check::InRange(kBlock, "speed_margin_pu", speed_margin_pu, 0.0, 0.2);
  wind_check::InRange(kBlock, "min_speed_pu", min_speed_pu, 0.01, 1.0);
  wind_check::InRange(kBlock, "substep_s", substep_s, 1e-6, 1e-3);
}

namespace {
const WindTurbineParams& Checked(const WindTurbineParams& p) {
  p.Validate();
  return p;
}

DriveTrainParams DriveTrainWithBase(const DriveTrainParams& p, const Aerodynamics& aero) {
  DriveTrainParams out = p;
  out.omega_base_rad_s = aero.rated_rotor_speed_rad_s();
  return out;
}

FirstOrderLagParams GenericLagParams(const WindTurbineParams& p) {
  FirstOrderLagParams l;
  l.time_constant_s = p.generic_lag_s;
  l.y_min = 0.0;
  l.y_max = 1.0;
  return l;
}
}  // namespace

WindTurbine::WindTurbine(const WindTurbineParams& params)
    : params_(Checked(params)),
      aero_(params_.aerodynamics),
      drive_train_(DriveTrainWithBase(params_.drive_train, aero_)),
      pitch_(params_.pitch),
      converter_(params_.converter),
      generic_lag_(GenericLagParams(params_)) {}

double WindTurbine::SpeedReferencePu(double wind_m_s) const {
  const double omega_opt_pu =
      aero_.OptimalRotorSpeedRadS(wind_m_s) / aero_.rated_rotor_speed_rad_s();
  return std::min(1.0, (1.0 + params_.speed_margin_pu) * omega_opt_pu);
}

double WindTurbine::AvailablePowerMw(double wind_m_s) const {
  return params_.available_power_model == AvailablePowerModel::kCpCurve
             ? aero_.AvailablePowerMw(wind_m_s)
             : aero_.GenericAvailablePowerMw(wind_m_s);
}

WindTurbineState WindTurbine::SteadyState(double wind_m_s, double p_order_mw) const {
  const double rated = rated_power_mw();
  const double p_avail_pu = AvailablePowerMw(wind_m_s) / rated;
  const double p_pu = std::clamp(p_order_mw / rated, 0.0, p_avail_pu);
  const double omega_opt_pu =
      std::min(1.0, aero_.OptimalRotorSpeedRadS(wind_m_s) / aero_.rated_rotor_speed_rad_s());
  WindTurbineState s;
  s.converter = converter_.SteadyState(p_pu);
  s.generic_available.y = std::min(1.0, aero_.GenericAvailablePowerMw(wind_m_s) / rated);
  double omega_pu = omega_opt_pu;
  double beta_deg = 0.0;
  const bool free_below_rated = p_pu >= p_avail_pu * (1.0 - 1e-9) && omega_opt_pu < 1.0;
  if (params_.available_power_model == AvailablePowerModel::kCpCurve && !free_below_rated) {
    omega_pu = SpeedReferencePu(wind_m_s);
    const double omega_rad_s = omega_pu * aero_.rated_rotor_speed_rad_s();
    double lo = params_.pitch.pitch_min_deg;
    double hi = params_.pitch.pitch_max_deg;
    if (aero_.AeroPowerMw(wind_m_s, omega_rad_s, lo) <= p_pu * rated) {
      hi = lo;
    } else {
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (aero_.AeroPowerMw(wind_m_s, omega_rad_s, mid) > p_pu * rated) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
    }
    beta_deg = 0.5 * (lo + hi);
  }
  const double torque_pu = p_pu / std::max(omega_pu, params_.min_speed_pu);
  s.drive_train = drive_train_.SteadyState(torque_pu, omega_pu);
  s.pitch = pitch_.SteadyState(beta_deg);
  return s;
}

WindTurbineOutput WindTurbine::Output(const WindTurbineState& state, double wind_m_s) const {
  WindTurbineOutput out;
  const double rated = rated_power_mw();
  out.p_mw = state.converter.p_gsc.y * rated;
  out.v_dc_pu = state.converter.v_dc_pu;
  if (params_.available_power_model == AvailablePowerModel::kCpCurve) {
    out.p_available_mw = aero_.AvailablePowerMw(wind_m_s);
    out.rotor_speed_pu = state.drive_train.omega_wtr_pu;
    out.pitch_deg = state.pitch.actuator.y;
  } else {
    out.p_available_mw = state.generic_available.y * rated;
    out.rotor_speed_pu = std::min(
        1.0, aero_.OptimalRotorSpeedRadS(wind_m_s) / aero_.rated_rotor_speed_rad_s());
    out.pitch_deg = 0.0;
  }
  return out;
}

WindTurbineOutput WindTurbine::Step(WindTurbineState& state, double wind_m_s,
                                    double p_order_mw, double dt_s) const {
  if (dt_s > 0.0) {
    const double rated = rated_power_mw();
    const double order_pu = std::max(0.0, p_order_mw / rated);
    const int n = static_cast<int>(std::ceil(dt_s / params_.substep_s - 1e-9));
    const double h = dt_s / n;
    if (params_.available_power_model == AvailablePowerModel::kGenericLag) {
      const double target = std::min(1.0, aero_.GenericAvailablePowerMw(wind_m_s) / rated);
      for (int i = 0; i < n; ++i) {
        generic_lag_.Step(state.generic_available, target, h);
        converter_.Step(state.converter, std::min(order_pu, state.generic_available.y), h);
      }
    } else {
      const double omega_ref_pu = SpeedReferencePu(wind_m_s);
      const double omega_rated = aero_.rated_rotor_speed_rad_s();
      DriveTrainState& mech = state.drive_train;
      for (int i = 0; i < n; ++i) {
        const double beta = pitch_.Step(state.pitch, mech.omega_gen_pu - omega_ref_pu, h);
        const double p_aero_pu =
            aero_.AeroPowerMw(wind_m_s, mech.omega_wtr_pu * omega_rated, beta) / rated;
        const double t_aero_pu = p_aero_pu / std::max(mech.omega_wtr_pu, params_.min_speed_pu);
        const double w = mech.omega_gen_pu;
        const double p_tc_pu = std::min(1.0, w * w * w);
        converter_.Step(state.converter, std::min(order_pu, p_tc_pu), h);
        const double t_gen_pu =
            state.converter.p_msc.y / std::max(mech.omega_gen_pu, params_.min_speed_pu);
        drive_train_.Step(mech, t_aero_pu, t_gen_pu, h);
      }
    }
  }
  return Output(state, wind_m_s);
}

WindSpeedSeries::WindSpeedSeries(std::vector<std::pair<double, double>> points)
    : points_(std::move(points)) {
  if (points_.empty()) {
    throw std::invalid_argument("WindSpeedSeries: points must not be empty, got 0 points");
  }
  for (std::size_t i = 0; i < points_.size(); ++i) {
    wind_check::NonNegativeFinite("WindSpeedSeries", "wind_m_s", points_[i].second);
    if (i > 0 && !(points_[i].first > points_[i - 1].first)) {
      wind_check::Fail("WindSpeedSeries", "t_s (strictly increasing)",
                       "> previous time", points_[i].first);
    }
  }
}

double WindSpeedSeries::At(double t_s) const {
  if (t_s <= points_.front().first) return points_.front().second;
  if (t_s >= points_.back().first) return points_.back().second;
  const auto it = std::upper_bound(points_.begin(), points_.end(), t_s,
                                   [](double t, const auto& p) { return t < p.first; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = (t_s - a.first) / (b.first - a.first);
  return a.second + f * (b.second - a.second);
}

}  // namespace hpp
