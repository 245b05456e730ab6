#pragma once
// The physical device behind one asset controller: a Type 4 wind turbine, a PV block or a
// battery (core/physics), with its environment (wind speed or irradiance/temperature series).
// One interface for the asset node: start in steady state at a setpoint, then Step(order, dt).

#include <variant>

#include "core/physics/battery.h"
#include "core/physics/pv_block.h"
#include "core/physics/wind/wind_turbine.h"
#include "core/scenario/scenario.h"

namespace hpp {

struct AssetDeviceOutput {
  double p_mw = 0.0;               // terminal power (+ = into the grid)
  double p_available_mw = 0.0;     // what the resource allows now (ES: discharge limit)
  double p_min_mw = 0.0;           // lowest power it can take now (ES: −charge limit)
  double soc_pu = 0.0;             // ES only
};

class AssetDevice {
 public:
  AssetDevice(AssetKind kind, const AssetGroupSpec& spec);

  // Steady state at t = 0 delivering min(p_setpoint_mw, available).
  void Initialise(double p_setpoint_mw);
  // Trip (asset_trip fault): the device is disconnected; until Reconnect every Step leaves the
  // physics untouched and the output is 0 (power, available, minimum; ES keeps its SOC).
  void Trip();
  // Back on line at t_s: WT and PV restart in steady state at zero order in the environment of
  // t_s, the battery from its SOC at zero power.
  void Reconnect(double t_s);
  bool tripped() const { return tripped_; }
  // Advances by dt_s with the order held; t_s is the time at the start of the step (for the
  // environment series).
  AssetDeviceOutput Step(double p_order_mw, double t_s, double dt_s);
  const AssetDeviceOutput& output() const { return out_; }

 private:
  struct Wt {
    WindTurbine model;
    WindSpeedSeries wind;
    WindTurbineState state;
  };
  struct Pv {
    PvBlock model;
    WindSpeedSeries irradiance;  // a piecewise-linear series; reused for W/m²
    double ambient_c;
    PvBlockState state;
  };
  struct Es {
    Battery model;
    BatteryState state;
  };
  std::variant<Wt, Pv, Es> device_;
  AssetDeviceOutput out_;
  bool tripped_ = false;
};

}  // namespace hpp
