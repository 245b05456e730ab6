#include "asset_node/asset_node.h"

#include <cmath>

#include "core/config/config_node.h"
#include "core/physics/random.h"
#include "core/scenario/controller_config.h"
#include "host/fc_messages.h"

namespace hpp {
namespace {

msg::AssetStatus StatusOf(const AssetControllerOutput& c, const AssetDeviceOutput& d) {
  if (c.limited) return msg::ASSET_STATUS_LIMITED;
  if (c.p_setpoint_part_mw < d.p_available_mw - 1e-6 && d.p_available_mw > 0.0) {
    return msg::ASSET_STATUS_DERATED;
  }
  return msg::ASSET_STATUS_OK;
}

}  // namespace

AssetNodeParams MakeAssetNodeParams(const Scenario& sc, const OperatingPoint& start, std::uint32_t asset_id,
                                    const std::string& kind) {
  const AssetOperatingPoint* op = nullptr;
  for (const auto& a : start.assets) {
    if (a.info.id == asset_id) op = &a;
  }
  if (op == nullptr) throw ConfigError("asset " + std::to_string(asset_id) + ": no such asset in this scenario");
  if (!kind.empty() && kind != ToString(op->info.kind)) {
    throw ConfigError("--kind " + kind + " does not match asset " + std::to_string(asset_id) + " (a " +
                      ToString(op->info.kind) + " in this scenario)");
  }
  AssetNodeParams p{Topology(sc)};
  p.info = op->info;
  p.schedule = {sc.timing.asset_period, kZeroTime};
  p.physics_substep = sc.timing.physics_substep;
  if (!p.schedule.period.IsMultipleOf(p.physics_substep)) {
    throw ConfigError("time.physics_substep_s: must divide time.asset_period_s exactly");
  }
  p.device = sc.AssetSpecOf(asset_id);
  p.controller = AssetControllerParamsFor(sc, *op);
  try {
    p.controller.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError("asset " + p.info.name + " (" + std::to_string(asset_id) + "): " + e.what());
  }
  p.pll = sc.grid.pll;
  p.pll_seed = DeriveSeed(sc.seed, asset_id);
  p.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
  p.setpoint_mw = op->p_setpoint_mw;
  p.faults = sc.FaultsOfAsset(asset_id);
  return p;
}

AssetNode::AssetNode(AssetNodeParams params, Bus& bus)
    : p_(std::move(params)),
      device_(p_.info.kind, p_.device),
      controller_(p_.controller),
      pll_(p_.pll),
      f_grid_hz_(p_.f_nominal_hz),
      f_local_hz_(f_grid_hz_),
      setpoint_mw_(p_.setpoint_mw),
      output_(bus.CreateWriter<msg::AssetMeasurement>(kTopicAssetOutput, Peers(p_.topology.readers_of_asset_output()))),
      measurement_(bus.CreateWriter<msg::AssetMeasurement>(
          AssetMeasurementTopic(p_.info.plant), NotRecorded(Peers(p_.topology.readers_of_asset_measurement())))),
      reports_(p_.topology.AssetReportsOf(p_.info.id)),
      diagnostics_(bus.CreateWriter<msg::AssetDiagnostics>(
          kTopicAssetDiagnostics, Diagnostics(p_.topology.readers_of_asset_diagnostics()))) {
  grid_frequency_ = bus.CreateReader<msg::GridFrequency>(kTopicGridFrequency, "grid->asset", Peers(1));
  grid_frequency_->ExpectProducer(kHppId, p_.topology.grid_schedule);
  reference_ = bus.CreateReader<msg::AssetReference>(AssetReferenceTopic(p_.info.id), "plant->asset", Setpoints(Peers(1)));
  reference_->ExpectProducer(p_.info.id, p_.topology.ScheduleOf(PlantEntityId(p_.info.plant)));

  device_.Initialise(setpoint_mw_);
  controller_.Reset(controller_state_, setpoint_mw_);
  pll_state_ = pll_.InitialState(f_grid_hz_, p_.pll_seed);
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
  for (const auto& f : p_.faults) {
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
  if (const auto* ref = LatestOf(reference_->Take(t), p_.info.id)) ApplyReference(*ref);
  if (!p_.faults.empty()) ApplyFaults(t);
  const bool tripped = device_.tripped();

  // 2. Outputs of time t.
  const AssetDeviceOutput& dev = device_.output();
  msg::AssetMeasurement m;
  m.id(p_.info.id);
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
  d.id(p_.info.id);
  d.p_d_mw(last_.p_d_mw);
  d.p_ffr_mw(last_.p_ffr_mw);
  d.p_fcr_mw(last_.p_fcr_mw);
  d.malfunction(controller_.fc().settings().malfunction);
  diagnostics_.Write(d, t);

  // 3. Physics over [t, t + period).
  const SimTime substep = p_.physics_substep;
  const double dt_s = substep.seconds();
  const std::int64_t n = p_.schedule.period.ns() / substep.ns();
  for (std::int64_t k = 0; k < n; ++k) {
    const double t_s = (t + substep * k).seconds();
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
