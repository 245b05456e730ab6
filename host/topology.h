#pragma once
// Who talks to whom in a run (SPEC §2): used by every node to declare the producers it expects
// (lockstep barrier) and the number of remote endpoints each of its endpoints must be matched
// with before the run starts. One place, so that nodes cannot disagree.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/node_schedule.h"
#include "core/scenario/fault_schedule.h"
#include "core/scenario/scenario.h"

namespace hpp {

struct Topology {
  explicit Topology(const Scenario& scenario);

  int asset_count = 0;
  int plant_count = 0;                 // plants with at least one asset
  std::vector<PlantId> plants;         // present plants
  std::vector<std::uint32_t> node_ids; // every node's lifecycle id (assets, plants, hppc; not grid)

  NodeSchedule grid_schedule;
  NodeSchedule asset_schedule;
  NodeSchedule plant_schedule;
  NodeSchedule hppc_schedule;

  // Process faults (scenario `kill` / `restart`, issue #7), the same for every node: when each
  // node is dead and when its restarted process rejoins (core/scenario/fault_schedule.h).
  FaultSchedule faults;
  // Schedule of the node `node_id` with its absence windows (what receivers expect from it).
  NodeSchedule ScheduleOf(std::uint32_t node_id) const;
  // Ticks at which asset `asset_id` sends its measurement to its plant (SPEC R-S2: a plant
  // receives its assets at its own period): the ticks whose samples the plant can see as newest
  // at its ticks (NewestSeenTicks, bus/node_schedule.h), when time.plant_inputs is "newest" and
  // the asset->plant link of the asset keeps one constant delay without loss or outages for the
  // whole run; otherwise (delay steps, jitter, loss: the newest visible sample is not known in
  // advance) every asset tick. The plant's barrier expects exactly these ticks.
  NodeSchedule AssetReportScheduleOf(std::uint32_t asset_id) const;
  struct Reports {
    NodeSchedule report;  // the report ticks, with the producer's absences (AssetReportScheduleOf)
    NodeSchedule own;     // ScheduleOf the producer (its ticks)
    // Whether the producer sends at its tick t: a report tick, or its last tick before an absence
    // (a plant then sees the last sample of a killed asset, as with every-tick sending).
    bool SendsAt(SimTime t) const { return report.IsTick(t) || (own.IsTick(t) && own.IsAbsent(t + own.period)); }
  };
  Reports AssetReportsOf(std::uint32_t asset_id) const { return {AssetReportScheduleOf(asset_id), ScheduleOf(asset_id)}; }
  // The same rule for what the grid sends: meter `meter_id`'s samples to their plant (link
  // meter->plant) or to the HPPC (the HPP meter, meter->hppc), and the operator command to the
  // HPPC (operator->hppc). The grid records every tick's sample either way (a record-only
  // writer); the reader's barrier expects the report ticks.
  Reports MeterReportsOf(std::uint32_t meter_id) const { return GridReports(meter_report_.at(meter_id)); }
  Reports OperatorReports() const { return GridReports(operator_report_); }

  // Remote readers per topic (routing below). The record does not travel over DDS (bus/record_sink.h):
  // diagnostics have no reader in a run (external tools may subscribe; nothing waits for them).
  int readers_of_grid_frequency() const { return asset_count; }
  int readers_of_meter() const { return 1; }                 // per meter topic: its plant or the HPPC
  int readers_of_operator() const { return 1; }              // hppc
  int readers_of_asset_measurement() const { return 1; }     // per plant topic: the plant
  int readers_of_asset_output() const { return 1; }          // grid
  int readers_of_asset_diagnostics() const { return 0; }
  int readers_of_asset_reference() const { return 1; }       // per asset topic: the asset
  int readers_of_plant_reference() const { return 1; }       // per plant topic: the plant
  int readers_of_plant_measurement() const { return 1; }     // hppc
  int readers_of_plant_diagnostics() const { return 0; }

 private:
  static NodeSchedule ReportSchedule(const Scenario& sc, const std::string& link, std::uint32_t key,
                                     const NodeSchedule& producer, const NodeSchedule& consumer);
  Reports GridReports(NodeSchedule report) const;

  std::map<std::uint32_t, std::vector<NodeSchedule::Window>> absent_;
  // Report schedules without absences (ScheduleOf of the producer adds them).
  std::map<std::uint32_t, NodeSchedule> asset_report_;
  std::map<std::uint32_t, NodeSchedule> meter_report_;  // by meter id (kHppId, plant entity ids)
  NodeSchedule operator_report_;
};

// Routing (SPEC R-S2: a process receives only what it uses). Data with one consumer per key goes
// on a topic per destination, so the transport never hands a process a sample it would drop:
//   hpp/asset_reference/<asset id>    plant -> that asset
//   hpp/asset_measurement/<plant>     the plant's assets -> that plant, at the plant's period
//                                     (AssetReportScheduleOf)
//   hpp/asset_output                  every asset -> the grid, every asset tick (the recorded copy)
//   hpp/plant_reference/<plant>       HPPC -> that plant
//   hpp/meter_sample/<hpp|plant>      grid -> the HPPC (hpp) or that plant
// Every sample keeps its key (asset or plant id), so link names, draws, sequence numbers and the
// record are those of one keyed topic per kind. Grid frequency (one sample for every asset),
// operator commands, plant measurements (HPPC only) and diagnostics keep a single topic each.
std::string AssetReferenceTopic(std::uint32_t asset_id);
std::string AssetMeasurementTopic(PlantId plant);
std::string PlantReferenceTopic(PlantId plant);
std::string MeterSampleTopic(std::uint32_t meter_id);

// Endpoint options: the default QoS profile of the mode, `min_matched` remote peers, and (readers)
// an optional key filter so a node receives only the keys it uses.
inline EndpointOptions Peers(int min_matched, std::vector<std::uint32_t> keys = {}) {
  EndpointOptions o;
  o.min_matched = min_matched;
  o.keys = std::move(keys);
  return o;
}

// A writer whose samples another writer of the node records already.
inline EndpointOptions NotRecorded(EndpointOptions o) {
  o.record = false;
  return o;
}

// A writer whose samples only go to the record (its readers get a decimated copy from another
// writer, NotRecorded, of the node).
inline EndpointOptions RecordOnly() {
  EndpointOptions o;
  o.send = false;
  return o;
}

// The endpoints of a reference topic (asset and plant references, SPEC R-D4): in real time
// reliable + transient-local, last sample per key (profile "hpp_setpoint"), so a restarted node
// gets the last setpoint at once instead of at its controller's next tick.
inline EndpointOptions Setpoints(EndpointOptions o) {
  o.realtime_qos_profile = "hpp_setpoint";
  return o;
}

// Diagnostics writers (ground truth, R-D3): best effort, last sample only, so that a reader that
// subscribes (an external tool) can never slow a producer; the run record has them anyway.
inline EndpointOptions Diagnostics(int min_matched) {
  EndpointOptions o;
  o.qos_profile = "hpp_diagnostics";
  o.min_matched = min_matched;
  return o;
}

// Bus configuration of a run (base step, seed, mode, links) from the scenario.
BusConfig MakeBusConfig(const Scenario& scenario);

}  // namespace hpp
