#include "hppc_node/hppc_node.h"

#include "core/control/fcr_droop.h"
#include "core/plant_control/nominal_models.h"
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
  for (PlantId p : topology_.plants) {
    const auto i = static_cast<std::size_t>(p);
    estimator_reserves_[i] = {start.plant[i].dispatch.up, start.plant[i].dispatch.down};
    estimator_[i].emplace(EstimatorParams(p, start.plant[i].dispatch.up, start.plant[i].dispatch.down));
    estimator_[i]->Reset(estimator_state_[i]);
  }
}

AssetFcSettings HppcNode::PlantFcSettings(PlantId p, const Reserve& up, const Reserve& down) const {
  AssetFcSettings s;
  s.f_nominal_hz = scenario_.grid.power_system.f_nominal_hz;
  s.p_rated_mw = scenario_.PlantRatingMw(p);
  s.ffr_rearm_s = scenario_.fc.ffr_rearm_s;
  s.fcr_full_activation_hz = scenario_.fc.fcr_full_activation_hz;
  s.reserve_up = up;
  s.reserve_down = down;
  s.t_ffr = scenario_.fc.ffr_timing();
  s.ffr_deadband_hz = scenario_.fc.ffr_deadband_hz;
  s.fcr_deadband_hz = scenario_.fc.fcr_deadband_hz;
  return s;
}

ModelBasedEstimatorParams HppcNode::EstimatorParams(PlantId p, const Reserve& up, const Reserve& down) const {
  ModelBasedEstimatorParams m;
  m.period_s = topology_.hppc_schedule.period.seconds();
  m.asset_fc = {PlantFcSettings(p, up, down)};
  // Distributed: the assets' response passes the plant controller (G_A,red). Centralized: the
  // HPPC's offsets pass the plant's closed loop (the model its MISO FROB uses too).
  m.asset_model = scenario_.hpp.architecture == Architecture::kCentralized
                      ? controller_.params().plant_models[static_cast<std::size_t>(p)]
                      : ReducedAssetModel(AssetKindOf(p));
  return m;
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
  const double dt_s = topology_.hppc_schedule.period.seconds();
  for (PlantId p : topology_.plants) {
    const auto i = static_cast<std::size_t>(p);
    in.y_d_model_mw += estimator_[i]->Step(estimator_state_[i], f_hz_, dt_s).y_d_model_mw;
  }
  const HppControllerOutput out = controller_.Step(state_, in);

  // 3. References to the plants (paper eqs. 1-3) and diagnostics.
  const double f_n = scenario_.grid.power_system.f_nominal_hz;
  const msg::FfrTiming timing = ToMsg(scenario_.fc.ffr_timing());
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
    // New reserves reach the estimate from the next period, as they reach the plant. The
    // dynamics' state and a running FFR shot carry over (model_based_estimator.h).
    const auto i = static_cast<std::size_t>(p);
    if (estimator_reserves_[i] != std::make_pair(c.up, c.down)) {
      estimator_reserves_[i] = {c.up, c.down};
      estimator_[i].emplace(EstimatorParams(p, c.up, c.down));
    }
  }
  msg::PlantDiagnostics d;
  d.id(kHppId);
  d.y_d_hat_mw(out.y_d_hat_mw);
  d.p_ref_mw(out.r_mw);
  d.u_mw(out.u_hpp_mw);
  d.frob_estimate_mw(out.frob_estimate_mw);
  d.y_d_model_mw(in.y_d_model_mw);
  d.p_frr_mw(out.p_frr_mw);
  diagnostics_out_.Write(d, t);
}

}  // namespace hpp
