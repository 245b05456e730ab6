#include "asset_node/asset_node.h"

#include <cmath>

#include "core/physics/random.h"
#include "host/fc_messages.h"

namespace hpp {
namespace {

AssetControllerParams ControllerParams(const Scenario& sc, const AssetOperatingPoint& op) {
  AssetControllerParams p = sc.plant(op.info.plant).assets.controller;
  p.fc.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
  p.fc.p_rated_mw = op.info.rated_mw;
  p.fc.ffr_rearm_s = sc.fc.ffr_rearm_s;
  p.fc.fcr_full_activation_hz = sc.fc.fcr_full_activation_hz;
  p.fc.reserve_up = {op.reserve_up.ffr_mw, op.reserve_up.fcr_mw, op.reserve_up.frr_mw};
  p.fc.reserve_down = {op.reserve_down.ffr_mw, op.reserve_down.fcr_mw, op.reserve_down.frr_mw};
  p.fc.t_ffr = sc.fc.ffr_timing();
  p.fc.ffr_deadband_hz = sc.fc.ffr_deadband_hz;
  p.fc.fcr_deadband_hz = sc.fc.fcr_deadband_hz;
  // Centralized mode: FFR and FCR live in the HPPC, the assets only follow setpoints.
  if (sc.hpp.architecture == Architecture::kCentralized) {
    p.fc.reserve_up = {};
    p.fc.reserve_down = {};
  }
  return p;
}

msg::AssetStatus StatusOf(const AssetControllerOutput& c, const AssetDeviceOutput& d) {
  if (c.limited) return msg::ASSET_STATUS_LIMITED;
  if (c.p_setpoint_part_mw < d.p_available_mw - 1e-6 && d.p_available_mw > 0.0) {
    return msg::ASSET_STATUS_DERATED;
  }
  return msg::ASSET_STATUS_OK;
}

}  // namespace

AssetNode::AssetNode(const Scenario& sc, const OperatingPoint& start, std::uint32_t asset_id, Bus& bus)
    : scenario_(sc),
      topology_(sc),
      info_(start.asset(asset_id).info),
      schedule_{sc.timing.asset_period, kZeroTime},
      substep_(sc.timing.physics_substep),
      device_(info_.kind, sc.AssetSpecOf(asset_id)),
      controller_(ControllerParams(sc, start.asset(asset_id))),
      pll_(sc.grid.pll),
      f_grid_hz_(sc.grid.power_system.f_nominal_hz),
      f_local_hz_(f_grid_hz_),
      setpoint_mw_(start.asset(asset_id).p_setpoint_mw),
      faults_(sc.FaultsOfAsset(asset_id)),
      output_(bus.CreateWriter<msg::AssetMeasurement>(kTopicAssetOutput, Peers(topology_.readers_of_asset_output()))),
      measurement_(bus.CreateWriter<msg::AssetMeasurement>(AssetMeasurementTopic(info_.plant),
                                                           NotRecorded(Peers(topology_.readers_of_asset_measurement())))),
      reports_(topology_.AssetReportsOf(asset_id)),
      diagnostics_(bus.CreateWriter<msg::AssetDiagnostics>(
          kTopicAssetDiagnostics, Diagnostics(topology_.readers_of_asset_diagnostics()))) {
  grid_frequency_ = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset", Peers(1));
  grid_frequency_->ExpectProducer(kHppId, topology_.grid_schedule);
  reference_ = bus.CreateReader<msg::AssetReference>(AssetReferenceTopic(info_.id), "plant->asset", Peers(1));
  reference_->ExpectProducer(info_.id, topology_.ScheduleOf(PlantEntityId(info_.plant)));

  device_.Initialise(setpoint_mw_);
  controller_.Reset(controller_state_, setpoint_mw_);
  pll_state_ = pll_.InitialState(f_grid_hz_, DeriveSeed(sc.seed, info_.id));
  last_.p_order_mw = setpoint_mw_;
  last_.p_setpoint_part_mw = setpoint_mw_;
}

std::vector<const ReaderBase*> AssetNode::gated_inputs() const {
  return {grid_frequency_.get(), reference_.get()};
}

AssetFcSettings AssetNode::SettingsFrom(const msg::AssetReference& ref) const {
  AssetFcSettings s = controller_.fc().settings();
  s.reserve_up = FromMsg(ref.reserve_up());
  s.reserve_down = FromMsg(ref.reserve_down());
  s.t_ffr = FromMsg(ref.t_ffr());
  s.ffr_deadband_hz = ref.db_ffr_hz();
  s.fcr_deadband_hz = ref.db_fcr_hz();
  if (ref.r_fcr_pu() > 0.0) {
    s.fcr_droop_pu = ref.r_fcr_pu();
  } else {
    s.fcr_droop_pu.reset();
  }
  return s;
}

void AssetNode::ApplyReference(const msg::AssetReference& ref) {
  setpoint_mw_ = ref.p_ref_mw();
  new_setpoint_ = true;
  const AssetFcSettings next = SettingsFrom(ref);
  if (next != controller_.fc().settings()) controller_.ReplaceFcSettings(next);
}

void AssetNode::ApplyFaults(SimTime t) {
  bool malfunction = false;
  bool trip = false;
  for (const auto& f : faults_) {
    if (!f.ActiveAt(t)) continue;
    malfunction = malfunction || f.kind() == FaultKind::kFcMalfunction;
    trip = trip || f.kind() == FaultKind::kAssetTrip;
  }
  if (malfunction != controller_.fc().settings().malfunction) {
    AssetFcSettings s = controller_.fc().settings();
    s.malfunction = malfunction;
    controller_.ReplaceFcSettings(s);
  }
  if (trip && !device_.tripped()) {
    device_.Trip();
    last_ = {};
  } else if (!trip && device_.tripped()) {
    device_.Reconnect(t.seconds());
    controller_.Reset(controller_state_, 0.0);
    last_ = {};
  }
}

void AssetNode::Tick(SimTime t) {
  // 1. Inputs visible now, faults due now.
  if (const auto* f = LatestOf(grid_frequency_->Take(t), kHppId)) f_grid_hz_ = f->f_hz();
  if (const auto* ref = LatestOf(reference_->Take(t), info_.id)) ApplyReference(*ref);
  if (!faults_.empty()) ApplyFaults(t);
  const bool tripped = device_.tripped();

  // 2. Outputs of time t.
  const AssetDeviceOutput& dev = device_.output();
  msg::AssetMeasurement m;
  m.id(info_.id);
  m.p_mw(dev.p_mw);
  m.p_available_mw(dev.p_available_mw);
  m.p_min_mw(dev.p_min_mw);
  m.soc_pu(dev.soc_pu);
  m.status(tripped ? msg::ASSET_STATUS_TRIPPED : StatusOf(last_, dev));
  m.status_code(last_.watchdog_tripped ? 1u : 0u);
  m.f_hz(f_local_hz_);
  m.p_setpoint_mw(setpoint_mw_);
  output_.Write(m, t);
  if (reports_.SendsAt(t)) measurement_.Write(m, t);

  msg::AssetDiagnostics d;
  d.id(info_.id);
  d.p_d_mw(last_.p_d_mw);
  d.p_ffr_mw(last_.p_ffr_mw);
  d.p_fcr_mw(last_.p_fcr_mw);
  d.malfunction(controller_.fc().settings().malfunction);
  diagnostics_.Write(d, t);

  // 3. Physics over [t, t + period).
  const double dt_s = substep_.seconds();
  const std::int64_t n = schedule_.period.ns() / substep_.ns();
  for (std::int64_t k = 0; k < n; ++k) {
    const double t_s = (t + substep_ * k).seconds();
    const double f_local = pll_.Step(pll_state_, f_grid_hz_, dt_s);
    f_local_hz_ = f_local;
    if (tripped) continue;  // disconnected: controller and device frozen, output 0
    AssetControllerInput in;
    in.setpoint_mw = setpoint_mw_;
    in.setpoint_received = new_setpoint_;
    in.f_hz = f_local;
    in.p_available_mw = device_.output().p_available_mw;
    new_setpoint_ = false;
    last_ = controller_.Step(controller_state_, in, dt_s);
    device_.Step(last_.p_order_mw, t_s, dt_s);
  }
}

}  // namespace hpp
