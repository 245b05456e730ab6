#include "grid_node/grid_node.h"

#include "core/physics/random.h"

namespace hpp {
GridNodeParams MakeGridNodeParams(const Scenario& sc, const OperatingPoint& start) {
  GridNodeParams p{Topology(sc)};
  p.power_system = sc.grid.power_system;
  p.power_system.events = sc.GridEvents();
  p.p_hpp_start_mw = start.p_hpp_mw;
  for (const auto& a : start.assets) p.asset_start_mw.emplace_back(a.info.id, a.p_setpoint_mw);
  const auto add_meter = [&](std::uint32_t id, double rating_mw) {
    GridNodeParams::Meter m;
    m.id = id;
    m.params = sc.grid.meter;
    m.params.rating_mw = rating_mw;
    m.seed = DeriveSeed(sc.seed, 0x6d657465720000ULL + id);
    m.faults = sc.FaultsOfMeter(id);
    p.meters.push_back(std::move(m));
  };
  add_meter(kHppId, sc.hpp.rating_mw);
  for (PlantId plant : p.topology.plants) add_meter(PlantEntityId(plant), sc.PlantRatingMw(plant));
  for (const EventSpec& e : sc.events) {
    if (e.kind == EventKind::kAgcOn || e.kind == EventKind::kAgcOff || e.kind == EventKind::kFrrSet) {
      p.operator_events.push_back(e);
    }
  }
  return p;
}

GridNode::GridNode(GridNodeParams params, Bus& bus)
    : p_(std::move(params)),
      power_system_(p_.power_system),
      state_(power_system_.InitialState(p_.p_hpp_start_mw)),
      frequency_out_(bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency,
                                                          Peers(p_.topology.readers_of_grid_frequency()))),
      operator_out_(bus, kTopicOperatorCommand, p_.topology.readers_of_operator(), p_.topology.OperatorReports()) {
  const Topology& topo = p_.topology;
  assets_in_ = bus.CreateReader<msg::AssetMeasurement>(kTopicAssetOutput, "asset->grid", Peers(topo.asset_count));
  for (const auto& [id, p_mw] : p_.asset_start_mw) {
    assets_in_->ExpectProducer(id, topo.ScheduleOf(id));
    asset_p_mw_[id] = p_mw;
  }
  for (const GridNodeParams::Meter& m : p_.meters) {
    PocMeter meter(m.params);
    PocMeterState st = meter.InitialState(m.seed);
    meters_.push_back({m.id, meter, st, m.faults, 0.0, 0.0, false,
                       {bus, MeterSampleTopic(m.id), topo.readers_of_meter(), topo.MeterReportsOf(m.id)}});
  }
}

void GridNode::Tick(SimTime t) {
  // 1. Asset powers visible now.
  for (const auto& item : assets_in_->Take(t)) asset_p_mw_[item.sample.id()] = item.sample.p_mw();

  // Operator events due by t (the AGC itself is a scheduled event of the power system).
  for (const auto& e : p_.operator_events) {
    if (e.at > t) continue;
    if (e.kind == EventKind::kAgcOn) agc_on_ = true;
    if (e.kind == EventKind::kAgcOff) agc_on_ = false;
    if (e.kind == EventKind::kFrrSet) p_frr_set_mw_ = e.value;
  }

  // 2. Outputs of time t. The meters (a few readers each: plant controllers, HPPC) and the
  // operator command go out before the frequency, which every asset reads: written first, the
  // frequency's fan-out delayed the meter samples by its whole length.
  const PowerSystemOutput out = power_system_.Output(state_, state_.last_p_hpp_mw);

  std::array<double, kPlantCount + 1> sums{};  // [0] HPP, [1..3] plants
  for (const auto& [id, p] : asset_p_mw_) {
    sums[0] += p;
    sums[id / 1000u] += p;
  }
  const double dt_s = p_.topology.grid_schedule.period.seconds();
  for (auto& m : meters_) {
    msg::MeterSample s;
    s.id(m.id);
    double p_mw = m.meter.Step(m.state, sums[m.id], dt_s);
    double f_hz = out.f_hz;
    bool frozen = false;
    for (const auto& fault : m.faults) {
      if (!fault.ActiveAt(t)) continue;
      frozen = frozen || fault.kind() == FaultKind::kMeterFreeze;
      if (const auto* bias = fault.As<MeterBiasFault>()) {
        p_mw += bias->p_bias_mw;
        f_hz += bias->f_bias_hz;
      }
    }
    if (frozen && m.published) {
      p_mw = m.last_p_mw;
      f_hz = m.last_f_hz;
    }
    m.last_p_mw = p_mw;
    m.last_f_hz = f_hz;
    m.published = true;
    s.p_mw(p_mw);
    s.f_hz(f_hz);
    m.out.Write(s, t);
  }
  msg::OperatorCommand cmd;
  cmd.id(kHppId);
  cmd.agc_on(agc_on_);
  cmd.p_frr_set_mw(p_frr_set_mw_);
  operator_out_.Write(cmd, t);
  msg::GridFrequency f;
  f.id(kHppId);
  f.f_hz(out.f_hz);
  frequency_out_.Write(f, t);

  // 3. Physics over [t, t + period).
  power_system_.Step(state_, PowerSystemInput{sums[0]}, p_.topology.grid_schedule.period);
}

}  // namespace hpp
