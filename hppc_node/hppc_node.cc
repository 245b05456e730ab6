#include "hppc_node/hppc_node.h"

#include "core/control/fcr_droop.h"
#include "host/controller_config.h"
#include "host/fc_messages.h"

namespace hpp {

HppcNode::HppcNode(const Scenario& sc, const OperatingPoint& start, Bus& bus)
    : scenario_(sc),
      topology_(sc),
      controller_(HppControllerParamsFor(sc)),
      diagnostics_out_(bus.CreateWriter<msg::PlantDiagnostics>(kTopicPlantDiagnostics,
                                                               Diagnostics(topology_.readers_of_plant_diagnostics()))) {
  for (PlantId p : topology_.plants) {
    reference_out_.emplace(PlantEntityId(p), bus.CreateWriter<msg::PlantReference>(
                                                 PlantReferenceTopic(p), Peers(topology_.readers_of_plant_reference())));
  }
  meter_in_ = bus.CreateReader<msg::MeterSample>(MeterSampleTopic(kHppId), "meter->hppc", Peers(1));
  meter_in_->ExpectProducer(kHppId, topology_.grid_schedule);
  plants_in_ = bus.CreateReader<msg::PlantMeasurement>(kTopicPlantMeasurement, "plant->hppc",
                                                       Peers(topology_.plant_count));
  operator_in_ = bus.CreateReader<msg::OperatorCommand>(kTopicOperatorCommand, "operator->hppc", Peers(1));
  operator_in_->ExpectProducer(kHppId, topology_.grid_schedule);
  std::array<double, kPlantCount> p_ref_now{};
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    capability_[i] = start.plant[i].capability;
    p_ref_now[i] = start.plant[i].dispatch.p_ref_mw;
  }
  for (PlantId p : topology_.plants) plants_in_->ExpectProducer(PlantEntityId(p), topology_.ScheduleOf(PlantEntityId(p)));
  y_m_mw_ = start.p_hpp_mw;
  f_hz_ = sc.grid.power_system.f_nominal_hz;
  controller_.Reset(state_, y_m_mw_, p_ref_now, 0.0);
}

void HppcNode::PrepareRejoin(SimTime join_at) {
  (void)join_at;
  rejoin_pending_ = true;
}

std::vector<const ReaderBase*> HppcNode::gated_inputs() const {
  return {meter_in_.get(), plants_in_.get(), operator_in_.get()};
}

void HppcNode::Tick(SimTime t) {
  // 1. Inputs visible now.
  if (const auto* m = LatestOf(meter_in_->Take(t), kHppId)) {
    y_m_mw_ = m->p_mw();
    f_hz_ = m->f_hz();
  }
  const auto& reports = plants_in_->Take(t);
  for (PlantId p : topology_.plants) {
    if (const auto* r = LatestOf(reports, PlantEntityId(p))) {
      capability_[static_cast<std::size_t>(p)] = PowerCapability{r->p_available_mw(), std::max(0.0, -r->p_min_mw())};
      held_ref_mw_[static_cast<std::size_t>(p)] = r->p_ref_mw();
    }
  }
  if (const auto* cmd = LatestOf(operator_in_->Take(t), kHppId)) {
    agc_on_ = cmd->agc_on();
    p_frr_set_mw_ = cmd->p_frr_set_mw();
  }

  if (rejoin_pending_) {
    rejoin_pending_ = false;
    double sum = 0.0;
    for (double p : held_ref_mw_) sum += p;
    const double p_frr = agc_on_ ? std::max(0.0, sum - scenario_.hpp.p_ref_mw) : 0.0;
    controller_.ResetAtReference(state_, y_m_mw_, held_ref_mw_, p_frr, scenario_.hpp.p_ref_mw + p_frr);
  }

  // 2. Controller.
  HppControllerInput in;
  in.p_hpp_ref_mw = scenario_.hpp.p_ref_mw;
  in.request_up = scenario_.hpp.reserve_up;
  in.request_down = scenario_.hpp.reserve_down;
  in.p_frr_set_mw = p_frr_set_mw_;
  in.agc_active = agc_on_;
  in.y_m_mw = y_m_mw_;
  in.f_hz = f_hz_;
  in.capability = capability_;
  const HppControllerOutput out = controller_.Step(state_, in);

  // 3. References to the plants (paper eqs. 1-3) and diagnostics.
  const double f_n = scenario_.grid.power_system.f_nominal_hz;
  msg::FfrTiming timing;
  timing.rise_s(scenario_.fc.ffr_rise_s);
  timing.duration_s(scenario_.fc.ffr_duration_s);
  timing.fall_s(scenario_.fc.ffr_fall_s);
  for (PlantId p : topology_.plants) {
    const HppPlantCommand& c = out[p];
    msg::PlantReference r;
    r.id(PlantEntityId(p));
    r.p_ref_mw(c.p_ref_mw);
    r.reserve_up(ToMsg(c.up));
    r.reserve_down(ToMsg(c.down));
    r.t_ffr(timing);
    r.db_ffr_hz(scenario_.fc.ffr_deadband_hz);
    r.db_fcr_hz(scenario_.fc.fcr_deadband_hz);
    r.r_fcr_pu(c.up.fcr_mw > 0.0 ? FcrDroop::DroopForFullActivation(f_n, scenario_.fc.fcr_deadband_hz,
                                                                     scenario_.PlantRatingMw(p), c.up.fcr_mw,
                                                                     scenario_.fc.fcr_full_activation_hz)
                                 : 0.0);
    r.p_offset_mw(c.p_offset_mw);
    reference_out_.at(PlantEntityId(p)).Write(r, t);
  }
  msg::PlantDiagnostics d;
  d.id(kHppId);
  d.y_d_hat_mw(out.y_d_hat_mw);
  d.p_ref_mw(out.r_mw);
  d.u_mw(out.u_hpp_mw);
  d.frob_estimate_mw(out.frob_estimate_mw);
  d.y_d_model_mw(0.0);
  d.p_frr_mw(out.p_frr_mw);
  diagnostics_out_.Write(d, t);
}

}  // namespace hpp
