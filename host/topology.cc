#include "host/topology.h"

#include <algorithm>

namespace hpp {

std::string AssetReferenceTopic(std::uint32_t asset_id) {
  return std::string(kTopicAssetReference) + "/" + std::to_string(asset_id);
}
std::string AssetMeasurementTopic(PlantId plant) { return std::string(kTopicAssetMeasurement) + "/" + PlantName(plant); }
std::string PlantReferenceTopic(PlantId plant) { return std::string(kTopicPlantReference) + "/" + PlantName(plant); }
std::string MeterSampleTopic(std::uint32_t meter_id) {
  return std::string(kTopicMeterSample) + "/" +
         (meter_id == kHppId ? std::string("hpp") : std::string(PlantName(static_cast<PlantId>(meter_id - 1))));
}

Topology::Topology(const Scenario& sc) : node_ids(LifecycleNodeIds(sc)), faults(sc) {
  for (std::size_t p = 0; p < kPlantCount; ++p) {
    const auto id = static_cast<PlantId>(p);
    if (sc.plant(id).present()) plants.push_back(id);
  }
  plant_count = static_cast<int>(plants.size());
  asset_count = static_cast<int>(sc.Assets().size());
  grid_schedule = {sc.timing.asset_period, kZeroTime};
  asset_schedule = {sc.timing.asset_period, kZeroTime};
  plant_schedule = {sc.timing.plant_period, kZeroTime};
  hppc_schedule = {sc.timing.hppc_period, kZeroTime};
  for (const ProcessOutage& o : faults.outages()) absent_[o.node_id].push_back({o.killed_at, o.back_at()});

  for (const auto& a : sc.Assets()) {
    asset_report_[a.id] = ReportSchedule(sc, "asset->plant", a.id, asset_schedule, plant_schedule);
  }
  meter_report_[kHppId] = ReportSchedule(sc, "meter->hppc", kHppId, grid_schedule, hppc_schedule);
  for (PlantId p : plants) {
    const std::uint32_t meter = PlantEntityId(p);
    meter_report_[meter] = ReportSchedule(sc, "meter->plant", meter, grid_schedule, plant_schedule);
  }
  operator_report_ = ReportSchedule(sc, "operator->hppc", kHppId, grid_schedule, hppc_schedule);
}

// The producer ticks a consumer can use as its newest input over `link` (NewestSeenTicks), when
// time.plant_inputs is "newest" and the link keeps one constant delay without loss or outages for
// the whole run for this key; otherwise every producer tick.
NodeSchedule Topology::ReportSchedule(const Scenario& sc, const std::string& link, std::uint32_t key,
                                      const NodeSchedule& producer, const NodeSchedule& consumer) {
  const auto model = sc.links.FixedModel(link, key);
  if (sc.timing.plant_inputs == TimingSpec::PlantInputs::kNewest && model &&
      model->delay_kind == DelayKind::kConstant && model->loss_probability == 0.0 && model->outages.empty()) {
    if (auto newest = NewestSeenTicks(producer, consumer, sc.timing.base_step, SimTime::FromNanoseconds(model->delay_ns))) {
      return *newest;
    }
  }
  return producer;
}

Topology::Reports Topology::GridReports(NodeSchedule report) const {
  const NodeSchedule own = ScheduleOf(kGridNodeId);
  report.absent = own.absent;
  return {report, own};
}

NodeSchedule Topology::AssetReportScheduleOf(std::uint32_t asset_id) const {
  NodeSchedule s = asset_report_.at(asset_id);
  s.absent = ScheduleOf(asset_id).absent;
  return s;
}


NodeSchedule Topology::ScheduleOf(std::uint32_t node_id) const {
  NodeSchedule s = asset_schedule;
  if (node_id == kHppcNodeId) {
    s = hppc_schedule;
  } else if (node_id == kGridNodeId) {
    s = grid_schedule;
  } else if (node_id >= 1 && node_id <= kPlantCount) {
    s = plant_schedule;
  }
  if (const auto it = absent_.find(node_id); it != absent_.end()) s.absent = it->second;
  return s;
}

BusConfig MakeBusConfig(const Scenario& sc) {
  BusConfig c;
  c.base_step = sc.timing.base_step;
  c.seed = sc.seed;
  c.mode = sc.timing.mode == TimeModeSpec::kLockstep ? TimeMode::kLockstep : TimeMode::kRealTime;
  c.speed_factor = sc.timing.speed;
  c.links = sc.links;
  return c;
}

}  // namespace hpp
