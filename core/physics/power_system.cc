#include "core/physics/power_system.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "core/physics/check.h"

namespace hpp {
namespace {

constexpr const char* kBlock = "PowerSystem";

// The continuous state integrated by RK4, packed.
enum Index { kDf = 0, kSGov, kSCh, kSRh, kHServo, kHTd, kHPen, kAgc, kCount };
using Vec = std::array<double, kCount>;

Vec Pack(const PowerSystemState& s) {
  return {s.df_pu,         s.x_steam_gov, s.x_steam_ch,  s.x_steam_rh,
          s.x_hydro_servo, s.x_hydro_td,  s.x_hydro_pen, s.agc_dp_ref_pu};
}

void Unpack(const Vec& v, PowerSystemState& s) {
  s.df_pu = v[kDf];
  s.x_steam_gov = v[kSGov];
  s.x_steam_ch = v[kSCh];
  s.x_steam_rh = v[kSRh];
  s.x_hydro_servo = v[kHServo];
  s.x_hydro_td = v[kHTd];
  s.x_hydro_pen = v[kHPen];
  s.agc_dp_ref_pu = v[kAgc];
}

}  // namespace

PowerSystemEvent PowerSystemEvent::LoadStep(SimTime t, double dp_pu) {
  PowerSystemEvent e;
  e.at = t;
  e.kind = Kind::kLoadStep;
  e.load_step_pu = dp_pu;
  return e;
}
PowerSystemEvent PowerSystemEvent::AgcOn(SimTime t) {
  PowerSystemEvent e;
  e.at = t;
  e.kind = Kind::kAgcOn;
  return e;
}
PowerSystemEvent PowerSystemEvent::AgcOff(SimTime t) {
  PowerSystemEvent e;
  e.at = t;
  e.kind = Kind::kAgcOff;
  return e;
}
PowerSystemEvent PowerSystemEvent::Trip(SimTime t, GovernedUnit unit, double fraction) {
  PowerSystemEvent e;
  e.at = t;
  e.kind = Kind::kUnitTrip;
  e.unit = unit;
  e.trip_fraction = fraction;
  return e;
}

namespace {
void ValidateEvent(const PowerSystemEvent& e) {
  using physics_check::Finite;
  using physics_check::InHalfOpenRange;
  if (e.kind == PowerSystemEvent::Kind::kLoadStep) {
    Finite(kBlock, "event load_step_pu", e.load_step_pu);
  } else if (e.kind == PowerSystemEvent::Kind::kUnitTrip) {
    InHalfOpenRange(kBlock, "event trip_fraction", e.trip_fraction, 0.0, 1.0);
  }
}
}  // namespace

void PowerSystemParams::Validate() const {
  using namespace physics_check;
  Positive(kBlock, "base_mw", base_mw);
  Positive(kBlock, "f_nominal_hz", f_nominal_hz);
  Positive(kBlock, "inertia_h_s", inertia_h_s);
  NonNegative(kBlock, "damping_d_pu", damping_d_pu);

  InRange(kBlock, "steam_share", steam_share, 0.0, 1.0);
  Positive(kBlock, "steam_droop_r_pu", steam_droop_r_pu);
  Positive(kBlock, "steam_governor_time_constant_s", steam_governor_time_constant_s);
  Positive(kBlock, "steam_chest_time_constant_s", steam_chest_time_constant_s);
  Positive(kBlock, "steam_reheat_time_constant_s", steam_reheat_time_constant_s);
  InRange(kBlock, "steam_hp_fraction", steam_hp_fraction, 0.0, 1.0);
  InRange(kBlock, "steam_loading_pu", steam_loading_pu, 0.0, 1.0);

  InRange(kBlock, "hydro_share", hydro_share, 0.0, 1.0);
  Positive(kBlock, "hydro_droop_r_pu", hydro_droop_r_pu);
  Positive(kBlock, "hydro_servo_time_constant_s", hydro_servo_time_constant_s);
  Positive(kBlock, "hydro_transient_droop_pu", hydro_transient_droop_pu);
  Positive(kBlock, "hydro_reset_time_s", hydro_reset_time_s);
  Positive(kBlock, "hydro_water_time_s", hydro_water_time_s);
  InRange(kBlock, "hydro_loading_pu", hydro_loading_pu, 0.0, 1.0);

  if (!(steam_share + hydro_share <= 1.0 + 1e-12)) {
    Fail(kBlock, "steam_share + hydro_share", "<= 1", steam_share + hydro_share);
  }
  NonNegative(kBlock, "agc_gain_ki", agc_gain_ki);
  Finite(kBlock, "agc_participation_steam", agc_participation_steam);
  Finite(kBlock, "agc_participation_hydro", agc_participation_hydro);
  const double a_s = agc_participation_steam < 0.0 ? steam_share : agc_participation_steam;
  const double a_h = agc_participation_hydro < 0.0 ? hydro_share : agc_participation_hydro;
  if (agc_gain_ki > 0.0 && !(a_s + a_h > 0.0)) {
    Fail(kBlock, "agc participation sum", "> 0 when agc_gain_ki > 0", a_s + a_h);
  }
  InHalfOpenRange(kBlock, "max_substep_s", max_substep_s, 0.0, 0.01);
  for (const auto& e : events) ValidateEvent(e);
}

PowerSystem::PowerSystem(const PowerSystemParams& params) : params_(params) {
  params_.Validate();
  std::stable_sort(params_.events.begin(), params_.events.end(),
                   [](const PowerSystemEvent& a, const PowerSystemEvent& b) { return a.at < b.at; });
}

PowerSystemState PowerSystem::InitialState(double p_hpp_initial_mw, SimTime t0) const {
  physics_check::Finite(kBlock, "p_hpp_initial_mw", p_hpp_initial_mw);
  PowerSystemState s;
  s.t = t0;
  s.steam_share = params_.steam_share;
  s.hydro_share = params_.hydro_share;
  s.p_hpp_initial_mw = p_hpp_initial_mw;
  s.last_p_hpp_mw = p_hpp_initial_mw;
  return s;
}

double PowerSystem::SteamOutputOwnPu(const PowerSystemState& s) const {
  const double f = params_.steam_hp_fraction;
  return f * s.x_steam_ch + (1.0 - f) * s.x_steam_rh;
}

double PowerSystem::HydroGateOwnPu(const PowerSystemState& s) const {
  const double ta = params_.hydro_transient_droop_pu / params_.hydro_droop_r_pu *
                    params_.hydro_reset_time_s;
  const double k = params_.hydro_reset_time_s / ta;
  return k * s.x_hydro_servo + (1.0 - k) * s.x_hydro_td;
}

double PowerSystem::HydroOutputOwnPu(const PowerSystemState& s) const {
  return 3.0 * s.x_hydro_pen - 2.0 * HydroGateOwnPu(s);
}

struct PowerSystem::Derivative {
  Vec d{};
};

PowerSystem::Derivative PowerSystem::Rates(const PowerSystemState& s, double p_hpp_pu) const {
  const PowerSystemParams& p = params_;
  Derivative r;
  // AGC split over fleets in service.
  double a_s = p.agc_participation_steam < 0.0 ? p.steam_share : p.agc_participation_steam;
  double a_h = p.agc_participation_hydro < 0.0 ? p.hydro_share : p.agc_participation_hydro;
  if (!(s.steam_share > 0.0)) a_s = 0.0;
  if (!(s.hydro_share > 0.0)) a_h = 0.0;
  const double a_sum = a_s + a_h;
  const double ref_steam = (a_sum > 0.0 && a_s > 0.0)
                               ? a_s / a_sum * s.agc_dp_ref_pu / s.steam_share : 0.0;
  const double ref_hydro = (a_sum > 0.0 && a_h > 0.0)
                               ? a_h / a_sum * s.agc_dp_ref_pu / s.hydro_share : 0.0;

  // Steam fleet, own pu.
  const double u_s = -s.df_pu / p.steam_droop_r_pu + ref_steam;
  r.d[kSGov] = (u_s - s.x_steam_gov) / p.steam_governor_time_constant_s;
  r.d[kSCh] = (s.x_steam_gov - s.x_steam_ch) / p.steam_chest_time_constant_s;
  r.d[kSRh] = (s.x_steam_ch - s.x_steam_rh) / p.steam_reheat_time_constant_s;

  // Hydro fleet, own pu.
  const double u_h = -s.df_pu / p.hydro_droop_r_pu + ref_hydro;
  const double ta = p.hydro_transient_droop_pu / p.hydro_droop_r_pu * p.hydro_reset_time_s;
  const double gate = HydroGateOwnPu(s);
  r.d[kHServo] = (u_h - s.x_hydro_servo) / p.hydro_servo_time_constant_s;
  r.d[kHTd] = (s.x_hydro_servo - s.x_hydro_td) / ta;
  r.d[kHPen] = (gate - s.x_hydro_pen) / (0.5 * p.hydro_water_time_s);

  // Swing.
  const double pm = s.steam_share * SteamOutputOwnPu(s) + s.hydro_share * HydroOutputOwnPu(s);
  const double imbalance =
      pm + p_hpp_pu - s.load_dp_pu - s.lost_generation_pu - p.damping_d_pu * s.df_pu;
  r.d[kDf] = imbalance / (2.0 * p.inertia_h_s);

  r.d[kAgc] = s.agc_on ? -p.agc_gain_ki * s.df_pu : 0.0;
  return r;
}

void PowerSystem::RungeKuttaStep(PowerSystemState& s, double p_hpp_pu, double h_s) const {
  const Vec x0 = Pack(s);
  PowerSystemState tmp = s;
  auto stage = [&](const Vec& base, const Vec& k, double scale) {
    Vec v{};
    for (int i = 0; i < kCount; ++i) v[i] = base[i] + scale * k[i];
    Unpack(v, tmp);
    return Rates(tmp, p_hpp_pu).d;
  };
  const Vec k1 = Rates(s, p_hpp_pu).d;
  const Vec k2 = stage(x0, k1, 0.5 * h_s);
  const Vec k3 = stage(x0, k2, 0.5 * h_s);
  const Vec k4 = stage(x0, k3, h_s);
  Vec x1{};
  for (int i = 0; i < kCount; ++i) {
    x1[i] = x0[i] + h_s / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  Unpack(x1, s);
}

void PowerSystem::ApplyEvent(PowerSystemState& s, const PowerSystemEvent& e) const {
  ValidateEvent(e);
  switch (e.kind) {
    case PowerSystemEvent::Kind::kLoadStep:
      s.load_dp_pu += e.load_step_pu;
      break;
    case PowerSystemEvent::Kind::kAgcOn:
      s.agc_on = true;
      break;
    case PowerSystemEvent::Kind::kAgcOff:
      s.agc_on = false;
      break;
    case PowerSystemEvent::Kind::kUnitTrip: {
      const double phi = e.trip_fraction;
      if (e.unit == GovernedUnit::kSteam) {
        s.lost_generation_pu +=
            phi * s.steam_share * (params_.steam_loading_pu + SteamOutputOwnPu(s));
        s.steam_share *= (1.0 - phi);
      } else {
        s.lost_generation_pu +=
            phi * s.hydro_share * (params_.hydro_loading_pu + HydroOutputOwnPu(s));
        s.hydro_share *= (1.0 - phi);
      }
      break;
    }
  }
}

PowerSystemOutput PowerSystem::Step(PowerSystemState& s, const PowerSystemInput& in,
                                    SimTime dt) const {
  if (dt < kZeroTime) {
    throw std::invalid_argument(std::string(kBlock) + ": dt must be >= 0, got " +
                                dt.ToString());
  }
  const double p_hpp_pu = (in.p_hpp_mw - s.p_hpp_initial_mw) / params_.base_mw;
  const SimTime t_end = s.t + dt;
  const std::int64_t max_sub_ns = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(params_.max_substep_s * 1e9));
  const auto& events = params_.events;
  for (;;) {
    while (s.next_event < events.size() && events[s.next_event].at <= s.t) {
      ApplyEvent(s, events[s.next_event]);
      ++s.next_event;
    }
    if (s.t >= t_end) break;
    SimTime next = std::min(t_end, s.t + SimTime::FromNanoseconds(max_sub_ns));
    if (s.next_event < events.size() && events[s.next_event].at < next) {
      next = events[s.next_event].at;
    }
    const double h_s = (next - s.t).seconds();
    RungeKuttaStep(s, p_hpp_pu, h_s);
    s.t = next;
  }
  s.last_p_hpp_mw = in.p_hpp_mw;
  return Output(s, in.p_hpp_mw);
}

PowerSystemOutput PowerSystem::Output(const PowerSystemState& s, double p_hpp_mw) const {
  PowerSystemOutput o;
  const double fn = params_.f_nominal_hz;
  o.p_hpp_pu = (p_hpp_mw - s.p_hpp_initial_mw) / params_.base_mw;
  o.df_pu = s.df_pu;
  o.df_hz = s.df_pu * fn;
  o.f_hz = fn + o.df_hz;
  o.rocof_hz_per_s = Rates(s, o.p_hpp_pu).d[kDf] * fn;
  o.p_mech_steam_pu = s.steam_share * SteamOutputOwnPu(s);
  o.p_mech_hydro_pu = s.hydro_share * HydroOutputOwnPu(s);
  o.load_dp_pu = s.load_dp_pu;
  o.lost_generation_pu = s.lost_generation_pu;
  o.agc_dp_ref_pu = s.agc_dp_ref_pu;
  o.agc_on = s.agc_on;
  return o;
}

double QuasiSteadyDeviationPu(const PowerSystemParams& p, double load_step_pu) {
  const double beta =
      p.damping_d_pu + p.steam_share / p.steam_droop_r_pu + p.hydro_share / p.hydro_droop_r_pu;
  return -load_step_pu / beta;
}

double QuasiSteadyDeviationHz(const PowerSystemParams& p, double load_step_pu) {
  return QuasiSteadyDeviationPu(p, load_step_pu) * p.f_nominal_hz;
}

}  // namespace hpp
