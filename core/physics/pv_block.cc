#include "core/physics/pv_block.h"

#include <algorithm>

#include "core/physics/check.h"

namespace hpp {

namespace {
constexpr const char* kBlock = "PvBlock";

const PvBlockParams& Checked(const PvBlockParams& p) {
  p.Validate();
  return p;
}
}  // namespace

void PvBlockParams::Validate() const {
  using namespace physics_check;
  Positive(kBlock, "rated_mw", rated_mw);
  Positive(kBlock, "reference_irradiance_w_per_m2", reference_irradiance_w_per_m2);
  InRange(kBlock, "reference_ambient_c", reference_ambient_c, -50.0, 60.0);
  InRange(kBlock, "noct_c", noct_c, 20.0, 80.0);
  InRange(kBlock, "power_temperature_coefficient_per_k", power_temperature_coefficient_per_k,
          -0.02, 0.0);
  Positive(kBlock, "mppt_time_constant_s", mppt_time_constant_s);
  Positive(kBlock, "current_time_constant_s", current_time_constant_s);
  PositiveOrInf(kBlock, "ramp_rate_mw_per_s", ramp_rate_mw_per_s);
}

PvBlock::PvBlock(const PvBlockParams& params)
    : params_(Checked(params)),
      mppt_(FirstOrderLagParams{.time_constant_s = params.mppt_time_constant_s}),
      ramp_(RateLimiterParams{.rise_per_s = params.ramp_rate_mw_per_s,
                              .fall_per_s = params.ramp_rate_mw_per_s}),
      current_(FirstOrderLagParams{.time_constant_s = params.current_time_constant_s}) {}

double PvBlock::CellTemperatureC(double irradiance_w_per_m2, double ambient_c) const {
  const double g = std::max(0.0, irradiance_w_per_m2);
  return ambient_c + (params_.noct_c - 20.0) / 800.0 * g;
}

double PvBlock::StaticAvailablePowerMw(double irradiance_w_per_m2, double ambient_c) const {
  const double g = std::max(0.0, irradiance_w_per_m2);
  const double t_cell = CellTemperatureC(g, ambient_c);
  const double t_cell_ref =
      CellTemperatureC(params_.reference_irradiance_w_per_m2, params_.reference_ambient_c);
  const double p = params_.rated_mw * (g / params_.reference_irradiance_w_per_m2) *
                   (1.0 + params_.power_temperature_coefficient_per_k * (t_cell - t_cell_ref));
  return std::clamp(p, 0.0, params_.rated_mw);
}

PvBlockState PvBlock::InitialState(const PvBlockInput& in) const {
  const double avail = StaticAvailablePowerMw(in.irradiance_w_per_m2, in.ambient_c);
  const double p = std::min(std::clamp(in.p_order_mw, 0.0, params_.rated_mw), avail);
  return PvBlockState{FirstOrderLagState{avail}, RateLimiterState{p}, FirstOrderLagState{p}};
}

PvBlockOutput PvBlock::Step(PvBlockState& s, const PvBlockInput& in, double dt_s) const {
  PvBlockOutput out;
  out.cell_temperature_c = CellTemperatureC(in.irradiance_w_per_m2, in.ambient_c);
  const double avail_static = StaticAvailablePowerMw(in.irradiance_w_per_m2, in.ambient_c);
  const double avail = std::max(0.0, mppt_.Step(s.available, avail_static, dt_s));
  const double order = std::min(std::clamp(in.p_order_mw, 0.0, params_.rated_mw), avail);
  const double cmd = std::min(ramp_.Step(s.order, order, dt_s), avail);
  const double p = std::clamp(current_.Step(s.current, cmd, dt_s), 0.0, avail);
  s.current.y = p;
  out.p_mw = p;
  out.p_available_mw = avail;
  out.reserve_up_mw = avail - p;
  return out;
}

}  // namespace hpp
