#include "core/scenario/controller_config.h"

#include <string>

#include "core/config/config_node.h"

namespace hpp {

bool FcInAssets(const Scenario& sc) { return sc.hpp.architecture == Architecture::kDistributed; }

TransferFunction PlantNominalModel(const Scenario& sc, PlantId plant) {
  NominalAssetParams nominal;
  nominal.setpoint_lag_s = sc.plant(plant).assets.controller.setpoint_lag_s;
  // Reduced model: for the WT only the MSC power loop (the DC-voltage loop is much faster and
  // its order-6 realisation cannot be discretised with the FROB filter; nominal_models.h).
  return ReducedPlantModel(AssetKindOf(plant), nominal);
}

PlantControllerParams PlantControllerParamsFor(const Scenario& sc, PlantId plant) {
  const PlantSpec& ps = sc.plant(plant);
  PlantControllerParams p;
  p.period_s = sc.timing.plant_period.seconds();
  // Centralized: the HPPC's FC offsets arrive in the reference; there is no asset FC to compensate.
  p.strategy = FcInAssets(sc) ? ps.strategy : CompensationStrategy::kNone;
  p.nominal_model = PlantNominalModel(sc, plant);
  if (ps.pi.kp) {
    p.auto_tune = false;
    p.kp = *ps.pi.kp;
    p.ki = *ps.pi.ki;
  } else {
    // Tune for the scenario's targets (default: the paper's 0.25 Hz crossover, 150°).
    PiTuningTargets t;
    t.bandwidth_hz = ps.pi.crossover_hz;
    t.phase_margin_deg = ps.pi.phase_margin_deg;
    t.definition = BandwidthDefinition::kCrossover;
    const PiTuningResult r = TunePi(p.nominal_model, t);
    if (!r.feasible) throw ConfigError(std::string("plants.") + PlantName(plant) + ".pi: " + r.message);
    p.auto_tune = false;
    p.kp = r.kp;
    p.ki = r.ki;
  }
  p.frob_order = ps.frob.order;
  p.frob_omega_c_rad_s = ps.frob.omega_c_rad_s;
  p.frob_method = ps.frob.method;
  return p;
}

HppControllerParams HppControllerParamsFor(const Scenario& sc) {
  HppControllerParams p;
  p.period_s = sc.timing.hppc_period.seconds();
  p.strategy = sc.hpp.strategy;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    const auto id = static_cast<PlantId>(i);
    const PlantControllerParams pc = PlantControllerParamsFor(sc, id);
    p.plant_models[i] = ClosedLoopPlantModel(pc.nominal_model, pc.kp, pc.ki);
  }
  if (sc.hpp.pi.kp) {
    p.auto_tune = false;
    p.kp = *sc.hpp.pi.kp;
    p.ki = *sc.hpp.pi.ki;
  } else {
    p.tuning_targets.bandwidth_hz = sc.hpp.pi.crossover_hz;
    p.tuning_targets.phase_margin_deg = sc.hpp.pi.phase_margin_deg;
    p.tuning_targets.definition = BandwidthDefinition::kCrossover;
  }
  p.frob_order = sc.hpp.frob.order;
  p.frob_omega_c_rad_s = sc.hpp.frob.omega_c_rad_s;
  p.frob_method = sc.hpp.frob.method;
  p.dispatch = sc.hpp.dispatch;
  p.frr_full_activation_s = sc.hpp.frr_full_activation_s;
  p.centralized = !FcInAssets(sc);
  AssetFcSettings& fc = p.centralized_fc;
  fc.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
  fc.p_rated_mw = sc.hpp.rating_mw;
  fc.ffr_rearm_s = sc.fc.ffr_rearm_s;
  fc.fcr_full_activation_hz = sc.fc.fcr_full_activation_hz;
  fc.reserve_up = {sc.hpp.reserve_up.ffr_mw, sc.hpp.reserve_up.fcr_mw, sc.hpp.reserve_up.frr_mw};
  fc.reserve_down = {sc.hpp.reserve_down.ffr_mw, sc.hpp.reserve_down.fcr_mw, sc.hpp.reserve_down.frr_mw};
  fc.t_ffr = sc.fc.ffr_timing();
  fc.ffr_deadband_hz = sc.fc.ffr_deadband_hz;
  fc.fcr_deadband_hz = sc.fc.fcr_deadband_hz;
  return p;
}

AssetControllerParams AssetControllerParamsFor(const Scenario& sc, const AssetOperatingPoint& op) {
  AssetControllerParams p = sc.plant(op.info.plant).assets.controller;
  p.fc.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
  p.fc.p_rated_mw = op.info.rated_mw;
  p.fc.ffr_rearm_s = sc.fc.ffr_rearm_s;
  p.fc.fcr_full_activation_hz = sc.fc.fcr_full_activation_hz;
  // Centralized: FFR and FCR live in the HPPC, the assets only follow setpoints.
  if (FcInAssets(sc)) {
    p.fc.reserve_up = {op.reserve_up.ffr_mw, op.reserve_up.fcr_mw, op.reserve_up.frr_mw};
    p.fc.reserve_down = {op.reserve_down.ffr_mw, op.reserve_down.fcr_mw, op.reserve_down.frr_mw};
  } else {
    p.fc.reserve_up = {};
    p.fc.reserve_down = {};
  }
  p.fc.t_ffr = sc.fc.ffr_timing();
  p.fc.ffr_deadband_hz = sc.fc.ffr_deadband_hz;
  p.fc.fcr_deadband_hz = sc.fc.fcr_deadband_hz;
  return p;
}

}  // namespace hpp
