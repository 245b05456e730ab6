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

#include <map>
#include <array>
#include <memory>
#include <string>

#include "bus/bus.h"
#include "core/plant_control/hpp_controller.h"
#include "core/scenario/operating_point.h"
#include "host/emulator_node.h"
#include "host/topology.h"
#include "idl/hpp_msgs.h"

namespace hpp {

class HppcNode final : public EmulatorNode {
 public:
  HppcNode(const Scenario& scenario, const OperatingPoint& start, Bus& bus);

  std::string name() const override { return "hppc"; }
  std::uint32_t id() const override { return kHppcNodeId; }
  NodeSchedule schedule() const override { return topology_.hppc_schedule; }
  std::vector<const ReaderBase*> gated_inputs() const override;
  void Tick(SimTime t) override;
  // Restarted HPPC: at its first tick it starts bumplessly from the references the plants report
  // holding (HppController::ResetAtReference; P_FRR = Σ P*_i − P*_HPP while the AGC is on).
  void PrepareRejoin(SimTime join_at) override;

 private:
  const Scenario& scenario_;
  Topology topology_;
  HppController controller_;
  HppControllerState state_;
  PlantCapabilities capability_{};
  std::array<double, kPlantCount> held_ref_mw_{};  // per plant, as its measurement reports
  bool rejoin_pending_ = false;
  double y_m_mw_ = 0.0;
  double f_hz_ = 50.0;
  bool agc_on_ = false;
  double p_frr_set_mw_ = 0.0;

  std::shared_ptr<Reader<msg::MeterSample>> meter_in_;
  std::shared_ptr<Reader<msg::PlantMeasurement>> plants_in_;
  std::shared_ptr<Reader<msg::OperatorCommand>> operator_in_;
  std::map<std::uint32_t, Writer<msg::PlantReference>> reference_out_;  // per plant id (topic per plant)
  Writer<msg::PlantDiagnostics> diagnostics_out_;
};

}  // namespace hpp
