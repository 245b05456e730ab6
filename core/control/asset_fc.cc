#include "core/control/asset_fc.h"

#include <string>
#include <utility>

#include "core/control/param_check.h"

namespace hpp {

namespace {

constexpr const char* kBlock = "AssetFc";

void CheckReserve(const char* name, const Reserve& r) {
  const std::string base(name);
  for (const auto& [field, value] :
       {std::pair{".ffr_mw", r.ffr_mw}, std::pair{".fcr_mw", r.fcr_mw},
        std::pair{".frr_mw", r.frr_mw}}) {
    const std::string full = base + field;
    param_check::NonNegative(kBlock, full, value);
    param_check::Finite(kBlock, full, value);
  }
}

double EffectiveDroop(const AssetFcSettings& s) {
  if (s.fcr_droop_pu.has_value()) return *s.fcr_droop_pu;
  if (s.reserve_up.fcr_mw > 0.0) {
    return FcrDroop::DroopForFullActivation(s.f_nominal_hz, s.fcr_deadband_hz, s.p_rated_mw,
                                            s.reserve_up.fcr_mw, s.fcr_full_activation_hz);
  }
  if (s.reserve_down.fcr_mw > 0.0) {
    return FcrDroop::DroopForFullActivation(s.f_nominal_hz, s.fcr_deadband_hz, s.p_rated_mw,
                                            s.reserve_down.fcr_mw,
                                            2.0 * s.f_nominal_hz - s.fcr_full_activation_hz);
  }
  return 1.0;  // no FCR reserve at all: output is clamped to 0, any droop will do
}

FcrDroopParams MakeFcrParams(const AssetFcSettings& s) {
  s.Validate();
  FcrDroopParams p;
  p.f_nominal_hz = s.f_nominal_hz;
  p.deadband_hz = s.fcr_deadband_hz;
  p.droop_pu = EffectiveDroop(s);
  p.p_rated_mw = s.p_rated_mw;
  p.reserve_up_mw = s.reserve_up.fcr_mw;
  p.reserve_down_mw = s.reserve_down.fcr_mw;
  return p;
}

FfrTrapezoidParams MakeFfrParams(const AssetFcSettings& s) {
  FfrTrapezoidParams p;
  p.f_nominal_hz = s.f_nominal_hz;
  p.deadband_hz = s.ffr_deadband_hz;
  p.height_up_mw = s.reserve_up.ffr_mw;
  p.height_down_mw = s.reserve_down.ffr_mw;
  p.rise_s = s.t_ffr.rise_s;
  p.duration_s = s.t_ffr.duration_s;
  p.fall_s = s.t_ffr.fall_s;
  p.rearm_s = s.ffr_rearm_s;
  return p;
}

}  // namespace

void AssetFcSettings::Validate() const {
  param_check::Positive(kBlock, "f_nominal_hz", f_nominal_hz);
  param_check::Finite(kBlock, "f_nominal_hz", f_nominal_hz);
  param_check::Positive(kBlock, "p_rated_mw", p_rated_mw);
  param_check::Finite(kBlock, "p_rated_mw", p_rated_mw);
  param_check::NonNegative(kBlock, "ffr_rearm_s", ffr_rearm_s);
  param_check::Finite(kBlock, "ffr_rearm_s", ffr_rearm_s);
  CheckReserve("reserve_up", reserve_up);
  CheckReserve("reserve_down", reserve_down);
  param_check::NonNegative(kBlock, "t_ffr.rise_s", t_ffr.rise_s);
  param_check::NonNegative(kBlock, "t_ffr.duration_s", t_ffr.duration_s);
  param_check::NonNegative(kBlock, "t_ffr.fall_s", t_ffr.fall_s);
  for (const auto& [name, db] :
       {std::pair{"ffr_deadband_hz", ffr_deadband_hz}, std::pair{"fcr_deadband_hz", fcr_deadband_hz}}) {
    param_check::NonNegative(kBlock, name, db);
    if (!(db < f_nominal_hz)) param_check::Fail(kBlock, name, "< f_nominal_hz", db);
  }
  if (fcr_droop_pu.has_value()) {
    param_check::Positive(kBlock, "fcr_droop_pu", *fcr_droop_pu);
    param_check::Finite(kBlock, "fcr_droop_pu", *fcr_droop_pu);
  } else if (reserve_up.fcr_mw > 0.0 || reserve_down.fcr_mw > 0.0) {
    const double beyond_hz = (f_nominal_hz - fcr_full_activation_hz) - fcr_deadband_hz;
    if (!(beyond_hz > 0.0)) {
      param_check::Fail(kBlock, "fcr_full_activation_hz", "< f_nominal_hz − fcr_deadband_hz",
                        fcr_full_activation_hz);
    }
  }
}

AssetFc::AssetFc(const AssetFcSettings& settings)
    : settings_(settings), fcr_(MakeFcrParams(settings)), ffr_(MakeFfrParams(settings)) {}

AssetFcOutput AssetFc::Step(AssetFcState& state, double f_hz, double dt_s) const {
  AssetFcOutput out;
  const double p_ffr_mw = ffr_.Step(state.ffr, f_hz, dt_s);
  out.ffr_phase = state.ffr.phase;
  if (settings_.malfunction) return out;
  out.p_ffr_mw = p_ffr_mw;
  out.p_fcr_mw = fcr_.Compute(f_hz);
  out.p_d_mw = out.p_ffr_mw + out.p_fcr_mw;
  return out;
}

}  // namespace hpp
