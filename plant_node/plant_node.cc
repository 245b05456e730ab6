#include "plant_node/plant_node.h"

#include "core/control/fcr_droop.h"
#include "core/config/config_node.h"
#include "core/plant_control/nominal_models.h"
#include "core/scenario/controller_config.h"
#include "host/fc_messages.h"

namespace hpp {
namespace {

// The FC settings of a plant reference that reach the assets' frequency controllers, and so
// the model-based estimator's copies of them. FRR is left out on purpose: no asset FC acts on
// it, and the HPPC lowers the FRR reserve continuously while FRR is activated, which must not
// restart the estimator. Defaulted equality: every other field counts.
struct ReferenceFcSettings {
  Reserve up;
  Reserve down;
  FfrTiming t_ffr;
  double db_ffr_hz = 0.0;
  double db_fcr_hz = 0.0;
  friend bool operator==(const ReferenceFcSettings&, const ReferenceFcSettings&) = default;
};

ReferenceFcSettings FcSettingsOf(const msg::PlantReference& r) {
  ReferenceFcSettings s{FromMsg(r.reserve_up()), FromMsg(r.reserve_down()), FromMsg(r.t_ffr()), r.db_ffr_hz(),
                        r.db_fcr_hz()};
  s.up.frr_mw = 0.0;
  s.down.frr_mw = 0.0;
  return s;
}

}  // namespace

msg::PlantReference InitialPlantReference(const Scenario& sc, const OperatingPoint& start, PlantId plant) {
  const PlantDispatch& d = start.plant[static_cast<std::size_t>(plant)].dispatch;
  msg::PlantReference r;
  r.id(PlantEntityId(plant));
  r.p_ref_mw(d.p_ref_mw);
  r.reserve_up(ToMsg(d.up));
  r.reserve_down(ToMsg(d.down));
  r.t_ffr(ToMsg(sc.fc.ffr_timing()));
  r.db_ffr_hz(sc.fc.ffr_deadband_hz);
  r.db_fcr_hz(sc.fc.fcr_deadband_hz);
  const double rating = sc.PlantRatingMw(plant);
  r.r_fcr_pu(d.up.fcr_mw > 0.0 ? FcrDroop::DroopForFullActivation(sc.grid.power_system.f_nominal_hz,
                                                                   sc.fc.fcr_deadband_hz, rating, d.up.fcr_mw,
                                                                   sc.fc.fcr_full_activation_hz)
                               : 0.0);
  r.p_offset_mw(0.0);
  return r;
}

PlantNodeParams MakePlantNodeParams(const Scenario& sc, const OperatingPoint& start, PlantId plant) {
  PlantNodeParams p{Topology(sc)};
  p.plant = plant;
  p.assets = sc.AssetsOf(plant);
  if (p.assets.empty()) throw ConfigError(std::string("plants.") + PlantName(plant) + ": the plant has no assets");
  p.controller = PlantControllerParamsFor(sc, plant);
  try {
    p.controller.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("plants.") + PlantName(plant) + ": " + e.what());
  }
  p.assets_run_fc = FcInAssets(sc);
  p.asset_fc.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
  p.asset_fc.ffr_rearm_s = sc.fc.ffr_rearm_s;
  p.asset_fc.fcr_full_activation_hz = sc.fc.fcr_full_activation_hz;
  p.estimator.period_s = sc.timing.plant_period.seconds();
  p.estimator.asset_model = ReducedAssetModel(AssetKindOf(plant));
  p.initial_reference = InitialPlantReference(sc, start, plant);
  for (const AssetInfo& a : p.assets) {
    const AssetOperatingPoint& op = start.asset(a.id);
    p.capability.push_back({op.p_available_mw, -op.p_min_mw});
    p.y0_mw += op.p_setpoint_mw;
  }
  return p;
}

PlantNode::PlantNode(PlantNodeParams params, Bus& bus)
    : p_(std::move(params)),
      controller_(p_.controller),
      reference_(p_.initial_reference),
      f_poc_hz_(p_.asset_fc.f_nominal_hz),
      capability_(p_.capability),
      measurement_out_(bus.CreateWriter<msg::PlantMeasurement>(kTopicPlantMeasurement,
                                                               Peers(p_.topology.readers_of_plant_measurement()))),
      diagnostics_out_(bus.CreateWriter<msg::PlantDiagnostics>(
          kTopicPlantDiagnostics, Diagnostics(p_.topology.readers_of_plant_diagnostics()))) {
  const Topology& topo = p_.topology;
  for (const AssetInfo& a : p_.assets) {
    asset_reference_out_.push_back(
        bus.CreateWriter<msg::AssetReference>(AssetReferenceTopic(a.id), Setpoints(Peers(topo.readers_of_asset_reference()))));
  }
  meter_in_ = bus.CreateReader<msg::MeterSample>(MeterSampleTopic(id()), "meter->plant", Peers(1));
  meter_in_->ExpectProducer(id(), topo.MeterReportsOf(id()).report);
  assets_in_ = bus.CreateReader<msg::AssetMeasurement>(AssetMeasurementTopic(p_.plant), "asset->plant",
                                                       Peers(static_cast<int>(p_.assets.size())));
  reference_in_ = bus.CreateReader<msg::PlantReference>(PlantReferenceTopic(p_.plant), "hppc->plant", Setpoints(Peers(1)));
  reference_in_->ExpectProducer(id(), topo.ScheduleOf(kHppcNodeId));
  for (const AssetInfo& a : p_.assets) assets_in_->ExpectProducer(a.id, topo.AssetReportScheduleOf(a.id));

  dispatch_.resize(p_.assets.size());
  held_setpoint_mw_.assign(p_.assets.size(), 0.0);
  y_m_mw_ = p_.y0_mw;

  // The model-based estimator (#2) knows the FC settings the plant sends (never the assets'
  // malfunction flags).
  DispatchProportional(reference_.p_ref_mw(), FromMsg(reference_.reserve_up()), FromMsg(reference_.reserve_down()),
                       capability_, dispatch_);
  estimator_.emplace(EstimatorParams());
  estimator_->Reset(estimator_state_);
  controller_.Reset(state_, p_.y0_mw, p_.y0_mw);
}

ModelBasedEstimatorParams PlantNode::EstimatorParams() const {
  ModelBasedEstimatorParams p = p_.estimator;
  for (std::size_t i = 0; i < p_.assets.size(); ++i) p.asset_fc.push_back(SettingsForAsset(i));
  return p;
}

AssetFcSettings PlantNode::SettingsForAsset(std::size_t i) const {
  AssetFcSettings s = p_.asset_fc;
  s.p_rated_mw = p_.assets[i].rated_mw;
  if (p_.assets_run_fc) {
    s.reserve_up = dispatch_[i].reserve_up;
    s.reserve_down = dispatch_[i].reserve_down;
  }
  s.t_ffr = FromMsg(reference_.t_ffr());
  s.ffr_deadband_hz = reference_.db_ffr_hz();
  s.fcr_deadband_hz = reference_.db_fcr_hz();
  return s;
}

void PlantNode::SendAssetReferences(SimTime t) {
  const double f_n = p_.asset_fc.f_nominal_hz;
  const bool fc = p_.assets_run_fc;
  for (std::size_t i = 0; i < p_.assets.size(); ++i) {
    const AssetDispatch& d = dispatch_[i];
    msg::AssetReference r;
    r.id(p_.assets[i].id);
    r.p_ref_mw(d.p_setpoint_mw);
    r.reserve_up(ToMsg(fc ? d.reserve_up : Reserve{}));
    r.reserve_down(ToMsg(fc ? d.reserve_down : Reserve{}));
    r.t_ffr(reference_.t_ffr());
    r.db_ffr_hz(reference_.db_ffr_hz());
    r.db_fcr_hz(reference_.db_fcr_hz());
    r.r_fcr_pu(fc && d.reserve_up.fcr_mw > 0.0
                   ? FcrDroop::DroopForFullActivation(f_n, reference_.db_fcr_hz(), p_.assets[i].rated_mw,
                                                      d.reserve_up.fcr_mw, p_.asset_fc.fcr_full_activation_hz)
                   : 0.0);
    asset_reference_out_[i].Write(r, t);
  }
}

void PlantNode::PrepareRejoin(SimTime join_at) {
  (void)join_at;
  rejoin_pending_ = true;
}

std::vector<const ReaderBase*> PlantNode::gated_inputs() const {
  return {meter_in_.get(), assets_in_.get(), reference_in_.get()};
}

void PlantNode::Tick(SimTime t) {
  // 1. Inputs visible now.
  if (const auto* m = LatestOf(meter_in_->Take(t), id())) {
    y_m_mw_ = m->p_mw();
    f_poc_hz_ = m->f_hz();
  }
  const auto& measurements = assets_in_->Take(t);
  for (std::size_t i = 0; i < p_.assets.size(); ++i) {
    if (const auto* a = LatestOf(measurements, p_.assets[i].id)) {
      capability_[i] = {a->p_available_mw(), -a->p_min_mw()};
      held_setpoint_mw_[i] = a->p_setpoint_mw();
    }
  }
  bool settings_changed = false;
  if (const auto* r = LatestOf(reference_in_->Take(t), id())) {
    settings_changed = FcSettingsOf(*r) != FcSettingsOf(reference_);
    reference_ = *r;
  }

  if (rejoin_pending_) {
    rejoin_pending_ = false;
    double u_now = 0.0;
    for (double p : held_setpoint_mw_) u_now += p;
    estimator_.emplace(EstimatorParams());
    estimator_->Reset(estimator_state_);
    controller_.ResetAtReference(state_, y_m_mw_, u_now, reference_.p_ref_mw() + reference_.p_offset_mw());
  }

  // 2. Controller.
  const double dt_s = p_.topology.plant_schedule.period.seconds();
  const ModelBasedEstimate est = estimator_->Step(estimator_state_, f_poc_hz_, dt_s);
  PlantControllerInput in;
  in.p_ref_mw = reference_.p_ref_mw();
  in.p_offset_mw = reference_.p_offset_mw();
  in.y_m_mw = y_m_mw_;
  in.y_d_model_mw = est.y_d_model_mw;
  for (const auto& c : capability_) {
    in.u_max_mw += c.p_available_mw;
    in.u_min_mw -= c.p_charge_max_mw;
  }
  const PlantControllerOutput out = controller_.Step(state_, in);

  // 3. Dispatch to the assets.
  DispatchProportional(out.u_mw, FromMsg(reference_.reserve_up()), FromMsg(reference_.reserve_down()),
                       capability_, dispatch_);
  SendAssetReferences(t);
  if (settings_changed) {
    // New FC settings reach the model-based estimator too (restart its FFR shots unarmed-safe).
    estimator_.emplace(EstimatorParams());
    estimator_->Reset(estimator_state_);
  }

  // 4. Report and diagnostics.
  msg::PlantMeasurement pm;
  pm.id(id());
  pm.p_mw(y_m_mw_);
  pm.p_available_mw(in.u_max_mw);
  pm.p_min_mw(in.u_min_mw);
  pm.reserve_capability_up(reference_.reserve_up());
  pm.reserve_capability_down(reference_.reserve_down());
  pm.y_d_hat_mw(out.frob_estimate_mw);
  pm.p_ref_mw(reference_.p_ref_mw());
  measurement_out_.Write(pm, t);

  msg::PlantDiagnostics diag;
  diag.id(id());
  diag.y_d_hat_mw(out.y_d_hat_mw);
  diag.p_ref_mw(out.reference_mw);
  diag.u_mw(out.u_mw);
  diag.frob_estimate_mw(out.frob_estimate_mw);
  diag.y_d_model_mw(est.y_d_model_mw);
  diag.p_frr_mw(0.0);
  diagnostics_out_.Write(diag, t);
}

}  // namespace hpp
