#include "core/physics/battery.h"

#include <algorithm>
#include <cmath>

#include "core/physics/check.h"

namespace hpp {

namespace {
constexpr const char* kBlock = "Battery";

const BatteryParams& Checked(const BatteryParams& p) {
  p.Validate();
  return p;
}
}  // namespace

void BatteryParams::Validate() const {
  using namespace physics_check;
  Positive(kBlock, "rated_power_mw", rated_power_mw);
  Positive(kBlock, "energy_mwh", energy_mwh);
  Positive(kBlock, "order_time_constant_s", order_time_constant_s);
  Positive(kBlock, "current_time_constant_s", current_time_constant_s);
  InHalfOpenRange(kBlock, "charge_efficiency", charge_efficiency, 0.0, 1.0);
  InHalfOpenRange(kBlock, "discharge_efficiency", discharge_efficiency, 0.0, 1.0);
  InRange(kBlock, "soc_min", soc_min, 0.0, 1.0);
  InRange(kBlock, "soc_max", soc_max, 0.0, 1.0);
  if (!(soc_min < soc_max)) {
    Fail(kBlock, "soc_max", "> soc_min = " + Format(soc_min), soc_max);
  }
  InRange(kBlock, "soc_taper_band", soc_taper_band, 0.0, 0.5 * (soc_max - soc_min));
  InRange(kBlock, "initial_soc", initial_soc, 0.0, 1.0);
}

Battery::Battery(const BatteryParams& params)
    : params_(Checked(params)),
      order_(FirstOrderLagParams{.time_constant_s = params.order_time_constant_s}),
      current_(FirstOrderLagParams{.time_constant_s = params.current_time_constant_s}) {}

double Battery::DischargeLimitMw(double soc) const {
  const double room = soc - params_.soc_min;
  if (params_.soc_taper_band <= 0.0) return room > 0.0 ? params_.rated_power_mw : 0.0;
  return params_.rated_power_mw * std::clamp(room / params_.soc_taper_band, 0.0, 1.0);
}

double Battery::ChargeLimitMw(double soc) const {
  const double room = params_.soc_max - soc;
  if (params_.soc_taper_band <= 0.0) return room > 0.0 ? params_.rated_power_mw : 0.0;
  return params_.rated_power_mw * std::clamp(room / params_.soc_taper_band, 0.0, 1.0);
}

double Battery::DcPowerMw(double p_mw) const {
  return p_mw > 0.0 ? p_mw / params_.discharge_efficiency : p_mw * params_.charge_efficiency;
}

BatteryState Battery::InitialState(double p0_mw) const {
  const double soc = params_.initial_soc;
  const double p = std::clamp(p0_mw, -ChargeLimitMw(soc), DischargeLimitMw(soc));
  return BatteryState{FirstOrderLagState{p}, FirstOrderLagState{p}, soc};
}

BatteryOutput Battery::Step(BatteryState& s, double p_order_mw, double dt_s) const {
  const double lim_dis = DischargeLimitMw(s.soc);
  const double lim_ch = ChargeLimitMw(s.soc);
  const double p_old = s.current.y;

  const double ord = std::clamp(p_order_mw, -lim_ch, lim_dis);
  // Exact solution of the cascade over the step for the order held constant:
  //   x(h) − u = (x0 − u)·e1,  p(h) − u = (p0 − u)·e2 + (x0 − u)·T_ord/(T_ord − T_i)·(e1 − e2)
  // with e1 = e^{−h/T_ord}, e2 = e^{−h/T_i} (limit (x0 − u)·(h/T)·e^{−h/T} for T_ord = T_i).
  const double ex = s.order.y - ord;
  const double ep = p_old - ord;
  const double e1 = 1.0 - order_.Alpha(dt_s);
  const double e2 = 1.0 - current_.Alpha(dt_s);
  const double t1 = params_.order_time_constant_s;
  const double t2 = params_.current_time_constant_s;
  double cross = 0.0;
  if (std::abs(t1 - t2) > 1e-9 * std::max(t1, t2)) {
    cross = t1 / (t1 - t2) * (e1 - e2);
  } else if (dt_s > 0.0) {
    cross = dt_s / t2 * e2;
  }
  s.order.y = std::clamp(ord + ex * e1, -lim_ch, lim_dis);
  double p_new = std::clamp(ord + ep * e2 + ex * cross, -lim_ch, lim_dis);

  if (dt_s > 0.0) {
    const double e_mws = 3600.0 * params_.energy_mwh;  // MW·s per unit SOC
    const double k = 0.5 * dt_s / e_mws;
    double soc_new = s.soc - k * (DcPowerMw(p_old) + DcPowerMw(p_new));
    if (soc_new < params_.soc_min && p_new > 0.0 && s.soc >= params_.soc_min) {
      // Largest end power that lands on SOC_min (trapezoid solved for the end DC power).
      const double dc_end = std::max(0.0, (s.soc - params_.soc_min) / k - DcPowerMw(p_old));
      p_new = std::min(p_new, dc_end * params_.discharge_efficiency);
      soc_new = std::max(params_.soc_min, s.soc - k * (DcPowerMw(p_old) + DcPowerMw(p_new)));
    } else if (soc_new > params_.soc_max && p_new < 0.0 && s.soc <= params_.soc_max) {
      const double dc_end = std::min(0.0, (s.soc - params_.soc_max) / k - DcPowerMw(p_old));
      p_new = std::max(p_new, dc_end / params_.charge_efficiency);
      soc_new = std::min(params_.soc_max, s.soc - k * (DcPowerMw(p_old) + DcPowerMw(p_new)));
    }
    s.soc = std::clamp(soc_new, 0.0, 1.0);
  }
  s.current.y = p_new;

  BatteryOutput out;
  out.p_mw = p_new;
  out.soc = s.soc;
  out.p_discharge_available_mw = DischargeLimitMw(s.soc);
  out.p_charge_available_mw = ChargeLimitMw(s.soc);
  return out;
}

}  // namespace hpp
