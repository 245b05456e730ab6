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

class PlantNode final : public EmulatorNode {
 public:
  PlantNode(const Scenario& scenario, const OperatingPoint& start, PlantId plant, Bus& bus);

  std::string name() const override { return PlantName(plant_); }
  std::uint32_t id() const override { return PlantEntityId(plant_); }
  NodeSchedule schedule() const override { return topology_.plant_schedule; }
  std::vector<const ReaderBase*> gated_inputs() const override;
  void Tick(SimTime t) override;
  // Restarted plant controller: at its first tick it starts bumplessly from what it measures
  // (PlantController::ResetAtReference with u_now = Σ the setpoints its assets report holding).
  void PrepareRejoin(SimTime join_at) override;

  const PlantController& controller() const { return controller_; }

 private:
  ModelBasedEstimatorParams EstimatorParams() const;
  AssetFcSettings SettingsForAsset(std::size_t i) const;

  const Scenario& scenario_;
  PlantId plant_;
  Topology topology_;
  std::vector<AssetInfo> assets_;
  PlantController controller_;
  PlantControllerState state_;
  std::optional<ModelBasedEstimator> estimator_;  // built once the first dispatch is known
  ModelBasedEstimatorState estimator_state_;
  msg::PlantReference reference_;                 // latest from the HPPC
  double y_m_mw_ = 0.0;
  double f_poc_hz_ = 50.0;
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
