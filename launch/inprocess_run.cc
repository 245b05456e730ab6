#include "launch/inprocess_run.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "asset_node/asset_node.h"
#include "bus/in_process_bus.h"
#include "bus/lockstep_gate.h"
#include "bus/stop_signal.h"
#include "grid_node/grid_node.h"
#include "hppc_node/hppc_node.h"
#include "host/topology.h"
#include "launch/node_stats.h"
#include "launch/run_summary.h"
#include "plant_node/plant_node.h"

namespace hpp {
namespace {

// Hands every sample to the recorder and to a second sink (the live view).
class TeeSink final : public RecordSink {
 public:
  TeeSink(RecordSink& a, RecordSink& b) : a_(a), b_(b) {}
  void Record(std::type_index type, const void* sample, std::int64_t wall_ns) override {
    a_.Record(type, sample, wall_ns);
    b_.Record(type, sample, wall_ns);
  }

 private:
  RecordSink& a_;
  RecordSink& b_;
};

// The whole plant in one process: every node on one in-process bus, one scheduler ticking them in
// turn, the record kept by one Recorder.
class InProcessPlant {
 public:
  InProcessPlant(const Scenario& sc, RecordSink* tap)
      : sc_(sc), start_(InitialOperatingPoint(sc)), topo_(sc), bus_(MakeBusConfig(sc)), recorder_(sc, bus_),
        scheduler_(sc.timing.base_step) {
    bus_.SetRunEnd(sc.timing.duration);  // samples stamped at or after the end are rejected
    if (tap != nullptr) bus_.SetRecordSink(&tee_.emplace(recorder_, *tap));  // before the nodes make their writers
    nodes_.push_back(Make(kGridNodeId));
    nodes_.push_back(Make(kHppcNodeId));
    for (PlantId p : topo_.plants) nodes_.push_back(Make(PlantEntityId(p)));
    for (const auto& a : sc.Assets()) nodes_.push_back(Make(a.id));
    for (auto& n : nodes_) Add(*n, kZeroTime);
    for (auto& n : nodes_) live_[n->id()] = n.get();
  }

  // Ticks to the run end, or to a stop signal (the record is kept up to there), applying the
  // process faults at their times; then writes the record and the summary.
  InProcessRunResult Run(const std::string& out_dir, const std::function<void(double)>& progress) {
    InProcessRunResult result;
    const std::vector<ProcessAction>& actions = topo_.faults.actions();
    std::size_t next_action = 0;
    const SimTime chunk = SimTime::FromWholeSeconds(10);
    for (SimTime t = kZeroTime; t < sc_.timing.duration;) {
      SimTime next = std::min(t + chunk, sc_.timing.duration);
      if (next_action < actions.size()) next = std::min(next, actions[next_action].at);
      result.node_ticks += scheduler_.Run(next);
      if (StopRequested()) {  // Ctrl-C or SIGTERM: keep the record up to here
        result.stopped_by_signal = StopSignal();
        break;
      }
      while (next_action < actions.size() && actions[next_action].at <= next) Apply(actions[next_action++]);
      t = next;
      if (progress) progress(t.seconds());
    }
    for (auto& [id, n] : live_) n->Finish();
    result.manifest = recorder_.Write(out_dir);
    result.summary = SummarizeRecord(sc_, recorder_, result.manifest);
    AddBusStats(result);
    return result;
  }

 private:
  std::unique_ptr<EmulatorNode> Make(std::uint32_t id) {
    if (id == kGridNodeId) return std::make_unique<GridNode>(MakeGridNodeParams(sc_, start_), bus_);
    if (id == kHppcNodeId) return std::make_unique<HppcNode>(MakeHppcNodeParams(sc_, start_), bus_);
    if (id >= 1 && id <= kPlantCount) {
      return std::make_unique<PlantNode>(MakePlantNodeParams(sc_, start_, static_cast<PlantId>(id - 1)), bus_);
    }
    return std::make_unique<AssetNode>(MakeAssetNodeParams(sc_, start_, id), bus_);
  }

  // Gates check (without waiting: everything is delivered synchronously) that every node's
  // inputs follow the declared schedules; a violation is a logic error, not a silent default.
  void Add(EmulatorNode& n, SimTime from) {
    gates_.push_back(std::make_unique<LockstepGate>(bus_.signal(), std::chrono::milliseconds(0)));
    for (const ReaderBase* r : n.gated_inputs()) gates_.back()->Watch(*r);
    scheduler_.Add(n, gates_.back().get(), from);
  }

  // Process faults as the multi-process run has them (core/scenario/fault_schedule.h): a killed
  // node ticks no more from its kill time; at its restart time a new node object (fresh state,
  // fresh readers: it only ever sees samples written from then on) is built and ticks from its
  // rejoin tick.
  void Apply(const ProcessAction& a) {
    if (a.kind == ProcessAction::Kind::kKill) {
      scheduler_.Remove(*live_.at(a.node_id));
      live_.erase(a.node_id);
      return;
    }
    const ProcessOutage& o = topo_.faults.outage_of(a);
    bus_.SetFirstSeq(static_cast<std::uint64_t>(o.first_seq));
    auto reborn = Make(a.node_id);
    bus_.SetFirstSeq(0);
    reborn->PrepareRejoin(o.back_at());
    Add(*reborn, o.back_at());
    live_[a.node_id] = reborn.get();
    reborn_nodes_.push_back(std::move(reborn));
  }

  // One process, one bus: its statistics stand for every node (no real-time loop, no waits).
  void AddBusStats(InProcessRunResult& result) const {
    NodeRunStats stats;
    stats.node = "inprocess";
    stats.mode = "inprocess";
    stats.ticks = result.node_ticks;
    stats.bus = bus_.Stats();
    stats.stopped_by_signal = result.stopped_by_signal;
    const std::int64_t reached_ns = SimTime::FromSeconds(result.summary["sim_time_reached_s"].get<double>()).ns();
    const std::int64_t period_ns = topo_.grid_schedule.period.ns();
    const std::int64_t grid_ticks = (reached_ns + period_ns - 1) / period_ns;
    AddToSummary(result.summary, SummarizeNodeStats({stats}, {}, grid_ticks));
  }

  const Scenario& sc_;
  const OperatingPoint start_;
  const Topology topo_;
  InProcessBus bus_;
  Recorder recorder_;
  std::optional<TeeSink> tee_;
  std::vector<std::unique_ptr<EmulatorNode>> nodes_;
  std::vector<std::unique_ptr<LockstepGate>> gates_;
  InProcessScheduler scheduler_;
  std::map<std::uint32_t, EmulatorNode*> live_;
  std::vector<std::unique_ptr<EmulatorNode>> reborn_nodes_;  // killed objects stay too (their readers)
};

}  // namespace

InProcessRunResult RunInProcess(const Scenario& sc, const std::string& out_dir,
                                const std::function<void(double)>& progress, RecordSink* tap) {
  return InProcessPlant(sc, tap).Run(out_dir, progress);
}

}  // namespace hpp
