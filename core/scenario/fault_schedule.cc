#include "core/scenario/fault_schedule.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>

namespace hpp {
namespace {

std::string Seconds(SimTime t) { return fmt::format("{:.9g} s", t.seconds()); }

// First tick >= t on the grid k * period (k >= 0).
SimTime NextTickAtOrAfter(SimTime period, SimTime t) {
  if (t <= kZeroTime) return kZeroTime;
  return period * (t + period - SimTime::FromNanoseconds(1)).DivFloor(period);
}

}  // namespace

SimTime NodePeriodOf(const TimingSpec& timing, std::uint32_t node_id) {
  if (node_id == kHppcNodeId) return timing.hppc_period;
  if (node_id >= 1 && node_id <= kPlantCount) return timing.plant_period;
  return timing.asset_period;  // assets and the grid
}

std::vector<std::uint32_t> LifecycleNodeIds(const Scenario& sc) {
  std::vector<std::uint32_t> ids;
  for (std::size_t p = 0; p < kPlantCount; ++p) {
    const auto id = static_cast<PlantId>(p);
    if (sc.plant(id).present()) ids.push_back(PlantEntityId(id));
  }
  for (const auto& a : sc.Assets()) ids.push_back(a.id);
  ids.push_back(kHppcNodeId);
  return ids;
}

FaultScheduleError::FaultScheduleError(std::size_t fault_index, std::string field, const std::string& detail)
    : std::invalid_argument("process fault " + std::to_string(fault_index) + " (in time order), " + field + ": " +
                            detail),
      index_(fault_index),
      field_(std::move(field)),
      detail_(detail) {}

SimTime FaultSchedule::RejoinLag(const TimingSpec& t) {
  return std::max({t.asset_period, t.plant_period, t.hppc_period}) + t.base_step;
}

FaultSchedule::FaultSchedule(const Scenario& sc) : FaultSchedule(sc.timing, sc.process_faults, LifecycleNodeIds(sc)) {}

FaultSchedule::FaultSchedule(const TimingSpec& timing, std::vector<ProcessFault> faults,
                             const std::vector<std::uint32_t>& nodes)
    : duration_(timing.duration) {
  std::stable_sort(faults.begin(), faults.end(), [](const auto& a, const auto& b) { return a.at < b.at; });
  const SimTime lag = RejoinLag(timing);
  std::map<std::uint32_t, std::size_t> down;  // node -> its open outage
  std::map<std::uint32_t, SimTime> back;      // node -> rejoin tick of its latest restart
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const ProcessFault& f = faults[i];
    const bool kill = f.kind == ProcessFault::Kind::kKill;
    if (!nodes.empty() && std::find(nodes.begin(), nodes.end(), f.node_id) == nodes.end()) {
      throw FaultScheduleError(i, "node", "unknown node '" + f.node_name + "' (id " + std::to_string(f.node_id) +
                                              "): not a node of this run that can be killed or restarted");
    }
    if (f.at < kZeroTime || f.at >= timing.duration) {
      throw FaultScheduleError(i, "at_s", std::string(kill ? "kill" : "restart") + " of '" + f.node_name + "' at " +
                                              Seconds(f.at) + " lies outside the run [0, " + Seconds(timing.duration) +
                                              ")");
    }
    const auto open = down.find(f.node_id);
    if (kill) {
      if (open != down.end()) {
        throw FaultScheduleError(i, "node", "'" + f.node_name + "' is killed again at " + Seconds(f.at) +
                                                " (killed at " + Seconds(outages_[open->second].killed_at) +
                                                " with no restart in between)");
      }
      if (const auto b = back.find(f.node_id); b != back.end() && f.at < b->second) {
        throw FaultScheduleError(i, "at_s", "kill of '" + f.node_name + "' at " + Seconds(f.at) +
                                                " comes before its restarted process rejoins at " +
                                                Seconds(b->second) + " (its restart + the rejoin lag " + Seconds(lag) +
                                                ", at its next tick); kill it at or after the rejoin");
      }
      down[f.node_id] = outages_.size();
      actions_.push_back({f.at, ProcessAction::Kind::kKill, f.node_id, f.node_name, outages_.size()});
      outages_.push_back({f.node_id, f.node_name, f.at, std::nullopt, std::nullopt, 0, std::nullopt});
      continue;
    }
    if (open == down.end()) {
      throw FaultScheduleError(i, "node", "restart of '" + f.node_name + "' at " + Seconds(f.at) +
                                              " needs an earlier kill of it");
    }
    ProcessOutage& o = outages_[open->second];
    if (!(f.at > o.killed_at)) {
      throw FaultScheduleError(i, "at_s", "restart of '" + f.node_name + "' must come after its kill (" +
                                              Seconds(o.killed_at) + ")");
    }
    const SimTime period = NodePeriodOf(timing, f.node_id);
    o.restart_at = f.at;
    o.join_at = NextTickAtOrAfter(period, f.at + lag);
    if (*o.join_at >= timing.duration) {
      // The new process would never tick; over DDS it would wait for the inputs of its rejoin
      // tick, which nobody sends, until the launcher's end watchdog stops it.
      throw FaultScheduleError(i, "at_s", "restart of '" + f.node_name + "' at " + Seconds(f.at) +
                                              ": its process would rejoin at " + Seconds(*o.join_at) +
                                              " (its restart + the rejoin lag " + Seconds(lag) +
                                              ", at its next tick), at or after the run end " +
                                              Seconds(timing.duration) + "; restart it earlier or drop the restart");
    }
    o.first_seq = o.join_at->DivFloor(period);
    o.launch_at = f.at - timing.asset_period;
    back[f.node_id] = *o.join_at;
    actions_.push_back({f.at, ProcessAction::Kind::kRestart, f.node_id, f.node_name, open->second});
    restarts_.push_back(open->second);
    down.erase(open);
  }
}

std::vector<const ProcessOutage*> FaultSchedule::Restarts() const {
  std::vector<const ProcessOutage*> out;
  for (std::size_t i : restarts_) out.push_back(&outages_[i]);
  return out;
}

const ProcessOutage* FaultSchedule::RestartAt(std::uint32_t node_id, SimTime restart_at) const {
  for (std::size_t i : restarts_) {
    if (outages_[i].node_id == node_id && *outages_[i].restart_at == restart_at) return &outages_[i];
  }
  return nullptr;
}

std::vector<const ProcessOutage*> FaultSchedule::OutagesOf(std::uint32_t node_id) const {
  std::vector<const ProcessOutage*> out;
  for (const auto& o : outages_) {
    if (o.node_id == node_id) out.push_back(&o);
  }
  return out;
}

bool FaultSchedule::DeadAt(std::uint32_t node_id, SimTime t) const {
  return std::any_of(outages_.begin(), outages_.end(),
                     [&](const ProcessOutage& o) { return o.node_id == node_id && o.Covers(t); });
}

bool FaultSchedule::OthersDeadAt(std::uint32_t self, SimTime t) const {
  return std::any_of(outages_.begin(), outages_.end(),
                     [&](const ProcessOutage& o) { return o.node_id != self && o.Covers(t); });
}

bool FaultSchedule::KilledForGood(std::uint32_t node_id) const {
  return std::any_of(outages_.begin(), outages_.end(),
                     [&](const ProcessOutage& o) { return o.node_id == node_id && !o.restarted(); });
}

FaultSchedule::Life FaultSchedule::LifeOf(std::uint32_t node_id, const ProcessOutage* rejoin) const {
  Life life;
  life.from = rejoin != nullptr ? rejoin->back_at() : kZeroTime;
  life.until = duration_;
  for (const auto& o : outages_) {  // kill order: the first kill at or after `from` ends this life
    if (o.node_id == node_id && o.killed_at >= life.from) {
      life.ends_killed = o.killed_at < duration_;
      life.until = std::min(duration_, o.killed_at);
      break;
    }
  }
  for (std::size_t i : restarts_) {
    const ProcessOutage& o = outages_[i];
    if (o.node_id == node_id || *o.restart_at < life.from || *o.restart_at >= life.until) continue;
    life.barriers.push_back(&o);
  }
  return life;
}

}  // namespace hpp
