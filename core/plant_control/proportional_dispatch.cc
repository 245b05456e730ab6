#include "core/plant_control/proportional_dispatch.h"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace hpp {
namespace {

double Clean(double v) { return std::isfinite(v) && v > 0.0 ? v : 0.0; }

double UpWeight(const PowerCapability& a) { return Clean(a.p_available_mw); }
double ChargeWeight(const PowerCapability& a) { return Clean(a.p_charge_max_mw); }
double DownWeight(const PowerCapability& a) { return UpWeight(a) + ChargeWeight(a); }

// Splits `total` with the weights weight(assets[i]) and writes each share through `put`.
template <typename WeightFn, typename PutFn>
void Split(double total, std::span<const PowerCapability> assets, WeightFn weight, PutFn put) {
  const std::size_t n = assets.size();
  double sum_w = 0.0;
  std::size_t last = n;  // last asset with a nonzero weight
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weight(assets[i]);
    sum_w += w;
    if (w > 0.0) last = i;
  }
  const bool equal = !(sum_w > 0.0);
  if (equal) last = n - 1;
  double given = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double share = 0.0;
    if (i == last) {
      share = total - given;
    } else {
      share = equal ? total / static_cast<double>(n) : total * (weight(assets[i]) / sum_w);
    }
    given += share;
    put(i, share);
  }
}

void CheckFinite(double v, const char* name) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string("DispatchProportional: ") + name +
                                " must be finite, got " + std::to_string(v));
  }
}

}  // namespace

void DispatchProportional(double u_mw, const Reserve& reserve_up, const Reserve& reserve_down,
                          std::span<const PowerCapability> assets, std::span<AssetDispatch> out) {
  if (out.size() != assets.size()) {
    throw std::invalid_argument("DispatchProportional: out.size() must equal assets.size(), got " +
                                std::to_string(out.size()) + " and " + std::to_string(assets.size()));
  }
  CheckFinite(u_mw, "u_mw");
  CheckFinite(reserve_up.ffr_mw, "reserve_up.ffr_mw");
  CheckFinite(reserve_up.fcr_mw, "reserve_up.fcr_mw");
  CheckFinite(reserve_up.frr_mw, "reserve_up.frr_mw");
  CheckFinite(reserve_down.ffr_mw, "reserve_down.ffr_mw");
  CheckFinite(reserve_down.fcr_mw, "reserve_down.fcr_mw");
  CheckFinite(reserve_down.frr_mw, "reserve_down.frr_mw");
  if (assets.empty()) return;

  if (u_mw >= 0.0) {
    Split(u_mw, assets, UpWeight, [&](std::size_t i, double v) { out[i].p_setpoint_mw = v; });
  } else {
    Split(u_mw, assets, ChargeWeight, [&](std::size_t i, double v) { out[i].p_setpoint_mw = v; });
  }
  Split(reserve_up.ffr_mw, assets, UpWeight, [&](std::size_t i, double v) { out[i].reserve_up.ffr_mw = v; });
  Split(reserve_up.fcr_mw, assets, UpWeight, [&](std::size_t i, double v) { out[i].reserve_up.fcr_mw = v; });
  Split(reserve_up.frr_mw, assets, UpWeight, [&](std::size_t i, double v) { out[i].reserve_up.frr_mw = v; });
  Split(reserve_down.ffr_mw, assets, DownWeight, [&](std::size_t i, double v) { out[i].reserve_down.ffr_mw = v; });
  Split(reserve_down.fcr_mw, assets, DownWeight, [&](std::size_t i, double v) { out[i].reserve_down.fcr_mw = v; });
  Split(reserve_down.frr_mw, assets, DownWeight, [&](std::size_t i, double v) { out[i].reserve_down.frr_mw = v; });
}

}  // namespace hpp
