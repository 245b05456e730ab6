#include "core/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "core/physics/random.h"
#include "core/scenario/fault_schedule.h"

namespace hpp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Times in seconds are capped so that they fit the int64 ns SimTime (about 292 years) with a
// located error instead of SimTime's own unlocated throw.
constexpr double kMaxSeconds = 1e9;
Range TimeRange() { return Range::Closed(0.0, kMaxSeconds); }
Range PositiveTimeRange() { return {0.0, kMaxSeconds, true, false}; }

const std::vector<std::string> kStrategyNames = {"frob", "open_loop", "model_based", "none"};

Strategy ParseStrategy(const std::string& s) { return ParseCompensationStrategy(s); }

// A SimTime from seconds that must be a positive multiple of `step` (if given).
SimTime ReadPeriod(const ConfigNode& n, std::string_view key, SimTime fallback,
                   std::optional<SimTime> step) {
  const double s = n.Number(key, fallback.seconds(), PositiveTimeRange());
  const SimTime t = SimTime::FromSeconds(s);
  if (t.ns() <= 0) n.Fail(key, "must be at least 1 ns");
  if (step && !t.IsMultipleOf(*step)) {
    n.Fail(key, "must be a whole multiple of time.base_step_s (" + step->ToString() + "), got " +
                    t.ToString());
  }
  return t;
}

// Runs a params struct's own Validate() and turns its message into a located ConfigError.
template <class P>
void ValidateAt(const ConfigNode& n, const P& params) {
  try {
    params.Validate();
  } catch (const std::invalid_argument& e) {
    n.Fail("", e.what());
  }
}

// Either a number (constant) or a list of [t_s, value] pairs.
std::vector<std::pair<double, double>> ReadSeries(const ConfigNode& n, std::string_view key,
                                                  std::vector<std::pair<double, double>> fallback,
                                                  Range range) {
  const std::string series_key = std::string(key) + "_series";
  const bool has_const = n.Has(key);
  const bool has_series = n.Has(series_key);
  if (has_const && has_series) n.Fail(series_key, "give either " + std::string(key) + " or " + series_key + ", not both");
  if (has_const) return {{0.0, n.Number(key, range)}};
  if (!has_series) {
    n.Number(key, 0.0);  // records the key as known (for did-you-mean hints)
    return fallback;
  }
  const std::vector<double> flat = n.Numbers(series_key);
  if (flat.size() < 2 || flat.size() % 2 != 0) {
    n.Fail(series_key, "expected a flat list t0, v0, t1, v1, ... with at least one pair");
  }
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i < flat.size(); i += 2) {
    if (!out.empty() && !(flat[i] > out.back().first)) {
      n.Fail(series_key, "times must increase, got " + std::to_string(flat[i]) + " after " +
                             std::to_string(out.back().first));
    }
    if (!range.Contains(flat[i + 1])) {
      n.Fail(series_key, "value must be " + range.Describe() + ", got " + std::to_string(flat[i + 1]));
    }
    out.emplace_back(flat[i], flat[i + 1]);
  }
  return out;
}

Reserve ReadReserve(const ConfigNode& parent, std::string_view key, Reserve fallback) {
  const auto n = parent.OptionalChild(key);
  if (!n) return fallback;
  Reserve r;
  r.ffr_mw = n->Number("ffr_mw", fallback.ffr_mw, Range::NonNegative());
  r.fcr_mw = n->Number("fcr_mw", fallback.fcr_mw, Range::NonNegative());
  r.frr_mw = n->Number("frr_mw", fallback.frr_mw, Range::NonNegative());
  return r;
}

PiSpec ReadPi(const ConfigNode& parent, PiSpec fallback) {
  const auto n = parent.OptionalChild("pi");
  if (!n) return fallback;
  PiSpec p = fallback;
  if (n->Has("kp") != n->Has("ki")) n->Fail(n->Has("kp") ? "ki" : "kp", "give both kp and ki, or neither");
  if (n->Has("kp")) {
    p.kp = n->Number("kp", Range::NonNegative());
    p.ki = n->Number("ki", Range::NonNegative());
  } else {
    n->Number("kp", 0.0);
    n->Number("ki", 0.0);
  }
  p.crossover_hz = n->Number("crossover_hz", fallback.crossover_hz, Range::Positive());
  p.phase_margin_deg = n->Number("phase_margin_deg", fallback.phase_margin_deg, {0.0, 180.0, true, true});
  return p;
}

FrobSpec ReadFrob(const ConfigNode& parent, FrobSpec fallback, SimTime period) {
  const auto n = parent.OptionalChild("frob");
  FrobSpec f = fallback;
  if (n) {
    f.order = static_cast<int>(n->Integer("order", fallback.order, 1, 5));
    f.omega_c_rad_s = n->Number("omega_c_rad_s", fallback.omega_c_rad_s, Range::Positive());
    const std::string m = n->Choice("method", ToString(fallback.method), {"tustin", "zoh"});
    f.method = ParseDiscretizationMethod(m);
  }
  const double nyquist = std::numbers::pi / period.seconds();
  if (!(f.omega_c_rad_s < nyquist)) {
    (n ? *n : parent).Fail(n ? "omega_c_rad_s" : "frob",
                           "omega_c_rad_s must be below pi/T_s = " + std::to_string(nyquist) +
                               " rad/s at the controller period, got " + std::to_string(f.omega_c_rad_s));
  }
  return f;
}

PlantId ParsePlant(const ConfigNode& n, std::string_view key) {
  const std::string s = n.Choice(key, {"WPP", "SPP", "ESS"});
  return s == "WPP" ? PlantId::kWpp : s == "SPP" ? PlantId::kSpp : PlantId::kEss;
}

std::vector<PriorityEntry> ReadPriority(const ConfigNode& n, std::string_view key,
                                        std::vector<PriorityEntry> fallback) {
  if (!n.Has(key)) {
    n.Sequence(key);
    return fallback;
  }
  std::vector<PriorityEntry> out;
  for (const auto& e : n.Sequence(key)) {
    PriorityEntry p;
    p.plant = ParsePlant(e, "plant");
    p.cap_mw = e.Number("cap_mw", kInf, Range::NonNegative());
    out.push_back(p);
  }
  return out;
}

LinkModelParams ReadLinkModel(const ConfigNode& n) {
  LinkModelParams m;
  const int kinds = int(n.Has("delay_s")) + int(n.Has("uniform_delay_s")) + int(n.Has("trace"));
  if (kinds > 1) n.Fail("", "give only one of delay_s, uniform_delay_s, trace");
  if (n.Has("uniform_delay_s")) {
    const auto v = n.Numbers("uniform_delay_s", TimeRange());
    if (v.size() != 2 || !(v[0] <= v[1])) n.Fail("uniform_delay_s", "expected [T1, T2] with 0 <= T1 <= T2");
    m.delay_kind = DelayKind::kUniform;
    m.min_delay_ns = SimTime::FromSeconds(v[0]).ns();
    m.max_delay_ns = SimTime::FromSeconds(v[1]).ns();
  } else if (n.Has("trace")) {
    m.delay_kind = DelayKind::kTrace;
    try {
      m.trace = LoadDelayTrace(n.String("trace"));
    } catch (const std::invalid_argument& e) {
      n.Fail("trace", e.what());
    }
  } else {
    m.delay_ns = SimTime::FromSeconds(n.Number("delay_s", 0.0, TimeRange())).ns();
  }
  m.keep_order = n.Bool("keep_order", false);
  m.loss_probability = n.Number("loss", 0.0, Range::Closed(0.0, 1.0));
  for (const auto& w : n.Sequence("outages")) {
    OutageWindow o;
    o.start_ns = SimTime::FromSeconds(w.Number("from_s", TimeRange())).ns();
    o.end_ns = SimTime::FromSeconds(w.Number("to_s", TimeRange())).ns();
    if (!(o.end_ns > o.start_ns)) w.Fail("to_s", "must be after from_s");
    m.outages.push_back(o);
  }
  ValidateAt(n, m);
  return m;
}

void ReadAssetController(const ConfigNode& parent, AssetControllerParams& c) {
  const auto n = parent.OptionalChild("controller");
  if (!n) return;
  c.setpoint_lag_s = n->Number("setpoint_lag_s", c.setpoint_lag_s, Range::Positive());
  c.ramp_up_mw_per_s = n->Number("ramp_up_mw_per_s", c.ramp_up_mw_per_s, {0.0, kInf, true, false});
  c.ramp_down_mw_per_s = n->Number("ramp_down_mw_per_s", c.ramp_down_mw_per_s, {0.0, kInf, true, false});
  c.setpoint_timeout_s = n->Number("setpoint_timeout_s", c.setpoint_timeout_s);
  c.safe_setpoint_mw = n->Number("safe_setpoint_mw", c.safe_setpoint_mw);
}

void ReadWt(const ConfigNode& g, AssetGroupSpec& a) {
  if (const auto n = g.OptionalChild("wt")) {
    auto& w = a.wt;
    w.aerodynamics.rated_power_mw = n->Number("rated_mw", w.aerodynamics.rated_power_mw, Range::Positive());
    w.aerodynamics.rotor_radius_m = n->Number("rotor_radius_m", w.aerodynamics.rotor_radius_m, Range::Positive());
    const std::string model = n->Choice("available_power_model", "cp_curve", {"cp_curve", "generic_lag"});
    w.available_power_model = model == "cp_curve" ? AvailablePowerModel::kCpCurve : AvailablePowerModel::kGenericLag;
    auto& c = w.converter;  // the paper's uncertain parameters delta1..delta6
    c.t_cc_msc_s = n->Number("t_cc_msc_s", c.t_cc_msc_s, Range::Positive());
    c.kp_pc_msc = n->Number("kp_pc_msc", c.kp_pc_msc, Range::Positive());
    c.ki_pc_msc = n->Number("ki_pc_msc", c.ki_pc_msc, Range::Positive());
    c.t_cc_gsc_s = n->Number("t_cc_gsc_s", c.t_cc_gsc_s, Range::Positive());
    c.kp_vc_gsc = n->Number("kp_vc_gsc", c.kp_vc_gsc, Range::Positive());
    c.ki_vc_gsc = n->Number("ki_vc_gsc", c.ki_vc_gsc, Range::Positive());
    ValidateAt(*n, w);
  }
  a.rated_mw = a.wt.aerodynamics.rated_power_mw;
  a.wind_speed_m_s = ReadSeries(g, "wind_speed_m_s", a.wind_speed_m_s, Range::NonNegative());
}

void ReadPv(const ConfigNode& g, AssetGroupSpec& a) {
  if (const auto n = g.OptionalChild("pv")) {
    auto& p = a.pv;
    p.rated_mw = n->Number("rated_mw", p.rated_mw, Range::Positive());
    p.mppt_time_constant_s = n->Number("mppt_time_constant_s", p.mppt_time_constant_s, Range::Positive());
    p.current_time_constant_s = n->Number("current_time_constant_s", p.current_time_constant_s, Range::Positive());
    p.ramp_rate_mw_per_s = n->Number("ramp_rate_mw_per_s", p.ramp_rate_mw_per_s, {0.0, kInf, true, false});
    ValidateAt(*n, p);
  }
  a.rated_mw = a.pv.rated_mw;
  a.irradiance_w_m2 = ReadSeries(g, "irradiance_w_m2", a.irradiance_w_m2, Range::Closed(0.0, 1500.0));
  a.ambient_c = g.Number("ambient_c", a.ambient_c, Range::Closed(-50.0, 60.0));
}

void ReadEs(const ConfigNode& g, AssetGroupSpec& a) {
  if (const auto n = g.OptionalChild("es")) {
    auto& b = a.es;
    b.rated_power_mw = n->Number("rated_mw", b.rated_power_mw, Range::Positive());
    b.energy_mwh = n->Number("energy_mwh", b.energy_mwh, Range::Positive());
    b.initial_soc = n->Number("initial_soc", b.initial_soc, Range::Closed(0.0, 1.0));
    b.soc_min = n->Number("soc_min", b.soc_min, Range::Closed(0.0, 1.0));
    b.soc_max = n->Number("soc_max", b.soc_max, Range::Closed(0.0, 1.0));
    b.charge_efficiency = n->Number("charge_efficiency", b.charge_efficiency, {0.0, 1.0, true, false});
    b.discharge_efficiency = n->Number("discharge_efficiency", b.discharge_efficiency, {0.0, 1.0, true, false});
    ValidateAt(*n, b);
  }
  a.rated_mw = a.es.rated_power_mw;
  a.controller.p_min_mw = -a.es.rated_power_mw;
}

// ---- Faults -------------------------------------------------------------------------------

std::string SecondsText(SimTime t) {
  return fmt::format("{:.9g} s", t.seconds());
}

// Optional until_s of an event: must lie after at_s.
std::optional<SimTime> ReadUntil(const ConfigNode& e, SimTime at, bool required) {
  if (!required && !e.Has("until_s")) {
    e.Number("until_s", 0.0);  // known key (hints)
    return std::nullopt;
  }
  const SimTime until = SimTime::FromSeconds(e.Number("until_s", TimeRange()));
  if (!(until > at)) e.Fail("until_s", "must be after at_s (" + SecondsText(at) + "), got " + SecondsText(until));
  return until;
}

std::optional<PlantId> PlantFromKey(const std::string& k) {
  if (k == "wpp") return PlantId::kWpp;
  if (k == "spp") return PlantId::kSpp;
  if (k == "ess") return PlantId::kEss;
  return std::nullopt;
}

std::string AssetNamesOf(const std::vector<AssetInfo>& assets) {
  std::string out;
  for (const auto& a : assets) out += (out.empty() ? "" : ", ") + a.name;
  return out;
}

// Targets of an asset fault: `assets: [names]` or `plant: <p>` + `fraction:` (default 1).
// `kind_only` restricts the assets to one kind (wind_drop: WTs).
std::vector<std::uint32_t> ReadAssetTargets(const ConfigNode& e, const Scenario& sc, std::size_t event_index,
                                            const std::vector<std::string>& plant_choices,
                                            std::optional<AssetKind> kind_only) {
  const bool has_assets = e.Has("assets");
  const bool has_plant = e.Has("plant");
  if (has_assets == has_plant) {
    e.Fail(has_assets ? "plant" : "assets",
           has_assets ? "give either assets: [names] or plant: (+ fraction:), not both"
                      : "required: assets: [names] or plant: (+ fraction:)");
  }
  const std::vector<AssetInfo> all = sc.Assets();
  std::vector<std::uint32_t> ids;
  if (has_assets) {
    if (e.Has("fraction")) e.Fail("fraction", "fraction goes with plant:, not with assets:");
    e.Number("fraction", 0.0);
    const std::vector<std::string> names = e.Strings("assets");
    if (names.empty()) e.Fail("assets", "expected at least one asset name");
    for (const auto& name : names) {
      const auto it = std::find_if(all.begin(), all.end(), [&](const AssetInfo& a) { return a.name == name; });
      if (it == all.end()) e.Fail("assets", "unknown asset '" + name + "' (this scenario has " + AssetNamesOf(all) + ")");
      if (kind_only && it->kind != *kind_only) {
        e.Fail("assets", "asset '" + name + "' is not a " + ToString(*kind_only));
      }
      if (std::find(ids.begin(), ids.end(), it->id) != ids.end()) e.Fail("assets", "asset '" + name + "' is listed twice");
      ids.push_back(it->id);
    }
  } else {
    const std::string key = e.Choice("plant", plant_choices);
    const double fraction = e.Number("fraction", 1.0, Range::Closed(0.0, 1.0));
    std::vector<AssetInfo> candidates = all;
    if (const auto p = PlantFromKey(key)) {
      candidates = sc.AssetsOf(*p);
      if (candidates.empty()) e.Fail("plant", "plant '" + key + "' has no assets in this scenario");
    }
    // Deterministic choice from the seed: the assets with the smallest draws.
    const std::uint64_t stream = sc.seed ^ (0x66617574ULL * (static_cast<std::uint64_t>(event_index) + 1));
    std::vector<std::pair<std::uint64_t, std::uint32_t>> ranked;
    for (const auto& a : candidates) ranked.emplace_back(DeriveSeed(stream, a.id), a.id);
    std::sort(ranked.begin(), ranked.end());
    const auto count = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(candidates.size())));
    for (std::size_t i = 0; i < count; ++i) ids.push_back(ranked[i].second);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::uint32_t ReadMeter(const ConfigNode& e, const Scenario& sc) {
  const std::string key = e.Choice("meter", {"hpp", "wpp", "spp", "ess"});
  if (key == "hpp") return kHppId;
  const PlantId p = *PlantFromKey(key);
  if (!sc.plant(p).present()) e.Fail("meter", "plant '" + key + "' has no assets in this scenario (no meter)");
  return PlantEntityId(p);
}

// A link fault collected while reading events; written into the LinkTable after all events.
struct LinkFault {
  ConfigNode node;
  std::size_t event_index = 0;
  std::string kind;         // link_outage / link_loss / link_delay
  std::string link;         // "<class>" or "<class>:<key>"
  std::string cls;
  SimTime at;
  std::optional<SimTime> until;
  // What the fault changes.
  double loss = 0.0;
  std::optional<std::int64_t> delay_ns;
  std::optional<std::pair<std::int64_t, std::int64_t>> uniform_ns;
  std::optional<bool> keep_order;

  std::int64_t end_ns() const { return until ? until->ns() : std::numeric_limits<std::int64_t>::max(); }
  LinkModelParams Apply(LinkModelParams m) const {
    if (kind == "link_outage") {
      m.outages.push_back({at.ns(), until->ns()});
    } else if (kind == "link_loss") {
      m.loss_probability = loss;
    } else {
      if (delay_ns) {
        m.delay_kind = DelayKind::kConstant;
        m.delay_ns = *delay_ns;
      } else {
        m.delay_kind = DelayKind::kUniform;
        m.min_delay_ns = uniform_ns->first;
        m.max_delay_ns = uniform_ns->second;
      }
      m.trace.clear();
      if (keep_order) m.keep_order = *keep_order;
    }
    return m;
  }
};

LinkFault ReadLinkFault(const ConfigNode& e, const std::string& kind, SimTime at, std::size_t index) {
  LinkFault f{e, index, kind, e.String("link"), "", at, std::nullopt, 0.0, std::nullopt, std::nullopt, std::nullopt};
  f.cls = f.link.substr(0, f.link.find(':'));
  bool known = false;
  for (const char* c : kLinkClasses) known = known || f.cls == c;
  if (!known) e.Fail("link", "unknown link class '" + f.cls + "'");
  if (const auto colon = f.link.find(':'); colon != std::string::npos) {
    const std::string key = f.link.substr(colon + 1);
    if (key.empty() || key.find_first_not_of("0123456789") != std::string::npos) {
      e.Fail("link", "link key must be a non-negative integer (an asset or plant id), got '" + key + "'");
    }
  }
  f.until = ReadUntil(e, at, kind == "link_outage");
  if (kind == "link_loss") {
    f.loss = e.Number("loss", Range::Closed(0.0, 1.0));
  } else if (kind == "link_delay") {
    const bool constant = e.Has("delay_s");
    if (constant == e.Has("uniform_delay_s")) {
      e.Fail(constant ? "uniform_delay_s" : "delay_s", "give exactly one of delay_s or uniform_delay_s");
    }
    if (constant) {
      f.delay_ns = SimTime::FromSeconds(e.Number("delay_s", TimeRange())).ns();
    } else {
      e.Number("delay_s", 0.0);
      const auto v = e.Numbers("uniform_delay_s", TimeRange());
      if (v.size() != 2 || !(v[0] <= v[1])) e.Fail("uniform_delay_s", "expected [T1, T2] with 0 <= T1 <= T2");
      f.uniform_ns = std::make_pair(SimTime::FromSeconds(v[0]).ns(), SimTime::FromSeconds(v[1]).ns());
    }
    if (e.Has("keep_order")) f.keep_order = e.Bool("keep_order");
    e.Bool("keep_order", false);
  }
  return f;
}

// Writes the link faults into the table. Each link's model outside its faults is the one the
// `links:` section configured (single link first, then its class, then the default); during a
// fault it is that model with the fault's change. A class fault also reaches the single links
// of its class that have a schedule of their own (they would otherwise hide it).
void ApplyLinkFaults(const std::vector<LinkFault>& faults, const std::map<std::string, LinkModelParams>& configured,
                     LinkTable& table) {
  std::vector<std::string> targets;
  auto add_target = [&](const std::string& name) {
    if (std::find(targets.begin(), targets.end(), name) == targets.end()) targets.push_back(name);
  };
  for (const auto& f : faults) add_target(f.link);
  for (const auto& [name, model] : configured) {
    if (name.find(':') == std::string::npos) continue;
    for (const auto& f : faults) {
      if (f.link == f.cls && name.substr(0, name.find(':')) == f.cls) add_target(name);
    }
  }
  for (const auto& name : targets) {
    const bool single = name.find(':') != std::string::npos;
    const std::string cls = name.substr(0, name.find(':'));
    LinkModelParams base;
    if (auto it = configured.find(name); it != configured.end()) {
      base = it->second;
    } else if (auto c = configured.find(cls); single && c != configured.end()) {
      base = c->second;
    }
    std::vector<const LinkFault*> mine;
    for (const auto& f : faults) {
      if (f.link == name || (single && f.link == cls)) mine.push_back(&f);
    }
    std::sort(mine.begin(), mine.end(), [](const LinkFault* a, const LinkFault* b) { return a->at < b->at; });
    for (const LinkFault* f : mine) {
      try {
        table.Set(name, f->Apply(base), f->at);
        if (f->until) table.Set(name, base, *f->until);
      } catch (const std::invalid_argument& ex) {
        f->node.Fail("link", ex.what());
      }
    }
  }
}

bool Overlap(const LinkFault& a, const LinkFault& b) {
  const bool related = a.link == b.link || (a.link == a.cls && b.cls == a.cls) || (b.link == b.cls && a.cls == b.cls);
  return related && a.at.ns() < b.end_ns() && b.at.ns() < a.end_ns();
}

// Node of a kill/restart: the HPPC, a plant or an asset.
std::uint32_t ProcessNodeId(const ConfigNode& e, const Scenario& sc, const std::string& name) {
  if (name == "grid" || name == "recorder") {
    e.Fail("node", "'" + name + "' cannot be killed or restarted (" +
                       (name == "grid" ? std::string("the grid node is the physics and the lockstep time master")
                                       : std::string("the recorder must see the whole run")) +
                       "); give hppc, wpp, spp, ess or an asset name");
  }
  if (name == "hppc") return kHppcNodeId;
  if (const auto p = PlantFromKey(name)) {
    if (!sc.plant(*p).present()) e.Fail("node", "plant '" + name + "' has no assets in this scenario");
    return PlantEntityId(*p);
  }
  for (const auto& a : sc.Assets()) {
    if (a.name == name) return a.id;
  }
  e.Fail("node", "unknown node '" + name + "' (expected hppc, wpp, spp, ess or an asset name: " +
                     AssetNamesOf(sc.Assets()) + ")");
}

}  // namespace

AssetKind AssetKindOf(PlantId p) {
  switch (p) {
    case PlantId::kWpp: return AssetKind::kWt;
    case PlantId::kSpp: return AssetKind::kPv;
    case PlantId::kEss: return AssetKind::kEs;
  }
  return AssetKind::kEs;
}

const char* ToString(Architecture a) { return a == Architecture::kDistributed ? "distributed" : "centralized"; }

PlantId PlantOfAsset(std::uint32_t asset_id) {
  const std::uint32_t p = asset_id / 1000u;
  if (p < 1 || p > kPlantCount) throw std::invalid_argument("not an asset id: " + std::to_string(asset_id));
  return static_cast<PlantId>(p - 1);
}

std::vector<AssetInfo> Scenario::AssetsOf(PlantId p) const {
  std::vector<AssetInfo> out;
  const PlantSpec& ps = plant(p);
  for (int i = 1; i <= ps.assets.count; ++i) {
    AssetInfo a;
    a.id = AssetEntityId(p, i);
    a.plant = p;
    a.kind = AssetKindOf(p);
    a.index = i;
    a.name = fmt::format("{}{:02d}", ToString(a.kind), i);
    a.rated_mw = ps.assets.rated_mw;
    out.push_back(a);
  }
  return out;
}

std::vector<AssetInfo> Scenario::Assets() const {
  std::vector<AssetInfo> out;
  for (std::size_t p = 0; p < kPlantCount; ++p) {
    const auto part = AssetsOf(static_cast<PlantId>(p));
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

double Scenario::PlantRatingMw(PlantId p) const {
  return plant(p).assets.count * plant(p).assets.rated_mw;
}

std::vector<PowerSystemEvent> Scenario::GridEvents() const {
  std::vector<PowerSystemEvent> out;
  for (const auto& e : events) {
    switch (e.kind) {
      case EventKind::kLoadStep: out.push_back(PowerSystemEvent::LoadStep(e.at, e.value)); break;
      case EventKind::kAgcOn: out.push_back(PowerSystemEvent::AgcOn(e.at)); break;
      case EventKind::kAgcOff: out.push_back(PowerSystemEvent::AgcOff(e.at)); break;
      case EventKind::kUnitTrip: out.push_back(PowerSystemEvent::Trip(e.at, e.unit, e.value)); break;
      case EventKind::kFrrSet: break;  // goes to the HPPC as an operator command
    }
  }
  return out;
}

const char* ToString(FaultKind k) {
  switch (k) {
    case FaultKind::kFcMalfunction: return "fc_malfunction";
    case FaultKind::kAssetTrip: return "asset_trip";
    case FaultKind::kMeterFreeze: return "meter_freeze";
    case FaultKind::kMeterBias: return "meter_bias";
    case FaultKind::kWindDrop: return "wind_drop";
    case FaultKind::kIrradianceDrop: return "irradiance_drop";
  }
  return "?";
}

const std::vector<std::uint32_t>& FaultSpec::asset_ids() const {
  static const std::vector<std::uint32_t> kNone;
  return std::visit(
      [](const auto& f) -> const std::vector<std::uint32_t>& {
        if constexpr (requires { f.asset_ids; }) {
          return f.asset_ids;
        } else {
          return kNone;
        }
      },
      action);
}

std::optional<std::uint32_t> FaultSpec::meter_id() const {
  return std::visit(
      [](const auto& f) -> std::optional<std::uint32_t> {
        if constexpr (requires { f.meter_id; }) {
          return f.meter_id;
        } else {
          return std::nullopt;
        }
      },
      action);
}

bool FaultSpec::Concerns(std::uint32_t asset_id) const {
  const auto& ids = asset_ids();
  return std::binary_search(ids.begin(), ids.end(), asset_id);
}

std::vector<std::pair<double, double>> DropSeries(const std::vector<std::pair<double, double>>& series,
                                                  double at_s, double to, double ramp_s) {
  // A step is a ramp over a microsecond, ending at at_s (the value at at_s is already `to`).
  constexpr double kStepS = 1e-6;
  const WindSpeedSeries old(series);
  const double start_s = ramp_s > 0.0 ? at_s : at_s - kStepS;
  std::vector<std::pair<double, double>> out;
  for (const auto& pt : series) {
    if (pt.first < start_s) out.push_back(pt);
  }
  if (start_s > 0.0 || ramp_s > 0.0) out.emplace_back(std::max(start_s, 0.0), old.At(std::max(start_s, 0.0)));
  out.emplace_back(at_s + ramp_s, to);
  return out;
}

AssetGroupSpec Scenario::AssetSpecOf(std::uint32_t asset_id) const {
  AssetGroupSpec spec = plant(PlantOfAsset(asset_id)).assets;
  for (const auto& f : faults) {
    if (!f.Concerns(asset_id)) continue;
    if (const auto* w = f.As<WindDropFault>()) {
      spec.wind_speed_m_s = DropSeries(spec.wind_speed_m_s, f.at.seconds(), w->to_m_s, w->ramp_s);
    } else if (const auto* r = f.As<IrradianceDropFault>()) {
      spec.irradiance_w_m2 = DropSeries(spec.irradiance_w_m2, f.at.seconds(), r->to_w_m2, r->ramp_s);
    }
  }
  return spec;
}

std::vector<FaultSpec> Scenario::FaultsOfAsset(std::uint32_t asset_id) const {
  std::vector<FaultSpec> out;
  for (const auto& f : faults) {
    if ((f.As<FcMalfunctionFault>() || f.As<AssetTripFault>()) && f.Concerns(asset_id)) out.push_back(f);
  }
  return out;
}

std::vector<FaultSpec> Scenario::FaultsOfMeter(std::uint32_t meter_id) const {
  std::vector<FaultSpec> out;
  for (const auto& f : faults) {
    if (f.meter_id() == meter_id) out.push_back(f);
  }
  return out;
}

namespace {

// ---- Sections -----------------------------------------------------------------------------
// One reader per top-level section, called by ReadScenario in this order (later sections use
// what earlier ones set: periods, f_n, ratings, the composition).

void ReadTimeSection(const ConfigNode& root, Scenario& sc) {
  if (const auto t = root.OptionalChild("time")) {
    auto& tm = sc.timing;
    tm.mode = t->Choice("mode", "lockstep", {"lockstep", "realtime"}) == "lockstep" ? TimeModeSpec::kLockstep
                                                                                      : TimeModeSpec::kRealTime;
    tm.speed = t->Number("speed", 1.0, Range::Positive());
    tm.base_step = ReadPeriod(*t, "base_step_s", tm.base_step, std::nullopt);
    tm.asset_period = ReadPeriod(*t, "asset_period_s", tm.asset_period, tm.base_step);
    tm.plant_period = ReadPeriod(*t, "plant_period_s", tm.plant_period, tm.base_step);
    tm.hppc_period = ReadPeriod(*t, "hppc_period_s", tm.hppc_period, tm.base_step);
    tm.physics_substep = ReadPeriod(*t, "physics_substep_s", tm.physics_substep, std::nullopt);
    if (tm.physics_substep > SimTime::FromMilliseconds(1)) {
      t->Fail("physics_substep_s", "must be <= 0.001 s (SPEC R-T5), got " + tm.physics_substep.ToString());
    }
    if (!tm.asset_period.IsMultipleOf(tm.physics_substep)) {
      t->Fail("physics_substep_s", "must divide asset_period_s exactly");
    }
    tm.grace_s = t->Number("grace_s", tm.grace_s, Range::Positive());
    tm.plant_inputs = t->Choice("plant_inputs", "newest", {"newest", "every_tick"}) == "newest"
                          ? TimingSpec::PlantInputs::kNewest
                          : TimingSpec::PlantInputs::kEveryTick;
  }
  sc.timing.duration = ReadPeriod(root, "duration_s", sc.timing.duration, sc.timing.base_step);
}

// Supervision of unplanned deaths (the launcher).
void ReadSupervisionSection(const ConfigNode& root, Scenario& sc) {
  const auto v = root.OptionalChild("supervision");
  if (!v) return;
  auto& sv = sc.supervision;
  sv.restart = v->Choice("restart", "never", {"never", "on_crash"}) == "on_crash" ? SupervisionSpec::Restart::kOnCrash
                                                                                 : SupervisionSpec::Restart::kNever;
  sv.restart_delay_s = v->Number("restart_delay_s", sv.restart_delay_s, Range::Positive());
  sv.restart_backoff = v->Number("restart_backoff", sv.restart_backoff, Range::Closed(1.0, 100.0));
  sv.max_restarts = static_cast<int>(v->Integer("max_restarts", sv.max_restarts, 1, 100));
}

void ReadGridSection(const ConfigNode& root, Scenario& sc) {
  const auto g = root.OptionalChild("grid");
  if (!g) return;
  auto& ps = sc.grid.power_system;
  ps.base_mw = g->Number("base_mw", ps.base_mw, Range::Positive());
  ps.f_nominal_hz = g->Number("f_nominal_hz", ps.f_nominal_hz, Range::Positive());
  ps.inertia_h_s = g->Number("inertia_h_s", ps.inertia_h_s, Range::Positive());
  ps.damping_d_pu = g->Number("damping_d_pu", ps.damping_d_pu, Range::NonNegative());
  ps.steam_share = g->Number("steam_share", ps.steam_share, Range::Closed(0, 1));
  ps.steam_droop_r_pu = g->Number("steam_droop_r_pu", ps.steam_droop_r_pu, Range::Positive());
  ps.hydro_share = g->Number("hydro_share", ps.hydro_share, Range::Closed(0, 1));
  ps.hydro_droop_r_pu = g->Number("hydro_droop_r_pu", ps.hydro_droop_r_pu, Range::Positive());
  ps.agc_gain_ki = g->Number("agc_gain_ki", ps.agc_gain_ki, Range::NonNegative());
  ValidateAt(*g, ps);
  if (const auto m = g->OptionalChild("meter")) {
    sc.grid.meter.noise_sigma_fraction = m->Number("noise_sigma_fraction", sc.grid.meter.noise_sigma_fraction, Range::Closed(0, 0.1));
    sc.grid.meter.noise_bandwidth_hz = m->Number("noise_bandwidth_hz", sc.grid.meter.noise_bandwidth_hz, Range::Positive());
  }
  sc.grid.pll.pll_time_constant_s = g->Number("pll_time_constant_s", sc.grid.pll.pll_time_constant_s, Range::Positive());
}

// FC settings (needs the grid's f_n).
void ReadFcSection(const ConfigNode& root, Scenario& sc) {
  const auto f = root.OptionalChild("fc");
  if (!f) return;
  const double f_n = sc.grid.power_system.f_nominal_hz;
  auto& fc = sc.fc;
  fc.ffr_deadband_hz = f->Number("ffr_deadband_hz", fc.ffr_deadband_hz, Range::HalfOpen(0.0, f_n));
  fc.fcr_deadband_hz = f->Number("fcr_deadband_hz", fc.fcr_deadband_hz, Range::HalfOpen(0.0, f_n));
  fc.fcr_full_activation_hz = f->Number("fcr_full_activation_hz", fc.fcr_full_activation_hz, {0.0, f_n, true, true});
  if (!(fc.fcr_full_activation_hz < f_n - fc.fcr_deadband_hz)) {
    f->Fail("fcr_full_activation_hz", "must lie below f_n - fcr_deadband_hz = " + std::to_string(f_n - fc.fcr_deadband_hz));
  }
  fc.ffr_rise_s = f->Number("ffr_rise_s", fc.ffr_rise_s, Range::NonNegative());
  fc.ffr_duration_s = f->Number("ffr_duration_s", fc.ffr_duration_s, Range::NonNegative());
  fc.ffr_fall_s = f->Number("ffr_fall_s", fc.ffr_fall_s, Range::NonNegative());
  fc.ffr_rearm_s = f->Number("ffr_rearm_s", fc.ffr_rearm_s, Range::NonNegative());
}

void ReadHppSection(const ConfigNode& root, Scenario& sc) {
  const auto h = root.Child("hpp");
  auto& hpp = sc.hpp;
  hpp.rating_mw = h.Number("rating_mw", hpp.rating_mw, Range::Positive());
  hpp.p_ref_mw = h.Number("p_ref_mw", Range::Closed(-hpp.rating_mw, hpp.rating_mw));
  hpp.reserve_up = ReadReserve(h, "reserve_up", hpp.reserve_up);
  hpp.reserve_down = ReadReserve(h, "reserve_down", hpp.reserve_down);
  hpp.architecture = h.Choice("architecture", "distributed", {"distributed", "centralized"}) == "distributed"
                         ? Architecture::kDistributed
                         : Architecture::kCentralized;
  hpp.strategy = ParseStrategy(h.Choice("strategy", "frob", kStrategyNames));
  hpp.pi = ReadPi(h, hpp.pi);
  hpp.frob = ReadFrob(h, hpp.frob, sc.timing.hppc_period);
  hpp.frr_full_activation_s = h.Number("frr_full_activation_s", hpp.frr_full_activation_s, Range::Positive());
  if (const auto d = h.OptionalChild("dispatch")) {
    const std::array<const char*, kProductCount> names = {"ffr", "fcr", "frr"};
    if (const auto up = d->OptionalChild("up")) {
      for (std::size_t p = 0; p < kProductCount; ++p)
        hpp.dispatch.up_priority[p] = ReadPriority(*up, names[p], hpp.dispatch.up_priority[p]);
    }
    if (const auto down = d->OptionalChild("down")) {
      for (std::size_t p = 0; p < kProductCount; ++p)
        hpp.dispatch.down_priority[p] = ReadPriority(*down, names[p], hpp.dispatch.down_priority[p]);
    }
    ValidateAt(*d, hpp.dispatch);
  }
}

// Plants (needs the HPP's strategy as the default of each plant's).
void ReadPlantsSection(const ConfigNode& root, Scenario& sc) {
  const auto plants = root.Child("plants");
  const std::array<const char*, kPlantCount> plant_keys = {"wpp", "spp", "ess"};
  int total_assets = 0;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    PlantSpec& ps = sc.plants[i];
    ps.strategy = sc.hpp.strategy;
    const auto n = plants.OptionalChild(plant_keys[i]);
    const auto id = static_cast<PlantId>(i);
    if (!n) continue;
    ps.assets.count = static_cast<int>(n->Integer("count", 0, 999));
    total_assets += ps.assets.count;
    if (n->Has("strategy")) ps.strategy = ParseStrategy(n->Choice("strategy", kStrategyNames));
    ps.pi = ReadPi(*n, ps.pi);
    ps.frob = ReadFrob(*n, ps.frob, sc.timing.plant_period);
    ReadAssetController(*n, ps.assets.controller);
    switch (id) {
      case PlantId::kWpp: ReadWt(*n, ps.assets); break;
      case PlantId::kSpp: ReadPv(*n, ps.assets); break;
      case PlantId::kEss: ReadEs(*n, ps.assets); break;
    }
    ValidateAt(*n, ps.assets.controller);
  }
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    auto& a = sc.plants[i].assets;
    if (a.rated_mw == 0.0) {  // absent plant: keep ratings defined
      a.rated_mw = i == 0 ? a.wt.aerodynamics.rated_power_mw : i == 1 ? a.pv.rated_mw : a.es.rated_power_mw;
    }
  }
  if (total_assets == 0) plants.Fail("", "the HPP has no assets (give plants.wpp/spp/ess.count)");
}

// Links; returns the configured models by name (link faults start from them).
std::map<std::string, LinkModelParams> ReadLinksSection(const ConfigNode& root, Scenario& sc) {
  std::map<std::string, LinkModelParams> configured_links;
  const auto l = root.OptionalChild("links");
  if (!l) return configured_links;
  for (const auto& key : l->Keys()) {
    const auto colon = key.find(':');
    const std::string cls = key.substr(0, colon);
    bool known = false;
    for (const char* c : kLinkClasses) known = known || cls == c;
    if (!known) l->Fail(key, "unknown link class '" + cls + "'");
    try {
      configured_links[key] = ReadLinkModel(l->Child(key));
      sc.links.Set(key, configured_links[key]);
    } catch (const std::invalid_argument& e) {
      l->Fail(key, e.what());
    }
  }
  return configured_links;
}

// ---- Events -------------------------------------------------------------------------------
// Every entry of `events:` has at_s and kind; its kind's reader (kEventReaders) reads the rest
// and files the event where it is executed: grid events, node faults, link faults (written into
// the link table after all events) and process faults (checked per node after all events).

struct EventContext {
  Scenario& sc;
  std::vector<LinkFault> link_faults;
  std::vector<std::pair<ProcessFault, ConfigNode>> process_faults;
};
// One event: the node, its kind's name, at_s, its index in `events:`.
struct EventIn {
  const ConfigNode& e;
  const std::string& kind;
  SimTime at;
  std::size_t index;
};
using EventReader = void (*)(const EventIn& in, EventContext& cx);

void AddGridEvent(const EventIn& in, EventContext& cx, EventKind kind, double value = 0.0,
                  GovernedUnit unit = GovernedUnit::kSteam) {
  cx.sc.events.push_back({in.at, kind, value, unit});
}

void ReadLoadStep(const EventIn& in, EventContext& cx) {
  AddGridEvent(in, cx, EventKind::kLoadStep, in.e.Number("pu", Range::Closed(-1.0, 1.0)));
}
void ReadAgcOn(const EventIn& in, EventContext& cx) { AddGridEvent(in, cx, EventKind::kAgcOn); }
void ReadAgcOff(const EventIn& in, EventContext& cx) { AddGridEvent(in, cx, EventKind::kAgcOff); }
void ReadFrrSet(const EventIn& in, EventContext& cx) {
  const double rating = cx.sc.hpp.rating_mw;
  AddGridEvent(in, cx, EventKind::kFrrSet, in.e.Number("p_mw", Range::Closed(-rating, rating)));
}
void ReadUnitTrip(const EventIn& in, EventContext& cx) {
  const GovernedUnit unit = in.e.Choice("unit", {"steam", "hydro"}) == "steam" ? GovernedUnit::kSteam : GovernedUnit::kHydro;
  AddGridEvent(in, cx, EventKind::kUnitTrip, in.e.Number("fraction", 1.0, {0.0, 1.0, true, false}), unit);
}

const std::vector<std::string> kAllPlantChoices = {"wpp", "spp", "ess", "all"};

// fc_malfunction, asset_trip: targets, then until_s.
template <class Fault>
void ReadAssetFault(const EventIn& in, EventContext& cx) {
  Fault f;
  f.asset_ids = ReadAssetTargets(in.e, cx.sc, in.index, kAllPlantChoices, std::nullopt);
  const auto until = ReadUntil(in.e, in.at, false);
  cx.sc.faults.push_back({in.at, until, std::move(f)});
}
void ReadMeterFreeze(const EventIn& in, EventContext& cx) {
  MeterFreezeFault f{ReadMeter(in.e, cx.sc)};
  const auto until = ReadUntil(in.e, in.at, false);
  cx.sc.faults.push_back({in.at, until, f});
}
void ReadMeterBias(const EventIn& in, EventContext& cx) {
  MeterBiasFault f;
  f.meter_id = ReadMeter(in.e, cx.sc);
  const double rating = cx.sc.hpp.rating_mw;
  const double f_n = cx.sc.grid.power_system.f_nominal_hz;
  f.p_bias_mw = in.e.Number("p_mw", Range::Closed(-10.0 * rating, 10.0 * rating));
  f.f_bias_hz = in.e.Number("f_hz", 0.0, Range::Closed(-f_n, f_n));
  const auto until = ReadUntil(in.e, in.at, false);
  cx.sc.faults.push_back({in.at, until, f});
}
void ReadWindDrop(const EventIn& in, EventContext& cx) {
  WindDropFault f;
  f.asset_ids = ReadAssetTargets(in.e, cx.sc, in.index, {"wpp"}, AssetKind::kWt);
  f.to_m_s = in.e.Number("to_m_s", Range::NonNegative());
  f.ramp_s = in.e.Number("ramp_s", 0.0, TimeRange());
  cx.sc.faults.push_back({in.at, std::nullopt, std::move(f)});
}
void ReadIrradianceDrop(const EventIn& in, EventContext& cx) {
  IrradianceDropFault f;
  f.asset_ids = ReadAssetTargets(in.e, cx.sc, in.index, {"spp"}, AssetKind::kPv);
  f.to_w_m2 = in.e.Number("to_w_m2", Range::Closed(0.0, 1500.0));
  f.ramp_s = in.e.Number("ramp_s", 0.0, TimeRange());
  cx.sc.faults.push_back({in.at, std::nullopt, std::move(f)});
}

// link_outage, link_loss, link_delay.
void ReadLinkEvent(const EventIn& in, EventContext& cx) {
  LinkFault f = ReadLinkFault(in.e, in.kind, in.at, in.index);
  for (const auto& other : cx.link_faults) {
    if (Overlap(f, other)) {
      in.e.Fail("at_s", in.kind + " on '" + f.link + "' overlaps the " + other.kind + " on '" + other.link +
                            "' of events[" + std::to_string(other.event_index) +
                            "]; overlapping faults on one link are not supported");
    }
  }
  cx.link_faults.push_back(std::move(f));
}

// kill, restart.
void ReadProcessEvent(const EventIn& in, EventContext& cx) {
  ProcessFault pf;
  pf.at = in.at;
  pf.kind = in.kind == "kill" ? ProcessFault::Kind::kKill : ProcessFault::Kind::kRestart;
  pf.node_name = in.e.String("node");
  pf.node_id = ProcessNodeId(in.e, cx.sc, pf.node_name);
  cx.process_faults.emplace_back(pf, in.e);
}

// Event kind -> its reader, in the order the kind's error message lists them.
const std::vector<std::pair<std::string, EventReader>>& EventReaders() {
  static const std::vector<std::pair<std::string, EventReader>> table = {
      {"load_step", ReadLoadStep},                                  // grid
      {"agc_on", ReadAgcOn},
      {"agc_off", ReadAgcOff},
      {"frr_set", ReadFrrSet},
      {"unit_trip", ReadUnitTrip},
      {"fc_malfunction", ReadAssetFault<FcMalfunctionFault>},      // nodes
      {"asset_trip", ReadAssetFault<AssetTripFault>},
      {"meter_freeze", ReadMeterFreeze},
      {"meter_bias", ReadMeterBias},
      {"wind_drop", ReadWindDrop},
      {"irradiance_drop", ReadIrradianceDrop},
      {"link_outage", ReadLinkEvent},                               // links
      {"link_loss", ReadLinkEvent},
      {"link_delay", ReadLinkEvent},
      {"kill", ReadProcessEvent},                                   // launcher
      {"restart", ReadProcessEvent},
  };
  return table;
}

// Kill/restart: per node, alternate kill, restart, kill ... in time order, each kill at or after
// the rejoin of the node's previous restart. The rules are the fault schedule's
// (core/scenario/fault_schedule.h); an error is located at its event.
void CheckProcessFaults(std::vector<std::pair<ProcessFault, ConfigNode>> process_faults, Scenario& sc) {
  std::stable_sort(process_faults.begin(), process_faults.end(),
                   [](const auto& a, const auto& b) { return a.first.at < b.first.at; });
  for (const auto& [pf, e] : process_faults) sc.process_faults.push_back(pf);
  try {
    FaultSchedule check(sc.timing, sc.process_faults, LifecycleNodeIds(sc));
  } catch (const FaultScheduleError& err) {
    process_faults.at(err.fault_index()).second.Fail(err.field(), err.detail());
  }
}

void ReadEventsSection(const ConfigNode& root, Scenario& sc,
                       const std::map<std::string, LinkModelParams>& configured_links) {
  const auto& readers = EventReaders();
  std::vector<std::string> kinds;
  for (const auto& [name, reader] : readers) kinds.push_back(name);
  EventContext cx{sc, {}, {}};
  const auto event_nodes = root.Sequence("events");
  for (std::size_t index = 0; index < event_nodes.size(); ++index) {
    const ConfigNode& e = event_nodes[index];
    const SimTime at = SimTime::FromSeconds(e.Number("at_s", TimeRange()));
    if (at >= sc.timing.duration) e.Fail("at_s", "event lies at or after the end of the run (duration_s)");
    const std::string kind = e.Choice("kind", kinds);
    const auto it = std::find_if(readers.begin(), readers.end(), [&](const auto& r) { return r.first == kind; });
    it->second(EventIn{e, kind, at, index}, cx);
  }
  ApplyLinkFaults(cx.link_faults, configured_links, sc.links);
  CheckProcessFaults(std::move(cx.process_faults), sc);
}

// What the recorder writes.
void ReadRecordSection(const ConfigNode& root, Scenario& sc) {
  const auto r = root.OptionalChild("record");
  if (!r) return;
  RecordSpec& rs = sc.record;
  rs.compress = r->Bool("compress", rs.compress);
  if (r->Has("level") && !rs.compress) r->Fail("level", "a gzip level needs record.compress: true");
  rs.level = static_cast<int>(r->Integer("level", rs.level, 1, 9));
  if (const auto d = r->OptionalChild("decimate")) {
    const auto& topics = RecordTopicNames();
    for (const auto& topic : d->Keys()) {
      if (std::find(topics.begin(), topics.end(), topic) == topics.end()) {
        std::string list;
        for (const auto& t : topics) list += (list.empty() ? "" : ", ") + t;
        d->Fail(topic, "unknown record topic '" + topic + "' (topics: " + list + ")");
      }
      const auto k = static_cast<std::uint32_t>(d->Integer(topic, 1, 1'000'000));
      if (k > 1) rs.decimate[topic] = k;
    }
  }
}

Scenario ReadScenario(ConfigNode& root, const std::string& source) {
  Scenario sc;
  sc.source_path = source;
  sc.name = root.String("name");
  root.String("description", "");
  sc.seed = static_cast<std::uint64_t>(root.Integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  ReadTimeSection(root, sc);
  ReadSupervisionSection(root, sc);
  ReadGridSection(root, sc);
  ReadFcSection(root, sc);
  ReadHppSection(root, sc);
  ReadPlantsSection(root, sc);
  const auto configured_links = ReadLinksSection(root, sc);
  ReadEventsSection(root, sc, configured_links);
  ReadRecordSection(root, sc);
  root.Finish();
  sc.resolved_yaml = root.Dump();
  return sc;
}

}  // namespace

const std::vector<std::string>& RecordTopicNames() {
  static const std::vector<std::string> names = {
      "grid_frequency",    "meter_sample",    "operator_command",  "asset_measurement", "asset_diagnostics",
      "asset_reference",   "plant_reference", "plant_measurement", "plant_diagnostics"};
  return names;
}

Scenario ParseScenario(const std::string& text, const std::string& source_name,
                       const std::vector<std::string>& overrides) {
  ConfigNode root = ConfigNode::LoadString(text, source_name);
  for (const auto& o : overrides) root.ApplyOverride(o);
  return ReadScenario(root, source_name);
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigNode root = ConfigNode::LoadFile(path);
  for (const auto& o : overrides) root.ApplyOverride(o);
  return ReadScenario(root, path);
}

SimTime SupervisionSpec::RestartAt(SimTime died_at, int restarts_before, SimTime base_step) const {
  const double delay_ns = restart_delay_s * std::pow(restart_backoff, restarts_before) * 1e9;
  const auto steps = static_cast<std::int64_t>(std::ceil(delay_ns / static_cast<double>(base_step.ns()) - 1e-9));
  return died_at + base_step * steps;
}

std::optional<SimTime> SupervisionSpec::CrashRestartAt(SimTime died_at, int restarts_before, SimTime base_step,
                                                       SimTime run_end, std::string& why_not) const {
  why_not.clear();
  if (restart != Restart::kOnCrash) return std::nullopt;
  if (restarts_before >= max_restarts) {
    why_not = "supervision.max_restarts (" + std::to_string(max_restarts) + ") reached";
    return std::nullopt;
  }
  const SimTime at = RestartAt(died_at, restarts_before, base_step);
  if (at >= run_end) {
    why_not = "its restart time " + at.ToString() + " is at or after the run end " + run_end.ToString();
    return std::nullopt;
  }
  return at;
}

}  // namespace hpp
