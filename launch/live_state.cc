#include "launch/live_state.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <typeindex>

#include <fmt/format.h>

#include "host/record_shard.h"
#include "idl/hpp_msgs.h"

namespace hpp {
namespace {

constexpr const char* kPlantNames[3] = {"wpp", "spp", "ess"};
constexpr std::size_t kPerPlant = 4;  // ref, p, est, truth
enum : std::size_t { kF = 0, kHppP, kHppRef, kHppEst, kHppTruth, kPlant0 };
std::size_t PlantSeries(int plant, std::size_t what) { return kPlant0 + kPerPlant * static_cast<std::size_t>(plant) + what; }
enum : std::size_t { kRef = 0, kPoc, kEst, kTruth };

// A ground-truth step is emitted without its missing assets this long after its stamp (dead ones).
constexpr std::int64_t kTruthWaitNs = 2'000'000'000;
// The asset history of a replay keeps at most about this many rows per asset.
constexpr double kHistoryRows = 3000.0;

// Values on the page: 6 significant decimals are plenty and keep the stream small.
double Round(double v, double scale) { return std::isfinite(v) ? std::round(v * scale) / scale : 0.0; }

std::string EventText(const EventSpec& e) {
  switch (e.kind) {
    case EventKind::kLoadStep: return fmt::format("load step {:+.3g} pu", e.value);
    case EventKind::kAgcOn: return "AGC on";
    case EventKind::kAgcOff: return "AGC off";
    case EventKind::kFrrSet: return fmt::format("FRR set {:.3g} MW", e.value);
    case EventKind::kUnitTrip: return fmt::format("unit trip {:.3g}", e.value);
  }
  return "event";
}

}  // namespace

const std::vector<std::string>& LiveState::SeriesNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"f", "hpp_p", "hpp_ref", "hpp_est", "hpp_truth"};
    for (const char* p : kPlantNames) {
      for (const char* what : {"_ref", "_p", "_est", "_truth"}) n.push_back(std::string(p) + what);
    }
    return n;
  }();
  return names;
}

LiveState::LiveState(const Scenario& sc, double display_dt_s)
    : sc_(sc),
      dt_ns_(SimTime::FromSeconds(display_dt_s).ns()),
      plant_asset_count_(3, 0),
      last_step_(static_cast<std::size_t>(kTags) * kIdSlots, INT64_MIN),
      asset_slot_(kIdSlots, -1) {
  history_dt_ns_ = std::max(dt_ns_, SimTime::FromSeconds(sc.timing.duration.seconds() / kHistoryRows).ns());
  series_.resize(SeriesNames().size());
  for (const AssetInfo& a : sc.Assets()) {
    AssetLive l;
    l.id = a.id;
    l.plant = static_cast<int>(a.plant);
    l.battery = a.kind == AssetKind::kEs;
    if (a.id < kIdSlots) asset_slot_[a.id] = static_cast<std::int32_t>(assets_.size());
    assets_.push_back(l);
    ++plant_asset_count_[static_cast<std::size_t>(a.plant)];
  }
  last_stamp_ns_ = std::make_unique<std::atomic<std::int64_t>[]>(assets_.size());
  for (std::size_t i = 0; i < assets_.size(); ++i) last_stamp_ns_[i] = -1;
}

void LiveState::Reset() {
  std::lock_guard lock(mutex_);
  ++generation_;
  for (auto& s : series_) s = Series{};
  std::fill(last_step_.begin(), last_step_.end(), INT64_MIN);
  for (std::size_t i = 0; i < assets_.size(); ++i) {
    AssetLive& a = assets_[i];
    a = AssetLive{a.id, a.plant, a.battery, {}, 0, false, {}, -1};
    last_stamp_ns_[i] = -1;
  }
  truth_.clear();
  sim_now_ns_ = 0;
  clock_ns_ = 0;
  samples_ = 0;
}

void LiveState::SetSummary(nlohmann::json summary) {
  std::lock_guard lock(mutex_);
  summary_ = std::move(summary);
}

void LiveState::AddMarker(double t_s, const std::string& text) {
  std::lock_guard lock(mutex_);
  markers_.push_back({{"t", t_s}, {"text", text}});
}

void LiveState::SetWallSeconds(double wall_s) {
  std::lock_guard lock(mutex_);
  wall_s_ = wall_s;
}

void LiveState::SetLinkLatency(nlohmann::json table) {
  std::lock_guard lock(mutex_);
  if (table == links_) return;
  links_ = std::move(table);
  ++links_version_;
}

bool LiveState::NewStep(int tag, std::uint32_t id, std::int64_t ns) {
  if (id >= kIdSlots) return false;  // no id of the scheme: not shown
  std::int64_t& last = last_step_[static_cast<std::size_t>(tag) * kIdSlots + id];
  const std::int64_t step = ns / dt_ns_;
  if (step == last) return false;
  last = step;  // also a step back (a restarted node): follow it
  return true;
}

void LiveState::Add(std::size_t series, std::int64_t ns, double v) {
  Series& s = series_[series];
  const double t = static_cast<double>(ns) * 1e-9;
  if (!s.t.empty() && t <= s.t.back()) return;  // one point per time, in time order
  s.t.push_back(t);
  s.v.push_back(v);
}

void LiveState::Record(std::type_index type, const void* sample, std::int64_t /*wall_ns*/) {
  samples_.fetch_add(1, std::memory_order_relaxed);
  VisitRecordedType(type, [&]<class T>() {
    const T& m = *static_cast<const T*>(sample);
    const std::int64_t ns = m.stamp_ns();
    const std::uint32_t id = m.id();
    constexpr int tag = std::is_same_v<T, msg::GridFrequency>      ? 1
                        : std::is_same_v<T, msg::MeterSample>      ? 2
                        : std::is_same_v<T, msg::PlantDiagnostics> ? 3
                        : std::is_same_v<T, msg::AssetMeasurement> ? 4
                        : std::is_same_v<T, msg::AssetDiagnostics> ? 5
                                                                   : 0;
    if constexpr (tag == 0) {
      return;  // the other topics (references to assets and plants, operator commands) are not shown
    } else {
      const std::int32_t slot = id < kIdSlots ? asset_slot_[id] : -1;
      if constexpr (tag == 4) {
        if (slot < 0) return;
        std::atomic<std::int64_t>& last = last_stamp_ns_[static_cast<std::size_t>(slot)];
        if (ns > last.load(std::memory_order_relaxed)) last.store(ns, std::memory_order_relaxed);
      }
      if constexpr (tag == 1) {
        if (!frequency_key_) frequency_key_ = id;  // the grid sends one frequency (key 0 today)
        if (id != *frequency_key_) return;
        if (ns > clock_ns_.load(std::memory_order_relaxed)) clock_ns_.store(ns, std::memory_order_relaxed);
      }
      if (!NewStep(tag, id, ns)) return;
      std::lock_guard lock(mutex_);
      if constexpr (tag == 1) {
        sim_now_ns_ = std::max(sim_now_ns_, ns);
        Add(kF, ns, m.f_hz());
      } else if constexpr (tag == 2) {
        if (id == kHppId) Add(kHppP, ns, m.p_mw());
        else if (id >= 1 && id <= 3) Add(PlantSeries(static_cast<int>(id) - 1, kPoc), ns, m.p_mw());
      } else if constexpr (tag == 3) {
        if (id == kHppId) {
          Add(kHppRef, ns, m.p_ref_mw());
          Add(kHppEst, ns, m.frob_estimate_mw());
        } else if (id >= 1 && id <= 3) {
          Add(PlantSeries(static_cast<int>(id) - 1, kRef), ns, m.p_ref_mw());
          Add(PlantSeries(static_cast<int>(id) - 1, kEst), ns, m.frob_estimate_mw());
        }
      } else if constexpr (tag == 4) {
        AssetLive& a = assets_[static_cast<std::size_t>(slot)];
        a.latest = {ns, m.p_mw(), m.p_available_mw(), m.p_min_mw(), m.soc_pu(), m.p_setpoint_mw(),
                    static_cast<int>(m.status()), m.wall_send_ns()};
        const std::int64_t hb = ns / history_dt_ns_;
        if (hb != a.history_bucket) {
          while (!a.history.empty() && a.history.back().stamp_ns >= ns) a.history.pop_back();  // a replayed stretch
          a.history.push_back(a.latest);
          a.history_bucket = hb;
        }
      } else if constexpr (tag == 5) {
        if (slot < 0) return;
        AssetLive& a = assets_[static_cast<std::size_t>(slot)];
        a.p_d = m.p_d_mw();
        a.malfunction = m.malfunction();
        TruthStep& step = truth_[ns / dt_ns_];
        step.sum[a.plant] += m.p_d_mw();
        ++step.count[a.plant];
        FlushTruth(false);
      }
    }
  });
}

void LiveState::FlushPending() {
  std::lock_guard lock(mutex_);
  FlushTruth(true);
}

void LiveState::FlushTruth(bool all) {
  while (!truth_.empty()) {
    const auto& [step, sums] = *truth_.begin();
    bool complete = true;
    for (int p = 0; p < 3; ++p) complete = complete && sums.count[p] >= plant_asset_count_[static_cast<std::size_t>(p)];
    const std::int64_t ns = step * dt_ns_;
    if (!complete && !all && sim_now_ns_ - ns < kTruthWaitNs) break;
    double total = 0.0;
    for (int p = 0; p < 3; ++p) {
      if (plant_asset_count_[static_cast<std::size_t>(p)] == 0) continue;
      Add(PlantSeries(p, kTruth), ns, sums.sum[p]);
      total += sums.sum[p];
    }
    Add(kHppTruth, ns, total);
    truth_.erase(truth_.begin());
  }
}

nlohmann::json LiveState::Meta() const {
  nlohmann::json j;
  j["name"] = sc_.name;
  j["duration_s"] = sc_.timing.duration.seconds();
  j["mode"] = sc_.timing.mode == TimeModeSpec::kLockstep ? "lockstep" : "realtime";
  j["display_dt_s"] = static_cast<double>(dt_ns_) * 1e-9;
  const double fn = sc_.grid.power_system.f_nominal_hz;
  j["f_nominal_hz"] = fn;
  j["thresholds"] = {{"ffr_hz", fn - sc_.fc.ffr_deadband_hz},
                     {"fcr_deadband_hz", fn - sc_.fc.fcr_deadband_hz},
                     {"fcr_full_hz", sc_.fc.fcr_full_activation_hz}};
  j["hpp_rating_mw"] = sc_.hpp.rating_mw;
  j["series"] = SeriesNames();
  nlohmann::json plants = nlohmann::json::array();
  for (int p = 0; p < 3; ++p) {
    const auto pid = static_cast<PlantId>(p);
    if (!sc_.plant(pid).present()) continue;
    plants.push_back({{"id", p + 1}, {"key", kPlantNames[p]}, {"assets", plant_asset_count_[static_cast<std::size_t>(p)]},
                      {"rating_mw", sc_.PlantRatingMw(pid)}});
  }
  j["plants"] = plants;
  nlohmann::json assets = nlohmann::json::array();
  for (const AssetInfo& a : sc_.Assets()) {
    assets.push_back({{"id", a.id}, {"name", a.name}, {"plant", kPlantNames[static_cast<std::size_t>(a.plant)]},
                      {"kind", ToString(a.kind)}, {"rated_mw", a.rated_mw}});
  }
  j["assets"] = assets;
  nlohmann::json events = nlohmann::json::array();
  for (const EventSpec& e : sc_.events) events.push_back({{"t", e.at.seconds()}, {"text", EventText(e)}});
  for (const FaultSpec& f : sc_.faults) {
    std::string text = ToString(f.kind());
    const auto& ids = f.asset_ids();
    if (!ids.empty()) text += " (" + std::to_string(ids.size()) + " asset" + (ids.size() > 1 ? "s)" : ")");
    nlohmann::json e = {{"t", f.at.seconds()}, {"text", text}};
    if (f.until) e["until"] = f.until->seconds();
    events.push_back(e);
  }
  for (const ProcessFault& f : sc_.process_faults) {
    events.push_back({{"t", f.at.seconds()},
                      {"text", std::string(f.kind == ProcessFault::Kind::kKill ? "kill " : "restart ") + f.node_name}});
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const nlohmann::json& a, const nlohmann::json& b) { return a["t"].get<double>() < b["t"].get<double>(); });
  j["events"] = events;
  return j;
}

nlohmann::json LiveState::AssetRows(const std::vector<const AssetRow*>& rows, double now_s, bool live) const {
  // One array per asset (compact for 120 assets at several updates a second):
  // [id, p, p_avail, headroom_up, headroom_down, soc|null, status, age_ms|null, p_d, malfunction, setpoint]
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < assets_.size(); ++i) {
    const AssetLive& a = assets_[i];
    const AssetRow& r = *rows[i];
    if (r.stamp_ns < 0) {
      out.push_back({a.id, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, false, nullptr});
      continue;
    }
    const std::int64_t last = live ? last_stamp_ns_[i].load(std::memory_order_relaxed) : r.stamp_ns;
    const double age_ms = std::max(0.0, (now_s - static_cast<double>(last) * 1e-9) * 1e3);
    out.push_back({a.id, Round(r.p, 1e4), Round(r.p_avail, 1e4), Round(r.p_avail - r.p, 1e4),
                   Round(r.p - r.p_min, 1e4), a.battery ? nlohmann::json(Round(r.soc, 1e4)) : nlohmann::json(nullptr),
                   r.status, Round(age_ms, 1.0), live ? nlohmann::json(Round(a.p_d, 1e4)) : nlohmann::json(nullptr),
                   live && a.malfunction, Round(r.p_set, 1e4)});
  }
  return out;
}

nlohmann::json LiveState::Delta(Cursor& c) const {
  std::lock_guard lock(mutex_);
  nlohmann::json j;
  if (c.generation != generation_ || c.next.size() != series_.size()) {
    if (!c.next.empty()) j["reset"] = true;
    c = Cursor{};
    c.generation = generation_;
    c.next.assign(series_.size(), 0);
  }
  const double now_s = static_cast<double>(clock_ns_.load(std::memory_order_relaxed)) * 1e-9;
  j["t"] = now_s;
  j["wall_s"] = wall_s_;
  j["rtf"] = wall_s_ > 0 ? now_s / wall_s_ : 0.0;
  j["samples"] = samples_.load();
  nlohmann::json series = nlohmann::json::object();
  const auto& names = SeriesNames();
  for (std::size_t i = 0; i < series_.size(); ++i) {
    const Series& s = series_[i];
    if (c.next[i] >= s.t.size()) continue;
    nlohmann::json t = nlohmann::json::array(), v = nlohmann::json::array();
    for (std::size_t k = c.next[i]; k < s.t.size(); ++k) {
      t.push_back(Round(s.t[k], 1e3));
      v.push_back(Round(s.v[k], 1e5));
    }
    series[names[i]] = {std::move(t), std::move(v)};
    c.next[i] = s.t.size();
  }
  j["series"] = std::move(series);
  std::vector<const AssetRow*> rows;
  for (const AssetLive& a : assets_) rows.push_back(&a.latest);
  j["assets"] = AssetRows(rows, now_s, true);
  if (c.markers < markers_.size()) {
    j["markers"] = nlohmann::json(std::vector<nlohmann::json>(markers_.begin() + static_cast<std::ptrdiff_t>(c.markers), markers_.end()));
    c.markers = markers_.size();
  }
  if (summary_ && !c.summary_sent) {
    j["summary"] = *summary_;
    c.summary_sent = true;
  }
  if (links_version_ != c.links_version) {
    j["links"] = links_;
    c.links_version = links_version_;
  }
  return j;
}

nlohmann::json LiveState::AssetsAt(double t_s) const {
  std::lock_guard lock(mutex_);
  static const AssetRow kNone{};
  std::vector<const AssetRow*> rows;
  const auto at_ns = static_cast<std::int64_t>(std::llround(t_s * 1e9));
  for (const AssetLive& a : assets_) {
    const auto it = std::upper_bound(a.history.begin(), a.history.end(), at_ns,
                                     [](std::int64_t ns, const AssetRow& r) { return ns < r.stamp_ns; });
    rows.push_back(it == a.history.begin() ? &kNone : &*(it - 1));
  }
  nlohmann::json j;
  j["t"] = t_s;
  j["assets"] = AssetRows(rows, t_s, false);
  return j;
}

double LiveState::sim_time_s() const { return static_cast<double>(clock_ns_.load()) * 1e-9; }

std::uint64_t LiveState::samples_seen() const { return samples_.load(); }

}  // namespace hpp
