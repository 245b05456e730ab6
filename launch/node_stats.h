#pragma once
// Run statistics of every node merged into the run summary (SPEC R-T3, §9, §10).
//
// Each node host writes <out>/logs/<name>.stats.json (--stats-out, bus/bus_stats.h); the
// in-process runner has one NodeRunStats for the whole process. SummarizeNodeStats merges them
// (histograms bin by bin, so the merged percentiles are those of all samples of a link class):
//   latency_ms:        {<link class>: {count, p50, p99, max, mean, injected_mean, injected_max,
//                                      transport_p50, transport_p99, transport_max}}
//                      one-way wall_recv - wall_send of the samples delivered to nodes (incl. the
//                      injected hold and the wait for the consumer's next tick), the delay the
//                      link model drew for them, and the transport part wall_arrival - wall_send
//                      (ms; percentiles within LatencyHistogram::RelativeErrorBound, max and
//                      means exact)
//   rejected_samples:  {<topic>: n, ..., "total": n}   input checks (bus/sample_validation.h)
//   dropped_samples:   {<topic>: n}                    link model loss / outage
//   deadline_missed:   {<topic>: n}                    DDS requested deadline (real time)
//   missed_in_transport: {<topic>: n, "total": n}     real time: samples never delivered to a
//                                                      consumer (gaps in its sequence numbers)
//   overruns:          {<node>: n}                     real-time loop overruns
//   worst_start_lateness_ms: {<node>: x}               real-time loop, worst tick start lateness
//   lockstep_blocking_waits: {<node>: n}
//   discovery_restarts: {<node>: n}                    nodes that created their DDS participant
//                                                      anew before the run (a stuck security
//                                                      handshake, dds/dds_bus.h); absent: 0
//   stats_missing:     [<node>, ...]                   nodes whose file is missing or unreadable
//   deliveries:        {total, filtered_out, by_topic: {<topic kind>: n}, grid_ticks, per_grid_tick}
//                      samples the transport handed to node readers (one per receiving process),
//                      per grid (grid <-> asset exchange) tick; filtered_out: thrown away by a key
//                      filter after delivery (SPEC R-S2: should be 0)
//   cpu_s_by_kind:     {<executable>: CPU seconds user+system summed over its processes}
//   max_rss_mb_by_kind:{<executable>: largest peak RSS of one process}, max_rss_mb_sum: sum of peaks
// Counts of a topic are summed over its consuming readers (a sample read by two nodes counts
// twice); the recorder is not counted.

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "bus/bus_stats.h"

namespace hpp {

// The summary's latency_ms table: per link class the delivery latency (p50, p99, max, mean), the
// injected delay (mean, max) and the transport latency (p50, p99, max), all in ms. The live view
// shows the same table while a run goes on.
nlohmann::json LatencyTable(const std::map<std::string, LinkClassStats>& links);

// grid_ticks: ticks of the grid node (for deliveries.per_grid_tick); -1: the ticks of the node
// named "grid".
nlohmann::json SummarizeNodeStats(const std::vector<NodeRunStats>& nodes, const std::vector<std::string>& missing,
                                  std::int64_t grid_ticks = -1);

// Reads each (node name, file path); a missing or unreadable file (the reason is logged) puts
// its node under stats_missing. Returns SummarizeNodeStats of the rest.
nlohmann::json MergeNodeStatsFiles(const std::vector<std::pair<std::string, std::string>>& files);

// Copies every key of `block` into `summary` (the summary's own keys of the same name are
// replaced).
void AddToSummary(nlohmann::json& summary, const nlohmann::json& block);

}  // namespace hpp
