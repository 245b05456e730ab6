#include "launch/node_stats.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

namespace hpp {
namespace {

double Ms(double ns) { return ns * 1e-6; }

}  // namespace

nlohmann::json LatencyTable(const std::map<std::string, LinkClassStats>& links) {
  nlohmann::json latency = nlohmann::json::object();
  for (const auto& [cls, l] : links) {
    latency[cls] = {{"count", l.latency.count()},
                    {"p50", Ms(l.latency.QuantileNs(0.50))},
                    {"p99", Ms(l.latency.QuantileNs(0.99))},
                    {"max", Ms(static_cast<double>(l.latency.max_ns()))},
                    {"mean", Ms(l.latency.MeanNs())},
                    {"injected_mean", Ms(l.injected_delay.MeanNs())},
                    {"injected_max", Ms(static_cast<double>(l.injected_delay.max_ns()))},
                    {"transport_p50", Ms(l.transport.QuantileNs(0.50))},
                    {"transport_p99", Ms(l.transport.QuantileNs(0.99))},
                    {"transport_max", Ms(static_cast<double>(l.transport.max_ns()))}};
  }
  return latency;
}

nlohmann::json SummarizeNodeStats(const std::vector<NodeRunStats>& nodes, const std::vector<std::string>& missing,
                                  std::int64_t grid_ticks) {
  BusStats all;
  nlohmann::json cpu = nlohmann::json::object();
  nlohmann::json rss = nlohmann::json::object();
  double rss_sum = 0.0;
  nlohmann::json overruns = nlohmann::json::object();
  nlohmann::json lateness = nlohmann::json::object();
  nlohmann::json waits = nlohmann::json::object();
  nlohmann::json stopped = nlohmann::json::object();
  nlohmann::json restarts = nlohmann::json::object();
  for (const NodeRunStats& n : nodes) {
    if (n.stopped_by_signal != 0) stopped[n.node] = n.stopped_by_signal;
    if (n.discovery_restarts != 0) restarts[n.node] = n.discovery_restarts;
    all.Merge(n.bus);
    overruns[n.node] = n.overruns;
    lateness[n.node] = Ms(static_cast<double>(n.max_start_late_ns));
    waits[n.node] = n.blocking_waits;
    if (grid_ticks < 0 && n.node == "grid") grid_ticks = n.ticks;
    if (!n.kind.empty()) {
      cpu[n.kind] = cpu.value(n.kind, 0.0) + n.cpu_s;
      rss[n.kind] = std::max(rss.value(n.kind, 0.0), n.max_rss_mb);
      rss_sum += n.max_rss_mb;
    }
  }
  const nlohmann::json latency = LatencyTable(all.links);
  nlohmann::json rejected = nlohmann::json::object();
  nlohmann::json dropped = nlohmann::json::object();
  nlohmann::json deadline = nlohmann::json::object();
  nlohmann::json missed = nlohmann::json::object();
  std::uint64_t total_rejected = 0, total_missed = 0;
  for (const auto& [topic, t] : all.topics) {
    rejected[topic] = t.rejected;
    dropped[topic] = t.dropped;
    deadline[topic] = t.deadline_missed;
    total_rejected += t.rejected;
    missed[topic] = t.missed;
    total_missed += t.missed;
  }
  missed["total"] = total_missed;
  rejected["total"] = total_rejected;
  // Deliveries: samples the transport handed to node readers (a sample read by k processes
  // counts k times), and those a key filter then threw away (SPEC R-S2).
  std::uint64_t delivered = 0, filtered = 0;
  nlohmann::json by_topic = nlohmann::json::object();
  for (const auto& [topic, t] : all.topics) {
    delivered += t.arrived + t.filtered_out;
    filtered += t.filtered_out;
    by_topic[topic] = t.arrived + t.filtered_out;
  }
  nlohmann::json deliveries = {{"total", delivered}, {"filtered_out", filtered}, {"by_topic", by_topic},
                               {"grid_ticks", grid_ticks}};
  deliveries["per_grid_tick"] = grid_ticks > 0 ? nlohmann::json(static_cast<double>(delivered) / static_cast<double>(grid_ticks))
                                               : nlohmann::json(nullptr);
  return {{"deliveries", deliveries},
          {"cpu_s_by_kind", cpu},
          {"max_rss_mb_by_kind", rss},
          {"max_rss_mb_sum", rss_sum},
          {"latency_ms", latency},
          {"rejected_samples", rejected},
          {"dropped_samples", dropped},
          {"deadline_missed", deadline},
          {"missed_in_transport", missed},
          {"overruns", overruns},
          {"worst_start_lateness_ms", lateness},
          {"lockstep_blocking_waits", waits},
          {"nodes_stopped_by_signal", stopped},
          {"discovery_restarts", restarts},
          {"stats_missing", missing}};
}

nlohmann::json MergeNodeStatsFiles(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<NodeRunStats> nodes;
  std::vector<std::string> missing;
  for (const auto& [name, path] : files) {
    std::ifstream in(path);
    if (!in) {
      spdlog::warn("statistics of node '{}' missing: no file {}", name, path);
      missing.push_back(name);
      continue;
    }
    try {
      nodes.push_back(NodeRunStatsFromJson(nlohmann::json::parse(in)));
    } catch (const std::exception& e) {
      spdlog::warn("statistics of node '{}' unreadable ({}): {}", name, path, e.what());
      missing.push_back(name);
    }
  }
  return SummarizeNodeStats(nodes, missing, -1);
}

void AddToSummary(nlohmann::json& summary, const nlohmann::json& block) {
  for (const auto& [key, value] : block.items()) summary[key] = value;
}

}  // namespace hpp
