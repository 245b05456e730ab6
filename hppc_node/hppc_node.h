#pragma once
// HPPC node (paper Fig. 10/13): the HPP controller.
//
// Every HPPC period (default 100 ms) at tick t:
//   1. take the visible inputs: the HPP PoC meter (meter->hppc), each plant's report
//      (plant->hppc: available and minimum power) and the system operator's command
//      (operator->hppc: AGC flag, P_FRR_set);
//   2. run the HPP controller: FRR ramp, PI on the HPP PoC power with the MISO FROB over the
//      plants' closed-loop models, reserve and energy dispatch over the plants; in centralized
//      mode also FFR and FCR from the HPP PoC frequency, sent down as offsets;
//   3. send each present plant its reference (paper eqs. 1-3) and publish the HPPC diagnostics
//      (key 0 of the plant-diagnostics topic).
//
// Model-based estimate (strategy #2 at the HPP level, hpp.strategy: model_based): the HPPC knows
// the FC settings it sends each plant (its reserve vectors, the FFR timing and deadbands), so it
// runs, per plant, one ModelBasedEstimator over an aggregate FC with the plant's reserves and
// rating, fed with the HPP PoC frequency, through the plant's nominal response from FC power to
// the PoC: the reduced asset model G_A,red of its kind (distributed: the plant controller passes
// its assets' response through), or the plant's closed loop G_yry (centralized: the HPPC's own
// FC offsets travel through the plant's reference). ŷ_d,model = Σ over the plants. Blind to
// malfunctions by construction, as the plant-level estimator. It is computed (and written to the
// diagnostics) for every strategy; only model_based feeds it back.
//
// Lifecycle: MakeHppcNodeParams reads and checks everything the node needs from the scenario
// (configure; ConfigError on bad input); the constructor creates the endpoints and the initial
// state (activate); Tick reads only the params, the node's state and its inputs.

#include <array>
#include <map>
#include <optional>
#include <utility>
#include <vector>
#include <memory>
#include <string>

#include "bus/bus.h"
#include "core/plant_control/hpp_controller.h"
#include "core/plant_control/model_based_estimator.h"
#include "core/scenario/operating_point.h"
#include "host/emulator_node.h"
#include "host/topology.h"
#include "idl/hpp_msgs.h"

namespace hpp {

// Everything the HPPC node takes from the scenario and the operating point, resolved once.
struct HppcNodeParams {
  explicit HppcNodeParams(Topology t) : topology(std::move(t)) {}

  Topology topology;
  HppControllerParams controller;  // centralized FC or not: controller_config.h
  double f_nominal_hz = 50.0;
  double p_ref_mw = 0.0;           // P*_HPP (hpp.p_ref_mw)
  Reserve request_up;              // reserves requested at the HPP PoC
  Reserve request_down;
  // Per plant, the FC settings the HPPC sends it (FFR timing, deadbands, the FCR droop from f_n,
  // the plant rating and the FCR full activation), as the aggregate FC of its model-based
  // estimate; the reserves are those of each reference.
  std::array<AssetFcSettings, kPlantCount> plant_fc{};
  // Per plant (kPlantCount, PlantId order), the response from FC power to the PoC the estimate
  // passes through (see above).
  std::vector<TransferFunction> estimator_model;
  // At t = 0.
  double y0_mw = 0.0;
  PlantCapabilities capability{};
  std::array<double, kPlantCount> p_ref_start_mw{};
  std::array<std::pair<Reserve, Reserve>, kPlantCount> reserves_start{};  // (up, down) per plant
};

// Throws ConfigError for controller parameters its blocks refuse or PI targets (hpp.pi) no gains meet.
HppcNodeParams MakeHppcNodeParams(const Scenario& scenario, const OperatingPoint& start);

class HppcNode final : public EmulatorNode {
 public:
  HppcNode(HppcNodeParams params, Bus& bus);

  std::string name() const override { return "hppc"; }
  std::uint32_t id() const override { return kHppcNodeId; }
  NodeSchedule schedule() const override { return p_.topology.hppc_schedule; }
  std::vector<const ReaderBase*> gated_inputs() const override;
  void Tick(SimTime t) override;
  // Restarted HPPC: at its first tick it starts bumplessly from the references the plants report
  // holding (HppController::ResetAtReference; P_FRR = Σ P*_i − P*_HPP while the AGC is on).
  void PrepareRejoin(SimTime join_at) override;

 private:
  // The model-based estimate of plant p with the reserves the HPPC sends it (see the header comment).
  ModelBasedEstimatorParams EstimatorParams(PlantId p, const Reserve& up, const Reserve& down) const;

  const HppcNodeParams p_;
  HppController controller_;
  HppControllerState state_;
  PlantCapabilities capability_{};
  std::array<double, kPlantCount> held_ref_mw_{};  // per plant, as its measurement reports
  bool rejoin_pending_ = false;
  double y_m_mw_ = 0.0;
  double f_hz_;
  bool agc_on_ = false;
  double p_frr_set_mw_ = 0.0;
  // Model-based estimate per present plant, and the reserves its settings were built from.
  std::array<std::optional<ModelBasedEstimator>, kPlantCount> estimator_{};
  std::array<ModelBasedEstimatorState, kPlantCount> estimator_state_{};
  std::array<std::pair<Reserve, Reserve>, kPlantCount> estimator_reserves_{};

  std::shared_ptr<Reader<msg::MeterSample>> meter_in_;
  std::shared_ptr<Reader<msg::PlantMeasurement>> plants_in_;
  std::shared_ptr<Reader<msg::OperatorCommand>> operator_in_;
  std::map<std::uint32_t, Writer<msg::PlantReference>> reference_out_;  // per plant id (topic per plant)
  Writer<msg::PlantDiagnostics> diagnostics_out_;
};

}  // namespace hpp
