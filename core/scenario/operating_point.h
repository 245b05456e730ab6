#pragma once
// The pre-event operating point every node starts from (t = 0), computed from the scenario alone
// so that all processes agree without a message: available power of each asset at t = 0, the
// HPPC's reserve and energy dispatch (core/plant_control/reserve_dispatch.h), and each plant's
// split of its setpoint and reserves over its assets in proportion to their available power
// (ESS: to their discharge/charge limits). Nodes start their controllers bumplessly here.

#include <array>
#include <cstdint>
#include <vector>

#include "core/plant_control/reserve_dispatch.h"
#include "core/scenario/scenario.h"

namespace hpp {

struct AssetOperatingPoint {
  AssetInfo info;
  double p_available_mw = 0.0;   // ES: discharge limit
  double p_min_mw = 0.0;         // ES: −charge limit; renewables 0
  double p_setpoint_mw = 0.0;
  Reserve reserve_up;
  Reserve reserve_down;
};

struct PlantOperatingPoint {
  std::optional<PowerCapability> capability;  // nullopt: no assets in the scenario
  PlantDispatch dispatch;        // P* and reserves from the HPPC
};

struct OperatingPoint {
  HppDispatch hpp;
  std::array<PlantOperatingPoint, kPlantCount> plant;
  std::vector<AssetOperatingPoint> assets;  // id order
  double p_hpp_mw = 0.0;                    // Σ asset setpoints
  const AssetOperatingPoint& asset(std::uint32_t id) const;
};

// Splits a plant total (setpoint or reserve) over assets in proportion to `weights`; if all
// weights are 0 the split is equal. Sums are conserved exactly up to rounding.
std::vector<double> SplitProportionally(double total, const std::vector<double>& weights);

OperatingPoint InitialOperatingPoint(const Scenario& scenario);

}  // namespace hpp
