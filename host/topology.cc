#include "host/topology.h"

namespace hpp {

Topology::Topology(const Scenario& sc) {
  for (std::size_t p = 0; p < kPlantCount; ++p) {
    const auto id = static_cast<PlantId>(p);
    if (!sc.plant(id).present()) continue;
    plants.push_back(id);
    node_ids.push_back(PlantEntityId(id));
  }
  plant_count = static_cast<int>(plants.size());
  for (const auto& a : sc.Assets()) {
    node_ids.push_back(a.id);
    ++asset_count;
  }
  node_ids.push_back(kHppcNodeId);
  node_ids.push_back(kRecorderNodeId);
  grid_schedule = {sc.timing.asset_period, kZeroTime};
  asset_schedule = {sc.timing.asset_period, kZeroTime};
  plant_schedule = {sc.timing.plant_period, kZeroTime};
  hppc_schedule = {sc.timing.hppc_period, kZeroTime};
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
