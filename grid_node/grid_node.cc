#include "grid_node/grid_node.h"

#include "core/physics/random.h"

namespace hpp {
namespace {

PowerSystemParams WithEvents(const Scenario& sc) {
  PowerSystemParams p = sc.grid.power_system;
  p.events = sc.GridEvents();
  return p;
}

PocMeterParams MeterParams(const Scenario& sc, double rating_mw) {
  PocMeterParams p = sc.grid.meter;
  p.rating_mw = rating_mw;
  return p;
}

}  // namespace

GridNode::GridNode(const Scenario& sc, const OperatingPoint& start, Bus& bus)
    : scenario_(sc),
      topology_(sc),
      power_system_(WithEvents(sc)),
      state_(power_system_.InitialState(start.p_hpp_mw)),
      frequency_out_(bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency,
                                                          Peers(topology_.readers_of_grid_frequency()))),
      operator_out_(bus.CreateWriter<msg::OperatorCommand>(kTopicOperatorCommand,
                                                           Peers(topology_.readers_of_operator()))) {
  assets_in_ = bus.CreateReader<msg::AssetMeasurement>(kTopicAssetOutput, "asset->grid", Peers(topology_.asset_count));
  for (const auto& a : start.assets) {
    assets_in_->ExpectProducer(a.info.id, topology_.ScheduleOf(a.info.id));
    asset_p_mw_[a.info.id] = a.p_setpoint_mw;
  }
  auto add_meter = [&](std::uint32_t id, double rating_mw) {
    PocMeter meter(MeterParams(sc, rating_mw));
    PocMeterState st = meter.InitialState(DeriveSeed(sc.seed, 0x6d657465720000ULL + id));
    meters_.push_back({id, meter, st, sc.FaultsOfMeter(id), 0.0, 0.0, false,
                       bus.CreateWriter<msg::MeterSample>(MeterSampleTopic(id), Peers(topology_.readers_of_meter()))});
  };
  add_meter(kHppId, sc.hpp.rating_mw);
  for (PlantId p : topology_.plants) add_meter(PlantEntityId(p), sc.PlantRatingMw(p));
}

void GridNode::Tick(SimTime t) {
  // 1. Asset powers visible now.
  for (const auto& item : assets_in_->Take(t)) asset_p_mw_[item.sample.id()] = item.sample.p_mw();

  // Operator events due by t (the AGC itself is a scheduled event of the power system).
  for (const auto& e : scenario_.events) {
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
  const double dt_s = topology_.grid_schedule.period.seconds();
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
  power_system_.Step(state_, PowerSystemInput{sums[0]}, topology_.grid_schedule.period);
}

}  // namespace hpp
