#pragma once
// Asset node (paper Fig. 8): one asset controller and its device physics in one process.
//
// Every asset period (default 20 ms) at tick t:
//   1. take the inputs visible at t: the grid frequency (grid->asset) and this asset's
//      reference (plant->asset, paper eqs. 4-6); a new reference replaces the setpoint and,
//      when they changed, the FC settings (reserves, T_FFR, deadbands, droop);
//   2. publish the measurement (p, available, SOC, status, local f) and the diagnostics ground
//      truth (P_d, P_FFR, P_FCR, malfunction; read only by the recorder, R-D3) of time t;
//   3. integrate [t, t + period) in physics sub-steps (default 1 ms): PLL frequency meter on the
//      held grid frequency, asset controller (P_order = C_A1(P*) + P_d, then C_A2) and device.
// FFR/FCR use only the local frequency: no communication is involved. Without new references
// the controller holds the last setpoint (or ramps to the safe one after its timeout).
//
// Faults (Scenario::FaultsOfAsset, checked at the start of every tick t, so they act from the
// first tick >= at_s and end at the first tick >= until_s):
//   fc_malfunction  the FC settings get malfunction = true (P_d = 0; the diagnostics topic
//                   reports the flag; the plant is not told);
//   asset_trip      the device is disconnected (AssetDevice::Trip): P, available and minimum
//                   power 0, status TRIPPED, P_d 0, controller frozen; at until_s it reconnects
//                   (device from zero order, setpoint path reset to 0, FFR re-armed).
// Wind and irradiance drops are in the device's environment series (Scenario::AssetSpecOf).
//
// Lifecycle: MakeAssetNodeParams reads and checks everything the node needs from the scenario
// (configure; ConfigError on bad input); the constructor creates the node's endpoints on the bus
// and its initial state (activate); Tick reads only the params, the node's state and its inputs.

#include <memory>
#include <string>
#include <vector>

#include "asset_node/asset_device.h"
#include "bus/bus.h"
#include "core/control/asset_controller.h"
#include "core/physics/frequency_meter.h"
#include "core/scenario/operating_point.h"
#include "host/emulator_node.h"
#include "host/topology.h"
#include "idl/hpp_msgs.h"

namespace hpp {

// Everything an asset node takes from the scenario and the operating point, resolved once.
struct AssetNodeParams {
  explicit AssetNodeParams(Topology t) : topology(std::move(t)) {}

  Topology topology;
  AssetInfo info;
  NodeSchedule schedule;             // the asset period from t = 0
  SimTime physics_substep;           // divides schedule.period
  AssetGroupSpec device;             // the device with this asset's environment series
  AssetControllerParams controller;  // start FC settings for the architecture (controller_config.h)
  FrequencyMeterParams pll;
  std::uint64_t pll_seed = 0;
  double f_nominal_hz = 50.0;
  double setpoint_mw = 0.0;          // P* at t = 0
  std::vector<FaultSpec> faults;     // this asset's malfunctions and trips
};

// Throws ConfigError for an asset id that is not in the scenario, a --kind that does not match
// it (`kind` empty: any), or controller parameters its blocks refuse.
AssetNodeParams MakeAssetNodeParams(const Scenario& scenario, const OperatingPoint& start, std::uint32_t asset_id,
                                    const std::string& kind = "");

class AssetNode final : public EmulatorNode {
 public:
  AssetNode(AssetNodeParams params, Bus& bus);

  std::string name() const override { return p_.info.name; }
  std::uint32_t id() const override { return p_.info.id; }
  NodeSchedule schedule() const override { return p_.schedule; }
  std::vector<const ReaderBase*> gated_inputs() const override;
  void Tick(SimTime t) override;

 private:
  AssetFcSettings SettingsFrom(const msg::AssetReference& ref) const;
  void ApplyReference(const msg::AssetReference& ref);
  void ApplyFaults(SimTime t);

  const AssetNodeParams p_;
  AssetDevice device_;
  AssetController controller_;
  AssetControllerState controller_state_;
  FrequencyMeter pll_;
  FrequencyMeterState pll_state_;
  double f_grid_hz_;
  double f_local_hz_;
  double setpoint_mw_;
  bool new_setpoint_ = false;
  AssetControllerOutput last_;

  std::shared_ptr<Reader<msg::GridFrequency>> grid_frequency_;
  std::shared_ptr<Reader<msg::AssetReference>> reference_;
  Writer<msg::AssetMeasurement> output_;       // -> grid, every tick (recorded)
  Writer<msg::AssetMeasurement> measurement_;  // -> plant, at the report ticks (host/topology.h)
  Topology::Reports reports_;
  Writer<msg::AssetDiagnostics> diagnostics_;
};

}  // namespace hpp
