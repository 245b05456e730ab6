#include "core/plant_control/reserve_dispatch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hpp {
namespace {

std::size_t Index(PlantId id) { return static_cast<std::size_t>(id); }

void RequireNonNegative(const Reserve& r, const char* what) {
  for (std::size_t p = 0; p < kProductCount; ++p) {
    const double v = r[static_cast<Product>(p)];
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("ReserveDispatcher: ") + what + "[" +
                                  std::to_string(p) + "] must be finite and >= 0, got " +
                                  std::to_string(v));
    }
  }
}

bool IsRenewable(PlantId id) { return id != PlantId::kEss; }

}  // namespace

const char* PlantName(PlantId id) {
  switch (id) {
    case PlantId::kWpp: return "WPP";
    case PlantId::kSpp: return "SPP";
    case PlantId::kEss: return "ESS";
  }
  return "?";
}

void ReserveDispatchParams::Validate() const {
  for (const auto* lists : {&up_priority, &down_priority}) {
    for (std::size_t p = 0; p < kProductCount; ++p) {
      std::array<bool, kPlantCount> seen{};
      for (const auto& e : (*lists)[p]) {
        if (Index(e.plant) >= kPlantCount) {
          throw std::invalid_argument("ReserveDispatchParams: unknown plant in priority list");
        }
        if (!(e.cap_mw >= 0.0)) {
          throw std::invalid_argument(std::string("ReserveDispatchParams: cap_mw of ") +
                                      PlantName(e.plant) + " must be >= 0, got " +
                                      std::to_string(e.cap_mw));
        }
        if (seen[Index(e.plant)]) {
          throw std::invalid_argument(std::string("ReserveDispatchParams: ") +
                                      PlantName(e.plant) + " appears twice in one priority list");
        }
        seen[Index(e.plant)] = true;
      }
    }
  }
}

ReserveDispatcher::ReserveDispatcher(const ReserveDispatchParams& params) : params_(params) {
  params_.Validate();
}

HppDispatch ReserveDispatcher::Dispatch(double p_hpp_ref_mw, const Reserve& request_up,
                                        const Reserve& request_down,
                                        const PlantCapabilities& capability,
                                        double frr_activated_mw) const {
  if (!std::isfinite(p_hpp_ref_mw) || !std::isfinite(frr_activated_mw)) {
    throw std::invalid_argument("ReserveDispatcher: p_hpp_ref_mw and frr_activated_mw must be finite");
  }
  RequireNonNegative(request_up, "request_up");
  RequireNonNegative(request_down, "request_down");
  // An absent plant takes part with zero capability and is skipped by every rule.
  std::array<bool, kPlantCount> present{};
  std::array<PowerCapability, kPlantCount> cap{};
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    present[i] = capability[i].has_value();
    cap[i] = capability[i].value_or(PowerCapability{});
    if (!(cap[i].p_available_mw >= 0.0) || !(cap[i].p_charge_max_mw >= 0.0)) {
      throw std::invalid_argument(std::string("ReserveDispatcher: capability of ") +
                                  PlantName(static_cast<PlantId>(i)) +
                                  " must be >= 0, got available " +
                                  std::to_string(cap[i].p_available_mw) + ", charge " +
                                  std::to_string(cap[i].p_charge_max_mw));
    }
  }
  const PowerCapability& ess = cap[Index(PlantId::kEss)];
  const bool ess_present = present[Index(PlantId::kEss)];

  HppDispatch out;
  double ess_ref = 0.0;  // estimate of the ESS setpoint, refined below
  for (int iteration = 0; iteration < 20; ++iteration) {
    out = HppDispatch{};
    // Upward reserves.
    std::array<double, kPlantCount> used_up{};
    for (std::size_t p = 0; p < kProductCount; ++p) {
      double remaining = request_up[static_cast<Product>(p)];
      for (const auto& e : params_.up_priority[p]) {
        const std::size_t i = Index(e.plant);
        if (!present[i] || remaining <= 0.0) continue;
        const double headroom =
            IsRenewable(e.plant) ? cap[i].p_available_mw - used_up[i]
                                 : ess.p_available_mw - std::max(0.0, ess_ref) - used_up[i];
        const double give = std::clamp(std::min(remaining, e.cap_mw), 0.0, std::max(0.0, headroom));
        out.plant[i].up[static_cast<Product>(p)] += give;
        used_up[i] += give;
        remaining -= give;
      }
      out.unallocated_up[static_cast<Product>(p)] = std::max(0.0, remaining);
    }
    // Renewable setpoints: available minus their upward reserve.
    double renewables_mw = 0.0;
    for (PlantId id : {PlantId::kWpp, PlantId::kSpp}) {
      auto& d = out[id];
      d.p_ref_mw = present[Index(id)] ? cap[Index(id)].p_available_mw - d.up.total_mw() : 0.0;
      renewables_mw += d.p_ref_mw;
    }
    // Activated FRR: renewables holding FRR raise their setpoint by their share.
    double frr_held = 0.0;
    for (std::size_t i = 0; i < kPlantCount; ++i) frr_held += out.plant[i].up.frr_mw;
    const double frr_act = std::clamp(frr_activated_mw, 0.0, frr_held);
    if (frr_held > 0.0) {
      for (std::size_t i = 0; i < kPlantCount; ++i) {
        const double share = frr_act * out.plant[i].up.frr_mw / frr_held;
        out.plant[i].up.frr_mw -= share;
        if (IsRenewable(static_cast<PlantId>(i))) {
          out.plant[i].p_ref_mw += share;
          renewables_mw += share;
        }
      }
    }
    // The ESS balances the rest within its limits (keeping its own reserves).
    double ess_target = p_hpp_ref_mw - renewables_mw;
    if (!ess_present) ess_target = 0.0;
    const double ess_hi = std::max(0.0, ess.p_available_mw - out[PlantId::kEss].up.total_mw());
    // (Downward reserve is placed after the setpoints, within the headroom they leave.)
    const double new_ess_ref = std::clamp(ess_target, -ess.p_charge_max_mw, ess_hi);
    const bool converged = std::abs(new_ess_ref - ess_ref) < 1e-9;
    ess_ref = new_ess_ref;
    if (!converged) continue;

    out[PlantId::kEss].p_ref_mw = ess_present ? ess_ref : 0.0;
    double total = renewables_mw + out[PlantId::kEss].p_ref_mw;
    // Too much renewable power: curtail the renewables further, in proportion.
    if (total > p_hpp_ref_mw + 1e-9 && renewables_mw > 0.0) {
      const double excess = std::min(total - p_hpp_ref_mw, renewables_mw);
      for (PlantId id : {PlantId::kWpp, PlantId::kSpp}) {
        out[id].p_ref_mw -= excess * out[id].p_ref_mw / renewables_mw;
      }
      out.extra_curtailment_mw = excess;
      total -= excess;
    }
    out.shortfall_mw = p_hpp_ref_mw - total;

    // Downward reserves: renewables down to 0, ESS down to its charge limit.
    std::array<double, kPlantCount> used_down{};
    for (std::size_t p = 0; p < kProductCount; ++p) {
      double remaining = request_down[static_cast<Product>(p)];
      for (const auto& e : params_.down_priority[p]) {
        const std::size_t i = Index(e.plant);
        if (!present[i] || remaining <= 0.0) continue;
        const double floor_mw = IsRenewable(e.plant) ? 0.0 : -ess.p_charge_max_mw;
        const double headroom = out.plant[i].p_ref_mw - floor_mw - used_down[i];
        const double give = std::clamp(std::min(remaining, e.cap_mw), 0.0, std::max(0.0, headroom));
        out.plant[i].down[static_cast<Product>(p)] += give;
        used_down[i] += give;
        remaining -= give;
      }
      out.unallocated_down[static_cast<Product>(p)] = std::max(0.0, remaining);
    }
    return out;
  }
  throw std::runtime_error("ReserveDispatcher: ESS setpoint did not converge");
}

}  // namespace hpp
