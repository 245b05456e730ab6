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

namespace {

// The plants' capabilities, checked; an absent plant takes part with zero capability and is
// skipped by every rule.
struct CheckedCapabilities {
  std::array<bool, kPlantCount> present{};
  std::array<PowerCapability, kPlantCount> cap{};
};

CheckedCapabilities CheckCapabilities(const PlantCapabilities& capability) {
  CheckedCapabilities c;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    c.present[i] = capability[i].has_value();
    c.cap[i] = capability[i].value_or(PowerCapability{});
    if (!(c.cap[i].p_available_mw >= 0.0) || !(c.cap[i].p_charge_max_mw >= 0.0)) {
      throw std::invalid_argument(std::string("ReserveDispatcher: capability of ") +
                                  PlantName(static_cast<PlantId>(i)) +
                                  " must be >= 0, got available " +
                                  std::to_string(c.cap[i].p_available_mw) + ", charge " +
                                  std::to_string(c.cap[i].p_charge_max_mw));
    }
  }
  return c;
}

// Rules 1 and 2: each product's request along its priority list; a plant gives min(remaining
// request, its cap, its headroom in that direction less what it gave already), and what no plant
// could take is unallocated. `headroom(plant, i)` is the plant's headroom before any reserve;
// `side` is PlantDispatch::up or ::down.
template <class Headroom>
void PlaceReserves(const std::array<std::vector<PriorityEntry>, kProductCount>& priority, const Reserve& request,
                   const CheckedCapabilities& c, Headroom headroom, Reserve PlantDispatch::*side,
                   Reserve& unallocated, HppDispatch& out) {
  std::array<double, kPlantCount> used{};
  for (std::size_t p = 0; p < kProductCount; ++p) {
    double remaining = request[static_cast<Product>(p)];
    for (const auto& e : priority[p]) {
      const std::size_t i = Index(e.plant);
      if (!c.present[i] || remaining <= 0.0) continue;
      const double room = headroom(e.plant, i) - used[i];
      const double give = std::clamp(std::min(remaining, e.cap_mw), 0.0, std::max(0.0, room));
      (out.plant[i].*side)[static_cast<Product>(p)] += give;
      used[i] += give;
      remaining -= give;
    }
    unallocated[static_cast<Product>(p)] = std::max(0.0, remaining);
  }
}

// Rule 1: a renewable's up headroom is its available power; the ESS's is its discharge limit less
// `ess_ref`, the energy it must deliver.
void PlaceUpReserves(const ReserveDispatchParams& params, const Reserve& request_up,
                     const CheckedCapabilities& c, double ess_ref, HppDispatch& out) {
  const PowerCapability& ess = c.cap[Index(PlantId::kEss)];
  const auto headroom = [&](PlantId plant, std::size_t i) {
    return IsRenewable(plant) ? c.cap[i].p_available_mw : ess.p_available_mw - std::max(0.0, ess_ref);
  };
  PlaceReserves(params.up_priority, request_up, c, headroom, &PlantDispatch::up, out.unallocated_up, out);
}

// Rule 4: the activated FRR is taken from the plants holding FRR up reserve, in proportion; the
// renewables among them raise their setpoints by their share, added to `renewables_mw`.
void ServeActivatedFrr(double frr_activated_mw, HppDispatch& out, double& renewables_mw) {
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
}

// Rule 3, the tail: the setpoints are final; if they exceed the reference, the renewables are
// curtailed in proportion, and what is still missing (or in excess) is the shortfall.
void CurtailAndReportShortfall(double p_hpp_ref_mw, double renewables_mw, HppDispatch& out) {
  double total = renewables_mw + out[PlantId::kEss].p_ref_mw;
  if (total > p_hpp_ref_mw + 1e-9 && renewables_mw > 0.0) {
    const double excess = std::min(total - p_hpp_ref_mw, renewables_mw);
    for (PlantId id : {PlantId::kWpp, PlantId::kSpp}) {
      out[id].p_ref_mw -= excess * out[id].p_ref_mw / renewables_mw;
    }
    out.extra_curtailment_mw = excess;
    total -= excess;
  }
  out.shortfall_mw = p_hpp_ref_mw - total;
}

// Rule 2, after the setpoints: renewables can go down to 0, the ESS down to its charge limit.
void PlaceDownReserves(const ReserveDispatchParams& params, const Reserve& request_down,
                       const CheckedCapabilities& c, HppDispatch& out) {
  const PowerCapability& ess = c.cap[Index(PlantId::kEss)];
  const auto headroom = [&](PlantId plant, std::size_t i) {
    return out.plant[i].p_ref_mw - (IsRenewable(plant) ? 0.0 : -ess.p_charge_max_mw);
  };
  PlaceReserves(params.down_priority, request_down, c, headroom, &PlantDispatch::down, out.unallocated_down, out);
}

}  // namespace

// The ESS's setpoint and its upward reserve depend on each other (its reserve headroom is what
// its setpoint leaves), so rules 1, 3 and 4 are iterated on the ESS setpoint until it is fixed.
HppDispatch ReserveDispatcher::Dispatch(double p_hpp_ref_mw, const Reserve& request_up,
                                        const Reserve& request_down,
                                        const PlantCapabilities& capability,
                                        double frr_activated_mw) const {
  if (!std::isfinite(p_hpp_ref_mw) || !std::isfinite(frr_activated_mw)) {
    throw std::invalid_argument("ReserveDispatcher: p_hpp_ref_mw and frr_activated_mw must be finite");
  }
  RequireNonNegative(request_up, "request_up");
  RequireNonNegative(request_down, "request_down");
  const CheckedCapabilities c = CheckCapabilities(capability);
  const PowerCapability& ess = c.cap[Index(PlantId::kEss)];
  const bool ess_present = c.present[Index(PlantId::kEss)];

  HppDispatch out;
  double ess_ref = 0.0;  // estimate of the ESS setpoint, refined below
  for (int iteration = 0; iteration < 20; ++iteration) {
    out = HppDispatch{};
    PlaceUpReserves(params_, request_up, c, ess_ref, out);
    // Renewable setpoints: available minus their upward reserve.
    double renewables_mw = 0.0;
    for (PlantId id : {PlantId::kWpp, PlantId::kSpp}) {
      auto& d = out[id];
      d.p_ref_mw = c.present[Index(id)] ? c.cap[Index(id)].p_available_mw - d.up.total_mw() : 0.0;
      renewables_mw += d.p_ref_mw;
    }
    ServeActivatedFrr(frr_activated_mw, out, renewables_mw);
    // The ESS balances the rest within its limits (keeping its own reserves).
    double ess_target = p_hpp_ref_mw - renewables_mw;
    if (!ess_present) ess_target = 0.0;
    const double ess_hi = std::max(0.0, ess.p_available_mw - out[PlantId::kEss].up.total_mw());
    const double new_ess_ref = std::clamp(ess_target, -ess.p_charge_max_mw, ess_hi);
    const bool converged = std::abs(new_ess_ref - ess_ref) < 1e-9;
    ess_ref = new_ess_ref;
    if (!converged) continue;

    out[PlantId::kEss].p_ref_mw = ess_present ? ess_ref : 0.0;
    CurtailAndReportShortfall(p_hpp_ref_mw, renewables_mw, out);
    PlaceDownReserves(params_, request_down, c, out);
    return out;
  }
  throw std::runtime_error("ReserveDispatcher: ESS setpoint did not converge");
}

}  // namespace hpp
