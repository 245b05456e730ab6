#pragma once
// HPPC reserve and energy dispatch across the three plants (SPEC §6; paper §II-B and the
// companion paper's dispatch idea).
//
// Inputs: the HPP power reference P*_HPP (MW, already including any activated FRR), the
// requested upward and downward reserve per product (FFR, FCR, FRR; MW at the HPP PoC), what each
// plant can do now (available power, rating, the ESS's SOC-limited discharge/charge power), and
// for each product a priority list of plants with optional caps.
//
// Rules, in this order:
// 1. Upward reserves: for FFR, then FCR, then FRR, walk the product's priority list and give each
//    plant min(remaining request, cap, remaining headroom). Renewable headroom is its available
//    power (it runs derated by the reserve); ESS headroom is its discharge limit minus what the
//    energy dispatch will need (rule 3 iterates).
// 2. Downward reserves likewise; renewable headroom is its setpoint (it can go down to 0), ESS
//    headroom is its charge limit plus its setpoint.
// 3. Energy: P*_WPP = P_avail,WPP − up reserve, P*_SPP likewise; the ESS balances the rest,
//    P*_ESS = P*_HPP − P*_WPP − P*_SPP, within [−charge + down reserve, discharge − up reserve].
//    If the renewables alone exceed the reference (and the ESS cannot absorb it), they are
//    curtailed further in proportion to their setpoints (extra upward headroom, not counted as
//    reserve). If the reference cannot be met, the shortfall is reported.
// 4. Activated FRR: `frr_activated_mw` (> 0 up) is served by the plants that hold FRR up reserve,
//    in proportion to it: their setpoint rises and their remaining FRR reserve falls by the
//    same amount (the reference is expected to include it already).
// Anything that could not be placed is reported as unallocated; nothing is silently dropped.

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/control/reserve.h"

namespace hpp {

enum class PlantId : std::size_t { kWpp = 0, kSpp = 1, kEss = 2 };
inline constexpr std::size_t kPlantCount = 3;
const char* PlantName(PlantId id);  // "WPP", "SPP", "ESS"

// What a plant (or one asset) can do now, MW. A plant that is not in the scenario has no
// capability at all (std::nullopt where the dispatcher takes one per plant).
struct PowerCapability {
  double p_available_mw = 0.0;   // upward: renewables what the weather allows; ESS its discharge limit
  double p_charge_max_mw = 0.0;  // ESS only: charging limit (>= 0); renewables 0
};
using PlantCapabilities = std::array<std::optional<PowerCapability>, kPlantCount>;

struct PriorityEntry {
  PlantId plant = PlantId::kEss;
  double cap_mw = std::numeric_limits<double>::infinity();
};

struct ReserveDispatchParams {
  // Per product, the plants that may hold it, in order of preference. Defaults: SPEC §6.
  std::array<std::vector<PriorityEntry>, kProductCount> up_priority = {
      std::vector<PriorityEntry>{{PlantId::kEss}},
      std::vector<PriorityEntry>{{PlantId::kEss}, {PlantId::kWpp}, {PlantId::kSpp}},
      std::vector<PriorityEntry>{{PlantId::kWpp}, {PlantId::kSpp}, {PlantId::kEss}}};
  std::array<std::vector<PriorityEntry>, kProductCount> down_priority = up_priority;
  void Validate() const;  // caps >= 0, no plant twice in one list
};

struct PlantDispatch {
  double p_ref_mw = 0.0;
  Reserve up;
  Reserve down;
};

struct HppDispatch {
  std::array<PlantDispatch, kPlantCount> plant;
  Reserve unallocated_up;    // requested but no headroom left
  Reserve unallocated_down;
  double shortfall_mw = 0.0;     // reference the plants cannot reach (> 0 short, < 0 excess)
  double extra_curtailment_mw = 0.0;
  PlantDispatch& operator[](PlantId id) { return plant[static_cast<std::size_t>(id)]; }
  const PlantDispatch& operator[](PlantId id) const { return plant[static_cast<std::size_t>(id)]; }
};

class ReserveDispatcher {
 public:
  explicit ReserveDispatcher(const ReserveDispatchParams& params);
  // All inputs in MW; throws std::invalid_argument for negative or non-finite requests.
  HppDispatch Dispatch(double p_hpp_ref_mw, const Reserve& request_up, const Reserve& request_down,
                       const PlantCapabilities& capability,
                       double frr_activated_mw) const;
  const ReserveDispatchParams& params() const { return params_; }

 private:
  ReserveDispatchParams params_;
};

}  // namespace hpp
