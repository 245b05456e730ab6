#pragma once
// Statistics of one bus (SPEC R-T3, §9, §10) and of one node's run, with a JSON form that merges
// across processes (launch/node_stats.h).
//
// BusStats, collected from the readers a bus created (Bus::Stats):
//   per topic:      arrived (samples that passed the key filter), rejected (input checks,
//                   bus/sample_validation.h), dropped (by the link model: loss, outage),
//                   deadline_missed (DDS requested deadline, real-time mode)
//   per link class: latency (one-way wall_recv - wall_send of every sample delivered by Take),
//                   transport (wall_arrival - wall_send: before the hold and the wait for the
//                   consumer's tick) and injected_delay (the delay the link model drew for it),
//                   as LatencyHistograms
// Counts are summed over the consuming readers of the bus (a sample read by two nodes of one
// process counts twice). Readers of link class "recorder" (passive observers: the recorder, the
// launcher's progress reader) are left out.
//
// NodeRunStats: what a node host knows at the end of its run (node name and id, time mode, ticks,
// real-time overruns and worst start lateness of its PeriodicLoop, lockstep blocking waits) and
// its bus's BusStats. JSON (ToJson / FromJson), histograms as bin arrays:
//   {"node": "...", "id": n, "mode": "lockstep"|"realtime", "ticks": n, "overruns": n,
//    "max_start_late_ns": n, "blocking_waits": n,
//    "bus": {"topics": {"<topic>": {"arrived", "rejected", "dropped", "deadline_missed"}},
//            "links": {"<class>": {"latency": H, "transport": H, "injected_delay": H}}}}
//   H = {"lo_ns", "hi_ns", "bins_per_decade", "count", "sum_ns", "min_ns", "max_ns", "bins": [...]}

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bus/latency_histogram.h"
#include "bus/reader.h"

namespace hpp {

struct TopicStats {
  std::uint64_t arrived = 0;
  std::uint64_t rejected = 0;
  std::uint64_t dropped = 0;
  std::uint64_t deadline_missed = 0;
  // Samples the transport handed to a reader that its key filter then dropped (SPEC R-S2: 0
  // when every process receives only what it uses). arrived + filtered_out = deliveries.
  std::uint64_t filtered_out = 0;
  // Real time: samples the transport never delivered (sequence gaps, ReaderBase::missed_count).
  std::uint64_t missed = 0;
  friend bool operator==(const TopicStats&, const TopicStats&) = default;
};

struct LinkClassStats {
  LatencyHistogram latency;
  LatencyHistogram injected_delay;
  LatencyHistogram transport;
  friend bool operator==(const LinkClassStats&, const LinkClassStats&) = default;
};

struct BusStats {
  std::map<std::string, TopicStats> topics;
  std::map<std::string, LinkClassStats> links;

  void Merge(const BusStats& other);
  friend bool operator==(const BusStats&, const BusStats&) = default;
};

// Sums the readers' counters and histograms (skipping link class "recorder"), per topic kind
// (TopicKind: "hpp/asset_reference/3001" counts as "hpp/asset_reference") and per link class.
// Call from the thread that owns the readers (the node thread), or after the run.
// The kind of a topic: its name up to the second '/' ("hpp/meter_sample/wpp" -> "hpp/meter_sample").
std::string TopicKind(const std::string& topic);

BusStats CollectBusStats(const std::vector<const ReaderBase*>& readers);

struct NodeRunStats {
  std::string node;
  std::uint32_t id = 0;
  std::string mode;  // "lockstep", "realtime" or "inprocess"
  std::int64_t ticks = 0;
  std::int64_t overruns = 0;
  std::int64_t max_start_late_ns = 0;
  std::uint64_t blocking_waits = 0;
  int stopped_by_signal = 0;  // the run was stopped by this signal (bus/stop_signal.h), 0: not
  int discovery_restarts = 0;  // Bus::discovery_restarts() before the run
  BusStats bus;
  // The process (getrusage at the end of the run; 0 in process): executable name, CPU seconds
  // (user + system) and peak resident set.
  std::string kind;
  double cpu_s = 0.0;
  double max_rss_mb = 0.0;
};

nlohmann::json ToJson(const LatencyHistogram& h);
nlohmann::json ToJson(const BusStats& s);
nlohmann::json ToJson(const NodeRunStats& s);
// Throw std::invalid_argument naming the bad field (wrong bin layout, inconsistent counts, a
// missing or mistyped key).
LatencyHistogram LatencyHistogramFromJson(const nlohmann::json& j);
BusStats BusStatsFromJson(const nlohmann::json& j);
NodeRunStats NodeRunStatsFromJson(const nlohmann::json& j);

}  // namespace hpp
