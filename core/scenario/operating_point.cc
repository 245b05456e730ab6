#include "core/scenario/operating_point.h"

#include <numeric>
#include <stdexcept>
#include <string>

#include "core/physics/battery.h"
#include "core/physics/pv_block.h"
#include "core/physics/wind/wind_turbine.h"

namespace hpp {

const AssetOperatingPoint& OperatingPoint::asset(std::uint32_t id) const {
  for (const auto& a : assets) {
    if (a.info.id == id) return a;
  }
  throw std::invalid_argument("no asset with id " + std::to_string(id) + " in this scenario");
}

std::vector<double> SplitProportionally(double total, const std::vector<double>& weights) {
  std::vector<double> out(weights.size(), 0.0);
  if (weights.empty()) return out;
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  for (std::size_t i = 0; i < weights.size(); ++i) {
    out[i] = sum > 0.0 ? total * weights[i] / sum : total / static_cast<double>(weights.size());
  }
  return out;
}

namespace {

Reserve ScaleReserve(const Reserve& r, double share) {
  return {r.ffr_mw * share, r.fcr_mw * share, r.frr_mw * share};
}

}  // namespace

OperatingPoint InitialOperatingPoint(const Scenario& sc) {
  OperatingPoint op;
  // Asset availability at t = 0.
  for (const AssetInfo& info : sc.Assets()) {
    AssetOperatingPoint a;
    a.info = info;
    const AssetGroupSpec g = sc.AssetSpecOf(info.id);  // with wind/irradiance drops at t = 0
    switch (info.kind) {
      case AssetKind::kWt:
        a.p_available_mw = WindTurbine(g.wt).AvailablePowerMw(g.wind_speed_m_s.front().second);
        break;
      case AssetKind::kPv:
        a.p_available_mw = PvBlock(g.pv).StaticAvailablePowerMw(g.irradiance_w_m2.front().second, g.ambient_c);
        break;
      case AssetKind::kEs: {
        const Battery b(g.es);
        a.p_available_mw = b.DischargeLimitMw(g.es.initial_soc);
        a.p_min_mw = -b.ChargeLimitMw(g.es.initial_soc);
        break;
      }
    }
    op.assets.push_back(a);
  }
  // Plant capabilities and the HPPC dispatch.
  PlantCapabilities cap{};
  for (const auto& a : op.assets) {
    auto& c = cap[static_cast<std::size_t>(a.info.plant)];
    if (!c) c.emplace();
    c->p_available_mw += a.p_available_mw;
    c->p_charge_max_mw += -a.p_min_mw;
  }
  const ReserveDispatcher dispatcher(sc.hpp.dispatch);
  op.hpp = dispatcher.Dispatch(sc.hpp.p_ref_mw, sc.hpp.reserve_up, sc.hpp.reserve_down, cap, 0.0);
  // Each plant splits its setpoint and reserves over its assets.
  for (std::size_t p = 0; p < kPlantCount; ++p) {
    op.plant[p].capability = cap[p];
    op.plant[p].dispatch = op.hpp.plant[p];
    std::vector<std::size_t> idx;
    std::vector<double> w_up, w_down;
    for (std::size_t i = 0; i < op.assets.size(); ++i) {
      if (static_cast<std::size_t>(op.assets[i].info.plant) != p) continue;
      idx.push_back(i);
      w_up.push_back(op.assets[i].p_available_mw);
      w_down.push_back(op.assets[i].p_available_mw - op.assets[i].p_min_mw);
    }
    if (idx.empty()) continue;
    const PlantDispatch& d = op.plant[p].dispatch;
    const bool charging = d.p_ref_mw < 0.0;
    std::vector<double> charge_w;
    for (std::size_t i : idx) charge_w.push_back(-op.assets[i].p_min_mw);
    const auto setpoints = SplitProportionally(d.p_ref_mw, charging ? charge_w : w_up);
    const auto up_share = SplitProportionally(1.0, w_up);
    const auto down_share = SplitProportionally(1.0, w_down);
    for (std::size_t k = 0; k < idx.size(); ++k) {
      auto& a = op.assets[idx[k]];
      a.p_setpoint_mw = setpoints[k];
      a.reserve_up = ScaleReserve(d.up, up_share[k]);
      a.reserve_down = ScaleReserve(d.down, down_share[k]);
      op.p_hpp_mw += a.p_setpoint_mw;
    }
  }
  return op;
}

}  // namespace hpp
