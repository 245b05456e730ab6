#include "bus/bus_stats.h"

#include <stdexcept>

namespace hpp {
namespace {

template <class V>
V Get(const nlohmann::json& j, const char* key, const char* what) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::invalid_argument(std::string(what) + ": missing '" + key + "'");
  }
  try {
    return j.at(key).get<V>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string(what) + ": bad '" + key + "': " + e.what());
  }
}

}  // namespace

void BusStats::Merge(const BusStats& other) {
  for (const auto& [topic, t] : other.topics) {
    TopicStats& mine = topics[topic];
    mine.arrived += t.arrived;
    mine.rejected += t.rejected;
    mine.dropped += t.dropped;
    mine.deadline_missed += t.deadline_missed;
    mine.filtered_out += t.filtered_out;
    mine.missed += t.missed;
  }
  for (const auto& [cls, l] : other.links) {
    LinkClassStats& mine = links[cls];
    mine.latency.Merge(l.latency);
    mine.injected_delay.Merge(l.injected_delay);
    mine.transport.Merge(l.transport);
  }
}

std::string TopicKind(const std::string& topic) {
  const auto first = topic.find('/');
  if (first == std::string::npos) return topic;
  const auto second = topic.find('/', first + 1);
  return second == std::string::npos ? topic : topic.substr(0, second);
}

BusStats CollectBusStats(const std::vector<const ReaderBase*>& readers) {
  BusStats s;
  for (const ReaderBase* r : readers) {
    if (r->link_class() == "recorder") continue;
    TopicStats& t = s.topics[TopicKind(r->topic())];
    t.filtered_out += r->filtered_out_count();
    t.missed += r->missed_count();
    t.arrived += r->arrived_count();
    t.rejected += r->rejected_count();
    t.dropped += r->dropped_count();
    t.deadline_missed += r->deadline_missed_count();
    LinkClassStats& l = s.links[r->link_class()];
    l.latency.Merge(r->latency_histogram());
    l.injected_delay.Merge(r->injected_delay_histogram());
    l.transport.Merge(r->transport_histogram());
  }
  return s;
}

nlohmann::json ToJson(const LatencyHistogram& h) {
  return {{"lo_ns", LatencyHistogram::kLowNs},
          {"hi_ns", LatencyHistogram::kHighNs},
          {"bins_per_decade", LatencyHistogram::kBinsPerDecade},
          {"count", h.count()},
          {"sum_ns", h.sum_ns()},
          {"min_ns", h.min_ns()},
          {"max_ns", h.max_ns()},
          {"bins", h.bins()}};
}

LatencyHistogram LatencyHistogramFromJson(const nlohmann::json& j) {
  constexpr const char* what = "latency histogram";
  if (Get<std::int64_t>(j, "lo_ns", what) != LatencyHistogram::kLowNs ||
      Get<std::int64_t>(j, "hi_ns", what) != LatencyHistogram::kHighNs ||
      Get<int>(j, "bins_per_decade", what) != LatencyHistogram::kBinsPerDecade) {
    throw std::invalid_argument("latency histogram: bin layout (lo_ns, hi_ns, bins_per_decade) differs from this build's");
  }
  const auto bins = Get<std::vector<std::uint64_t>>(j, "bins", what);
  if (bins.size() != static_cast<std::size_t>(LatencyHistogram::kBinCount)) {
    throw std::invalid_argument("latency histogram: bins must have " + std::to_string(LatencyHistogram::kBinCount) +
                                " entries, got " + std::to_string(bins.size()));
  }
  std::array<std::uint64_t, LatencyHistogram::kBinCount> a{};
  std::copy(bins.begin(), bins.end(), a.begin());
  LatencyHistogram h;
  if (!LatencyHistogram::FromParts(a, Get<std::uint64_t>(j, "count", what), Get<std::int64_t>(j, "sum_ns", what),
                                   Get<std::int64_t>(j, "min_ns", what), Get<std::int64_t>(j, "max_ns", what), &h)) {
    throw std::invalid_argument("latency histogram: count differs from the sum of the bins, or min_ns > max_ns");
  }
  return h;
}

nlohmann::json ToJson(const BusStats& s) {
  nlohmann::json topics = nlohmann::json::object();
  for (const auto& [name, t] : s.topics) {
    topics[name] = {{"arrived", t.arrived}, {"rejected", t.rejected}, {"dropped", t.dropped},
                    {"deadline_missed", t.deadline_missed}, {"filtered_out", t.filtered_out}, {"missed", t.missed}};
  }
  nlohmann::json links = nlohmann::json::object();
  for (const auto& [name, l] : s.links) {
    links[name] = {{"latency", ToJson(l.latency)},
                   {"injected_delay", ToJson(l.injected_delay)},
                   {"transport", ToJson(l.transport)}};
  }
  return {{"topics", topics}, {"links", links}};
}

BusStats BusStatsFromJson(const nlohmann::json& j) {
  BusStats s;
  const auto topics = Get<nlohmann::json>(j, "topics", "bus stats");
  for (const auto& [name, t] : topics.items()) {
    const std::string what = "bus stats topic '" + name + "'";
    s.topics[name] = {Get<std::uint64_t>(t, "arrived", what.c_str()), Get<std::uint64_t>(t, "rejected", what.c_str()),
                      Get<std::uint64_t>(t, "dropped", what.c_str()),
                      Get<std::uint64_t>(t, "deadline_missed", what.c_str()),
                      Get<std::uint64_t>(t, "filtered_out", what.c_str()),
                      Get<std::uint64_t>(t, "missed", what.c_str())};
  }
  const auto links = Get<nlohmann::json>(j, "links", "bus stats");
  for (const auto& [name, l] : links.items()) {
    const std::string what = "bus stats link '" + name + "'";
    s.links[name] = {LatencyHistogramFromJson(Get<nlohmann::json>(l, "latency", what.c_str())),
                     LatencyHistogramFromJson(Get<nlohmann::json>(l, "injected_delay", what.c_str())),
                     LatencyHistogramFromJson(Get<nlohmann::json>(l, "transport", what.c_str()))};
  }
  return s;
}

nlohmann::json ToJson(const NodeRunStats& s) {
  return {{"node", s.node},
          {"id", s.id},
          {"mode", s.mode},
          {"ticks", s.ticks},
          {"overruns", s.overruns},
          {"max_start_late_ns", s.max_start_late_ns},
          {"blocking_waits", s.blocking_waits},
          {"stopped_by_signal", s.stopped_by_signal},
          {"discovery_restarts", s.discovery_restarts},
          {"kind", s.kind},
          {"cpu_s", s.cpu_s},
          {"max_rss_mb", s.max_rss_mb},
          {"bus", ToJson(s.bus)}};
}

NodeRunStats NodeRunStatsFromJson(const nlohmann::json& j) {
  constexpr const char* what = "node stats";
  NodeRunStats s;
  s.node = Get<std::string>(j, "node", what);
  s.id = Get<std::uint32_t>(j, "id", what);
  s.mode = Get<std::string>(j, "mode", what);
  s.ticks = Get<std::int64_t>(j, "ticks", what);
  s.overruns = Get<std::int64_t>(j, "overruns", what);
  s.max_start_late_ns = Get<std::int64_t>(j, "max_start_late_ns", what);
  s.blocking_waits = Get<std::uint64_t>(j, "blocking_waits", what);
  s.stopped_by_signal = Get<int>(j, "stopped_by_signal", what);
  s.discovery_restarts = Get<int>(j, "discovery_restarts", what);
  s.kind = Get<std::string>(j, "kind", what);
  s.cpu_s = Get<double>(j, "cpu_s", what);
  s.max_rss_mb = Get<double>(j, "max_rss_mb", what);
  s.bus = BusStatsFromJson(Get<nlohmann::json>(j, "bus", what));
  return s;
}

}  // namespace hpp
