#include "hppc_node/hppc_node.h"

#include "core/control/fcr_droop.h"
#include "core/plant_control/nominal_models.h"
#include "core/config/config_node.h"
#include "core/scenario/controller_config.h"
#include "host/fc_messages.h"

namespace hpp {

HppcNodeParams MakeHppcNodeParams(const Scenario& sc, const OperatingPoint& start) {
  HppcNodeParams p{Topology(sc)};
  p.controller = HppControllerParamsFor(sc);
  try {
    p.controller.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("hpp: ") + e.what());
  }
  if (p.controller.auto_tune) {  // the controller tunes again, the same way; here it fails as configuration
    const PiTuningResult r = TunedHppGains(p.controller.plant_models[static_cast<std::size_t>(PlantId::kEss)], p.controller.tuning_targets);
    if (!r.feasible) throw ConfigError("hpp.pi: no feasible PI gains for the targets: " + r.message);
  }
  p.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
  p.p_ref_mw = sc.hpp.p_ref_mw;
  p.request_up = sc.hpp.reserve_up;
  p.request_down = sc.hpp.reserve_down;
  const bool fc_in_assets = FcInAssets(sc);
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    const auto plant = static_cast<PlantId>(i);
    AssetFcSettings& s = p.plant_fc[i];
    s.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
    s.p_rated_mw = sc.PlantRatingMw(plant);
    s.ffr_rearm_s = sc.fc.ffr_rearm_s;
    s.fcr_full_activation_hz = sc.fc.fcr_full_activation_hz;
    s.t_ffr = sc.fc.ffr_timing();
    s.ffr_deadband_hz = sc.fc.ffr_deadband_hz;
    s.fcr_deadband_hz = sc.fc.fcr_deadband_hz;
    // Distributed: the assets' response passes the plant controller (G_A,red). Centralized: the
    // HPPC's offsets pass the plant's closed loop (the model its MISO FROB uses too).
    p.estimator_model.push_back(fc_in_assets ? ReducedAssetModel(AssetKindOf(plant)) : p.controller.plant_models[i]);
    p.capability[i] = start.plant[i].capability;
    p.p_ref_start_mw[i] = start.plant[i].dispatch.p_ref_mw;
    p.reserves_start[i] = {start.plant[i].dispatch.up, start.plant[i].dispatch.down};
  }
  p.y0_mw = start.p_hpp_mw;
  return p;
}

HppcNode::HppcNode(HppcNodeParams params, Bus& bus)
    : p_(std::move(params)),
      controller_(p_.controller),
      capability_(p_.capability),
      y_m_mw_(p_.y0_mw),
      f_hz_(p_.f_nominal_hz),
      diagnostics_out_(bus.CreateWriter<msg::PlantDiagnostics>(
          kTopicPlantDiagnostics, Diagnostics(p_.topology.readers_of_plant_diagnostics()))) {
  const Topology& topo = p_.topology;
  for (PlantId p : topo.plants) {
    reference_out_.emplace(PlantEntityId(p), bus.CreateWriter<msg::PlantReference>(
                                                 PlantReferenceTopic(p), Setpoints(Peers(topo.readers_of_plant_reference()))));
  }
  meter_in_ = bus.CreateReader<msg::MeterSample>(MeterSampleTopic(kHppId), "meter->hppc", Peers(1));
  meter_in_->ExpectProducer(kHppId, topo.MeterReportsOf(kHppId).report);
  plants_in_ = bus.CreateReader<msg::PlantMeasurement>(kTopicPlantMeasurement, "plant->hppc", Peers(topo.plant_count));
  operator_in_ = bus.CreateReader<msg::OperatorCommand>(kTopicOperatorCommand, "operator->hppc", Peers(1));
  operator_in_->ExpectProducer(kHppId, topo.OperatorReports().report);
  for (PlantId p : topo.plants) plants_in_->ExpectProducer(PlantEntityId(p), topo.ScheduleOf(PlantEntityId(p)));
  controller_.Reset(state_, y_m_mw_, p_.p_ref_start_mw, 0.0);
  for (PlantId p : topo.plants) {
    const auto i = static_cast<std::size_t>(p);
    estimator_reserves_[i] = p_.reserves_start[i];
    estimator_[i].emplace(EstimatorParams(p, p_.reserves_start[i].first, p_.reserves_start[i].second));
    estimator_[i]->Reset(estimator_state_[i]);
  }
}

ModelBasedEstimatorParams HppcNode::EstimatorParams(PlantId p, const Reserve& up, const Reserve& down) const {
  const auto i = static_cast<std::size_t>(p);
  ModelBasedEstimatorParams m;
  m.period_s = p_.topology.hppc_schedule.period.seconds();
  AssetFcSettings fc = p_.plant_fc[i];
  fc.reserve_up = up;
  fc.reserve_down = down;
  m.asset_fc = {fc};
  m.asset_model = p_.estimator_model[i];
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
  for (PlantId p : p_.topology.plants) {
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
    const double p_frr = agc_on_ ? std::max(0.0, sum - p_.p_ref_mw) : 0.0;
    controller_.ResetAtReference(state_, y_m_mw_, held_ref_mw_, p_frr, p_.p_ref_mw + p_frr);
  }

  // 2. Controller.
  HppControllerInput in;
  in.p_hpp_ref_mw = p_.p_ref_mw;
  in.request_up = p_.request_up;
  in.request_down = p_.request_down;
  in.p_frr_set_mw = p_frr_set_mw_;
  in.agc_active = agc_on_;
  in.y_m_mw = y_m_mw_;
  in.f_hz = f_hz_;
  in.capability = capability_;
  const double dt_s = p_.topology.hppc_schedule.period.seconds();
  for (PlantId p : p_.topology.plants) {
    const auto i = static_cast<std::size_t>(p);
    in.y_d_model_mw += estimator_[i]->Step(estimator_state_[i], f_hz_, dt_s).y_d_model_mw;
  }
  const HppControllerOutput out = controller_.Step(state_, in);

  // 3. References to the plants (paper eqs. 1-3) and diagnostics.
  for (PlantId p : p_.topology.plants) {
    const auto i = static_cast<std::size_t>(p);
    const AssetFcSettings& fc = p_.plant_fc[i];
    const HppPlantCommand& c = out[p];
    msg::PlantReference r;
    r.id(PlantEntityId(p));
    r.p_ref_mw(c.p_ref_mw);
    r.reserve_up(ToMsg(c.up));
    r.reserve_down(ToMsg(c.down));
    r.t_ffr(ToMsg(fc.t_ffr));
    r.db_ffr_hz(fc.ffr_deadband_hz);
    r.db_fcr_hz(fc.fcr_deadband_hz);
    r.r_fcr_pu(c.up.fcr_mw > 0.0 ? FcrDroop::DroopForFullActivation(fc.f_nominal_hz, fc.fcr_deadband_hz, fc.p_rated_mw,
                                                                     c.up.fcr_mw, fc.fcr_full_activation_hz)
                                 : 0.0);
    r.p_offset_mw(c.p_offset_mw);
    reference_out_.at(PlantEntityId(p)).Write(r, t);
    // New reserves reach the estimate from the next period, as they reach the plant. The
    // dynamics' state and a running FFR shot carry over (model_based_estimator.h).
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
