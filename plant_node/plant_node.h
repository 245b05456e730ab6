#pragma once
// Plant node (paper Fig. 9/11): the WPP, SPP or ESS controller.
//
// Every plant period (default 100 ms) at tick t:
//   1. take the visible inputs: this plant's PoC meter sample (meter->plant), its assets'
//      measurements (asset->plant: available power, minimum power) and its reference from the
//      HPPC (hppc->plant, paper eqs. 1-3);
//   2. run the plant controller (PI C_p with the compensation strategy: FROB #3, open loop #1,
//      model based #2 or none) on the PoC measurement;
//   3. dispatch D: split the command and the reserve vectors over the assets in proportion to
//      their available power, and send each asset its reference (paper eqs. 4-6) with the FC
//      settings from the HPPC and a per-asset droop R_FCR that fully activates its FCR reserve at
//      fc.fcr_full_activation_hz;
//   4. report to the HPPC (plant->hppc) and publish its diagnostics for the recorder.
// Without new HPPC references it holds the last ones.
//
// Lifecycle: MakePlantNodeParams reads and checks everything the node needs from the scenario
// (configure; ConfigError on bad input); the constructor creates the endpoints and the initial
// state (activate); Tick reads only the params, the node's state and its inputs.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "core/plant_control/model_based_estimator.h"
#include "core/plant_control/plant_controller.h"
#include "core/plant_control/proportional_dispatch.h"
#include "core/scenario/operating_point.h"
#include "host/emulator_node.h"
#include "host/topology.h"
#include "idl/hpp_msgs.h"

namespace hpp {

// Everything a plant node takes from the scenario and the operating point, resolved once.
struct PlantNodeParams {
  explicit PlantNodeParams(Topology t) : topology(std::move(t)) {}

  Topology topology;
  PlantId plant = PlantId::kWpp;
  std::vector<AssetInfo> assets;      // at least one
  PlantControllerParams controller;   // strategy for the architecture (controller_config.h)
  // Distributed: the assets run FFR/FCR, and their references carry the reserves and an FCR
  // droop. Centralized: neither (the HPPC's FC acts through the reference's offset).
  bool assets_run_fc = true;
  // The FC constants of the assets (f_n, FFR re-arm, FCR full activation) the references and
  // the model-based estimator use; p_rated, reserves, timing and deadbands are set per asset.
  AssetFcSettings asset_fc;
  ModelBasedEstimatorParams estimator;  // period and asset model; asset_fc filled per dispatch
  msg::PlantReference initial_reference;  // InitialPlantReference
  std::vector<PowerCapability> capability;  // per asset at t = 0
  double y0_mw = 0.0;                       // Σ asset setpoints at t = 0
};

// Throws ConfigError for a plant without assets or controller parameters its blocks refuse.
PlantNodeParams MakePlantNodeParams(const Scenario& scenario, const OperatingPoint& start, PlantId plant);

class PlantNode final : public EmulatorNode {
 public:
  PlantNode(PlantNodeParams params, Bus& bus);

  std::string name() const override { return PlantName(p_.plant); }
  std::uint32_t id() const override { return PlantEntityId(p_.plant); }
  NodeSchedule schedule() const override { return p_.topology.plant_schedule; }
  std::vector<const ReaderBase*> gated_inputs() const override;
  void Tick(SimTime t) override;
  // Restarted plant controller: at its first tick it starts bumplessly from what it measures
  // (PlantController::ResetAtReference with u_now = Σ the setpoints its assets report holding).
  void PrepareRejoin(SimTime join_at) override;

  const PlantController& controller() const { return controller_; }

 private:
  ModelBasedEstimatorParams EstimatorParams() const;
  AssetFcSettings SettingsForAsset(std::size_t i) const;
  // Each asset's reference from dispatch_ and reference_ (paper eqs. 4-6), written at t.
  void SendAssetReferences(SimTime t);

  const PlantNodeParams p_;
  PlantController controller_;
  PlantControllerState state_;
  std::optional<ModelBasedEstimator> estimator_;  // built once the first dispatch is known
  ModelBasedEstimatorState estimator_state_;
  msg::PlantReference reference_;                 // latest from the HPPC
  double y_m_mw_ = 0.0;
  double f_poc_hz_;
  std::vector<PowerCapability> capability_;
  std::vector<double> held_setpoint_mw_;  // per asset, as its measurement reports
  bool rejoin_pending_ = false;
  std::vector<AssetDispatch> dispatch_;

  std::shared_ptr<Reader<msg::MeterSample>> meter_in_;
  std::shared_ptr<Reader<msg::AssetMeasurement>> assets_in_;
  std::shared_ptr<Reader<msg::PlantReference>> reference_in_;
  std::vector<Writer<msg::AssetReference>> asset_reference_out_;  // per asset (index as assets_)
  Writer<msg::PlantMeasurement> measurement_out_;
  Writer<msg::PlantDiagnostics> diagnostics_out_;
};

// The HPPC's initial reference of a plant as a message (what the HPPC would have sent at t < 0).
msg::PlantReference InitialPlantReference(const Scenario& scenario, const OperatingPoint& start, PlantId plant);

}  // namespace hpp
