#include "launch/run_summary.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "core/metrics/event_metrics.h"
#include "core/scenario/fault_schedule.h"

namespace hpp {
namespace {

double T(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// Appends a sample when it is finite and later than the last one (duplicates and rejected
// values in the record are skipped so that the metrics get a valid series).
void Append(Series& s, double t, double v) {
  if (!std::isfinite(t) || !std::isfinite(v)) return;
  if (!s.t_s.empty() && !(t > s.t_s.back())) return;
  s.t_s.push_back(t);
  s.v.push_back(v);
}

// Σ P_d over the assets selected by `keep`, at each asset-diagnostics stamp.
std::map<std::int64_t, double> SumPd(const Recorder& rec, const std::function<bool(std::uint32_t)>& keep) {
  std::map<std::int64_t, double> sum;
  for (const auto& r : rec.asset_diagnostics()) {
    if (keep(r.sample.id())) sum[r.sample.stamp_ns()] += r.sample.p_d_mw();
  }
  return sum;
}

struct ControllerSeries {
  Series estimate, model, truth, correction, p_d;
};

ControllerSeries SeriesFor(const Recorder& rec, std::uint32_t diag_id, const std::map<std::int64_t, double>& pd) {
  ControllerSeries s;
  for (const auto& r : rec.plant_diagnostics()) {
    if (r.sample.id() != diag_id) continue;
    const auto it = pd.find(r.sample.stamp_ns());
    if (it == pd.end()) continue;
    const double t = T(r.sample.stamp_ns());
    s.estimate.t_s.push_back(t);
    s.estimate.v.push_back(r.sample.frob_estimate_mw());
    s.model.t_s.push_back(t);
    s.model.v.push_back(r.sample.y_d_model_mw());
    s.truth.t_s.push_back(t);
    s.truth.v.push_back(it->second);
    s.correction.t_s.push_back(t);
    s.correction.v.push_back(r.sample.u_mw() - r.sample.p_ref_mw());
    s.p_d.t_s.push_back(t);
    s.p_d.v.push_back(it->second);
  }
  return s;
}

nlohmann::json CheckJson(const ComplianceCheck& c, const char* unit) {
  nlohmann::json j = {{"applicable", c.applicable}, {"pass", c.pass}, {"unit", unit}};
  // Non-finite numbers (never reached = +inf, not applicable = NaN) are written as null.
  j["measured"] = std::isfinite(c.measured) ? nlohmann::json(c.measured) : nlohmann::json(nullptr);
  j["limit"] = std::isfinite(c.limit) ? nlohmann::json(c.limit) : nlohmann::json(nullptr);
  if (!c.note.empty()) j["note"] = c.note;
  return j;
}

nlohmann::json Finite(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json FfrJson(const FfrCompliance& r, bool with_deactivation) {
  nlohmann::json j = {{"applicable", r.applicable()},
                      {"t_activation_level_s", Finite(r.t_activation_level_s)},
                      {"f_min_hz", Finite(r.f_min_hz)},
                      {"activation_time_s", CheckJson(r.activation_time_s, "s")},
                      {"support_duration_s", CheckJson(r.support_duration_s, "s")}};
  bool pass = r.activation_time_s.pass && r.support_duration_s.pass;
  if (with_deactivation) {
    j["deactivation_rate_pct_per_s"] = CheckJson(r.deactivation_rate_pct_per_s, "%/s");
    pass = r.pass();
  }
  j["pass"] = r.applicable() && pass;
  return j;
}

nlohmann::json FcrJson(const FcrCompliance& r) {
  return {{"applicable", r.applicable()},
          {"t_leave_deadband_s", Finite(r.t_leave_deadband_s)},
          {"f_reached_hz", Finite(r.f_reached_hz)},
          {"expected_mw", Finite(r.expected_mw)},
          {"t50_s", CheckJson(r.t50_s, "s")},
          {"t100_s", CheckJson(r.t100_s, "s")},
          {"pass", r.pass()}};
}

nlohmann::json NotMeasured(const std::string& why) { return {{"applicable", false}, {"pass", false}, {"note", why}}; }

}  // namespace

NordicResult CheckNordic(const NordicInputs& in) {
  NordicResult r;
  r.ffr_reserve_mw = in.ffr_reserve_mw;
  r.fcr_reserve_mw = in.fcr_reserve_mw;
  r.pass = true;  // over the applicable ground-truth checks
  r.ffr_truth = CheckFfr(in.f_hz, in.ffr_truth_mw, in.ffr_reserve_mw, in.ffr);
  if (r.ffr_truth.applicable()) r.pass = r.pass && r.ffr_truth.pass();
  r.has_poc = in.poc_response_mw.size() > 0;
  if (r.has_poc) r.ffr_poc = CheckFfr(in.f_hz, in.poc_response_mw, in.ffr_reserve_mw, in.ffr);
  r.fcr_truth = CheckFcrD(in.f_hz, in.fcr_truth_mw, in.fcr_reserve_mw, in.fcr);
  if (r.fcr_truth.applicable()) r.pass = r.pass && r.fcr_truth.pass();
  r.ffr_idle = true;
  for (double v : in.ffr_truth_mw.v) r.ffr_idle = r.ffr_idle && std::abs(v) < 1e-9;
  if (r.has_poc && r.ffr_idle) r.fcr_poc = CheckFcrD(in.f_hz, in.poc_response_mw, in.fcr_reserve_mw, in.fcr);
  r.afrr = CheckAfrr(in.frr_truth_mw, in.frr_requests, in.frr);
  for (const auto& c : r.afrr) {
    if (c.full_activation_s.applicable) r.pass = r.pass && c.full_activation_s.pass;
  }
  return r;
}

nlohmann::json NordicJson(const NordicResult& r) {
  nlohmann::json j;
  j["reserves_mw"] = {{"ffr", r.ffr_reserve_mw}, {"fcr", r.fcr_reserve_mw}};
  j["ffr"]["ground_truth"] = FfrJson(r.ffr_truth, true);
  j["ffr"]["ground_truth"]["signal"] = "sum of the assets' p_ffr_mw (diagnostics)";
  if (r.ffr_poc) {
    j["ffr"]["poc"] = FfrJson(*r.ffr_poc, false);
    j["ffr"]["poc"]["signal"] =
        "HPP PoC dP = P_HPP - P_pre (includes FCR; deactivation not measured: FCR and FRR change with it)";
  } else {
    j["ffr"]["poc"] = NotMeasured("no HPP meter data");
  }
  j["fcr_d"]["ground_truth"] = FcrJson(r.fcr_truth);
  j["fcr_d"]["ground_truth"]["signal"] = "sum of the assets' p_fcr_mw (diagnostics)";
  if (!r.has_poc) {
    j["fcr_d"]["poc"] = NotMeasured("no HPP meter data");
  } else if (!r.ffr_idle) {
    j["fcr_d"]["poc"] = NotMeasured("FFR was active: the PoC response does not separate FCR from FFR");
  } else {
    j["fcr_d"]["poc"] = FcrJson(*r.fcr_poc);
    j["fcr_d"]["poc"]["signal"] = "HPP PoC dP = P_HPP - P_pre";
  }
  nlohmann::json frr = nlohmann::json::array();
  for (const auto& c : r.afrr) {
    frr.push_back({{"request_t_s", c.request.t_s},
                   {"set_point_mw", c.request.set_point_mw},
                   {"full_activation_s", CheckJson(c.full_activation_s, "s")}});
  }
  j["afrr"]["ground_truth"] = frr;
  j["afrr"]["signal"] = "HPPC p_frr_mw (activated FRR) against the operator's P_FRR_set";
  j["afrr"]["poc"] = NotMeasured("the PoC response mixes FRR with FCR");
  j["pass"] = r.pass;
  return j;
}

nlohmann::json NordicSummary(const NordicInputs& in) { return NordicJson(CheckNordic(in)); }

std::vector<StabilityOfSignal> AssessSignals(const std::vector<StabilityInput>& signals, double last_event_t_s,
                                             StabilityParams params, double floor_fraction) {
  std::vector<StabilityOfSignal> out;
  for (const auto& s : signals) {
    params.amplitude_floor = floor_fraction * std::abs(s.rating_mw);
    out.push_back({s.name, AssessStability(s.p_mw, last_event_t_s, params), params.amplitude_floor, params.window_s});
  }
  return out;
}

nlohmann::json StabilityJson(const std::vector<StabilityOfSignal>& verdicts) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : verdicts) {
    const StabilityResult& r = s.result;
    j[s.name] = {{"verdict", ToString(r.verdict)},
                 {"growth_ratio", Finite(r.growth_ratio)},
                 {"amplitude_mw", r.amplitude},
                 {"amplitude_floor_mw", s.amplitude_floor_mw},
                 {"window_s", s.window_s},
                 {"t_from_s", r.t_from_s},
                 {"dominant_period_s", Finite(r.dominant_period_s)}};
  }
  return j;
}

nlohmann::json StabilitySummary(const std::vector<StabilityInput>& signals, double last_event_t_s,
                                StabilityParams params, double floor_fraction) {
  return StabilityJson(AssessSignals(signals, last_event_t_s, params, floor_fraction));
}

namespace {

// ---- Compute: the record's metrics into RunMetrics -----------------------------------------

// Process faults (scenario kill / restart): when each node was dead.
// The restarted ones in restart order, then the ones that last to the end in kill order.
std::vector<NodeOutage> NodeOutages(const Scenario& sc) {
  const FaultSchedule faults(sc);
  std::vector<NodeOutage> out;
  for (const ProcessOutage* o : faults.Restarts()) {
    out.push_back({o->node_name, o->killed_at.seconds(), o->restart_at->seconds(), o->join_at->seconds()});
  }
  for (const ProcessOutage& o : faults.outages()) {
    if (!o.restarted()) out.push_back({o.node_name, o.killed_at.seconds(), std::nullopt, std::nullopt});
  }
  return out;
}

// Nadir, RoCoF, rise time, response energy and pre-event tracking around the first load event.
EventResponse ComputeEventResponse(const Scenario& sc, const Recorder& rec, const Series& f, const Series& p_hpp) {
  EventResponse ev;
  for (const auto& e : sc.events) {
    if (e.kind == EventKind::kLoadStep || e.kind == EventKind::kUnitTrip) {
      ev.t_event_s = e.at.seconds();
      break;
    }
  }
  const double t_event = ev.t_event_s;
  if (f.size() > 2 && t_event >= 0.0) {
    const double t_end = f.t_s.back();
    ev.nadir = Minimum(f, t_event, t_end);
    ev.rocof_max_hz_per_s = MaxRateOfChange(f, 0.5, t_event, t_end);
    if (p_hpp.size() > 2) {
      RiseTimeParams rp;
      rp.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
      rp.deadband_hz = sc.fc.fcr_deadband_hz;
      ev.rise_measured = true;
      ev.rise = ComputeRiseTime(f, p_hpp, t_event, rp);
      // Response energy over 30 s and pre-event tracking.
      double pre = 0.0;
      int n = 0;
      for (std::size_t i = 0; i < p_hpp.size(); ++i) {
        if (p_hpp.t_s[i] >= t_event - 5.0 && p_hpp.t_s[i] < t_event) {
          pre += p_hpp.v[i];
          ++n;
        }
      }
      pre = n > 0 ? pre / n : 0.0;
      double energy = 0.0;
      for (std::size_t i = 1; i < p_hpp.size(); ++i) {
        if (p_hpp.t_s[i] <= t_event || p_hpp.t_s[i] > t_event + 30.0) continue;
        energy += (p_hpp.v[i] - pre) * (p_hpp.t_s[i] - p_hpp.t_s[i - 1]);
      }
      ev.response_energy_30s_mws = energy;
      ev.p_hpp_pre_event_mw = pre;
    }
  }
  // HPPC reference vs PoC over the 60 s before the event (the event's own sample excluded).
  if (t_event >= 0.0) {
    std::map<std::int64_t, double> r_at;
    for (const auto& r : rec.plant_diagnostics()) {
      if (r.sample.id() == kHppId) r_at[r.sample.stamp_ns()] = r.sample.p_ref_mw();
    }
    Series r_hpp;  // the HPPC reference (plant diagnostics id 0)
    for (const auto& [ns, p_ref] : r_at) {
      r_hpp.t_s.push_back(T(ns));
      r_hpp.v.push_back(p_ref);
    }
    const auto [p, r] = OnCommonTimes(p_hpp, r_hpp);
    const double t_from = t_event - 60.0, t_to = std::nextafter(t_event, t_from);
    const bool any = std::any_of(p.t_s.begin(), p.t_s.end(), [&](double t) { return t >= t_from && t <= t_to; });
    if (any) ev.tracking_rms_mw = Rmse(p, r, t_from, t_to);
  }
  return ev;
}

// FROB RMSE, model RMSE and counteraction per plant controller and the HPPC.
std::vector<ControllerMetrics> ComputeControllerMetrics(const Scenario& sc, const Recorder& rec) {
  std::vector<ControllerMetrics> out;
  auto controller = [&](const std::string& name, std::uint32_t diag_id, const std::function<bool(std::uint32_t)>& keep) {
    const auto pd = SumPd(rec, keep);
    const ControllerSeries s = SeriesFor(rec, diag_id, pd);
    if (s.estimate.size() < 2) return;
    out.push_back({name, Rmse(s.estimate, s.truth, s.estimate.t_s.front(), s.estimate.t_s.back()),
                   Rmse(s.model, s.truth, s.model.t_s.front(), s.model.t_s.back()),
                   CounteractionEnergyMwh(s.correction, s.p_d)});
  };
  for (std::size_t p = 0; p < kPlantCount; ++p) {
    const auto id = static_cast<PlantId>(p);
    if (!sc.plant(id).present()) continue;
    controller(PlantName(id), PlantEntityId(id), [id](std::uint32_t a) { return PlantOfAsset(a) == id; });
  }
  controller("HPPC", kHppId, [](std::uint32_t) { return true; });
  return out;
}

// The Nordic checks' inputs (f, ground truth sums, reserves, requests, PoC response).
NordicInputs NordicInputsOf(const Scenario& sc, const Recorder& rec, const Series& f, const Series& p_hpp,
                            const EventResponse& ev, const std::map<std::int64_t, std::pair<double, double>>& fc_sum) {
  NordicInputs in;
  in.f_hz = f;
  for (const auto& [stamp, sums] : fc_sum) {
    Append(in.ffr_truth_mw, T(stamp), sums.first);
    Append(in.fcr_truth_mw, T(stamp), sums.second);
  }
  for (const auto& r : rec.plant_diagnostics()) {
    if (r.sample.id() == kHppId) Append(in.frr_truth_mw, T(r.sample.stamp_ns()), r.sample.p_frr_mw());
  }
  double frr_set = 0.0;
  for (const auto& r : rec.operator_command()) {
    if (r.sample.p_frr_set_mw() != frr_set && std::isfinite(r.sample.p_frr_set_mw())) {
      frr_set = r.sample.p_frr_set_mw();
      in.frr_requests.push_back({T(r.sample.stamp_ns()), frr_set});
    }
  }
  // Reserves: the latest reference of each plant at or before the event.
  std::map<std::uint32_t, std::pair<double, double>> reserve;
  for (const auto& r : rec.plant_reference()) {
    if (ev.t_event_s >= 0.0 && T(r.sample.stamp_ns()) > ev.t_event_s) continue;
    reserve[r.sample.id()] = {r.sample.reserve_up().ffr_mw(), r.sample.reserve_up().fcr_mw()};
  }
  if (reserve.empty()) {
    in.ffr_reserve_mw = sc.hpp.reserve_up.ffr_mw;
    in.fcr_reserve_mw = sc.hpp.reserve_up.fcr_mw;
  }
  for (const auto& [id, rv] : reserve) {
    in.ffr_reserve_mw += rv.first;
    in.fcr_reserve_mw += rv.second;
  }
  if (ev.p_hpp_pre_event_mw) {
    for (std::size_t i = 0; i < p_hpp.size(); ++i) Append(in.poc_response_mw, p_hpp.t_s[i], p_hpp.v[i] - *ev.p_hpp_pre_event_mw);
  }
  const double f_n = sc.grid.power_system.f_nominal_hz;
  in.ffr.f_activation_hz = f_n - sc.fc.ffr_deadband_hz;
  in.fcr.f_nominal_hz = f_n;
  in.fcr.deadband_hz = sc.fc.fcr_deadband_hz;
  in.fcr.f_full_activation_hz = sc.fc.fcr_full_activation_hz;
  return in;
}

// The HPP and plant meters' power, for the stability verdicts after the last event.
std::vector<StabilityInput> StabilitySignals(const Scenario& sc, const Recorder& rec) {
  std::vector<StabilityInput> signals;
  signals.push_back({"HPP", {}, sc.hpp.rating_mw});
  std::map<std::uint32_t, std::size_t> index{{kHppId, 0}};
  for (std::size_t p = 0; p < kPlantCount; ++p) {
    const auto id = static_cast<PlantId>(p);
    if (!sc.plant(id).present()) continue;
    index[PlantEntityId(id)] = signals.size();
    signals.push_back({PlantName(id), {}, sc.PlantRatingMw(id)});
  }
  for (const auto& m : rec.meter()) {
    const auto it = index.find(m.sample.id());
    if (it != index.end()) Append(signals[it->second].p_mw, T(m.sample.stamp_ns()), m.sample.p_mw());
  }
  return signals;
}

// ---- Output: RunMetrics and the manifest as summary.json -----------------------------------

nlohmann::json Definitions() {
  return {
      {"nadir_hz", "minimum grid frequency after the first load event"},
      {"rocof_max_hz_per_s", "largest |df/dt| over a 500 ms window after the event"},
      {"rise_time_s", "HPP PoC response from f leaving the FCR deadband to 90 % of its first peak (max within 20 s, 0.2 s centred smoothing)"},
      {"frob_rmse_mw", "RMS(FROB estimate - sum of the assets' P_d) over the run"},
      {"model_rmse_mw", "RMS(model-based estimate y_d_model - sum of the assets' P_d) over the run"},
      {"counteraction_mwh", "integral of max(0, -(u - r) * sign(sum P_d)) per controller"},
      {"response_energy_30s_mws", "integral of (P_HPP - P_pre) over 30 s from the event"},
      {"tracking_rms_mw", "RMS(P_HPP - r_HPP) over the 60 s before the event"},
      {"nordic",
       "pass/fail vs the Nordic requirements (core/metrics/nordic_compliance.h). ground_truth = assets' "
       "p_ffr / p_fcr sums and HPPC p_frr; poc = HPP PoC dP = P_HPP - mean P_HPP over 5 s before the event. "
       "Reserves = sum over plants of the HPPC's reserve_up before the event. measured null = not reached "
       "(fails) or not applicable; nordic.pass = every applicable ground-truth check passes"},
      {"nordic.ffr",
       "t_a = f first <= f_n - DB_FFR (49.7 Hz); activation_time_s = first time the response >= 90 % of the "
       "FFR reserve, minus t_a; limit 1.3 s (f_min > 49.6 Hz), 1.0 s (49.5 < f_min <= 49.6), 0.7 s "
       "(f_min <= 49.5); support_duration_s = contiguous time at >= 90 % from then, >= 5 s; "
       "deactivation_rate_pct_per_s = steepest fall over 1 s after the support, in % of the reserve per s, "
       "<= 20 %/s; n/a when f never reaches 49.7 Hz"},
      {"nordic.fcr_d",
       "t0 = f first below f_n - DB_FCR; expected_mw E = droop at f_reached = min f over [t0, t0 + 30 s]: "
       "R_FCR * clamp((f_n - f_reached - DB) / (f_n - f_full - DB), 0, 1); t50_s = first response >= 0.5 E "
       "minus t0, <= 5 s; t100_s = first response >= 0.95 E minus t0, <= 30 s; n/a when f stays in the "
       "deadband; poc only when FFR stayed idle"},
      {"nordic.afrr",
       "per change of P_FRR_set: time from the request until the activated FRR is within 1 % of the step "
       "of the set point, <= 300 s"},
      {"stability",
       "per meter after the last event + 20 s: x = P - centred 10 s moving average; amplitude per 20 s "
       "window = sqrt(2) * RMS(x); growth_ratio = (A_last / A_first)^(1/(N-1)); unstable if growth_ratio "
       "> 1.2 and A_last > floor, oscillating if A_last > floor, else stable; floor = 1 % of the meter's "
       "rating; dominant_period_s = 2 x mean zero-crossing spacing in the last window "
       "(core/metrics/stability.h)"}};
}

// The record's completeness, its files and the process faults.
void WriteManifestJson(const Scenario& sc, const RecordManifest& manifest, nlohmann::json& j) {
  j["scenario"] = sc.name;
  j["complete"] = manifest.complete;
  j["lost_samples"] = manifest.lost_samples;
  nlohmann::json topics = nlohmann::json::array();
  for (const auto& t : manifest.topics) {
    nlohmann::json e = {{"topic", t.topic},   {"expected", t.expected},     {"received", t.received},
                        {"lost", t.lost},     {"duplicates", t.duplicates}, {"unexpected", t.unexpected},
                        {"written", t.written}};
    if (t.decimate > 1) e["decimate"] = t.decimate;  // the file keeps seq % decimate == 0 only
    topics.push_back(std::move(e));
  }
  j["record"] = topics;
  // The files as written (empty before Recorder::Write): name, data rows, decimation.
  if (!manifest.files.empty()) {
    nlohmann::json files = nlohmann::json::array();
    nlohmann::json decimated = nlohmann::json::object();
    for (const auto& f : manifest.files) {
      files.push_back({{"topic", f.topic}, {"file", f.file}, {"rows", f.rows}, {"decimate", f.decimate}});
      if (f.decimate > 1) decimated[f.topic] = f.decimate;
    }
    j["record_files"] = {{"format", manifest.compressed ? "csv.gz" : "csv"},
                         {"compression", manifest.compressed ? "gzip" : "none"},
                         {"level", manifest.compressed ? nlohmann::json(sc.record.level) : nlohmann::json(nullptr)},
                         {"decimated", decimated},
                         {"files", files},
                         {"write_wall_s", manifest.write_wall_s}};
  }
  j["definitions"] = Definitions();
  // The record has no samples of a dead node (the recorder does not expect any) and the gap in
  // its seq numbers is the outage.
  nlohmann::json pf = nlohmann::json::array();
  for (const NodeOutage& o : NodeOutages(sc)) {
    if (o.rejoined_at_s) {
      pf.push_back({{"node", o.node}, {"killed_at_s", o.killed_at_s}, {"restart_at_s", *o.restart_at_s},
                    {"rejoined_at_s", *o.rejoined_at_s}});
    } else {
      pf.push_back({{"node", o.node}, {"killed_at_s", o.killed_at_s}, {"restart_at_s", nullptr}});
    }
  }
  j["process_faults"] = pf;
}

void WriteMetricsJson(const RunMetrics& m, nlohmann::json& j) {
  const EventResponse& ev = m.event;
  j["event_t_s"] = ev.t_event_s;
  if (ev.nadir) {
    j["nadir_hz"] = ev.nadir->value;
    j["nadir_t_s"] = ev.nadir->t_s;
    j["rocof_max_hz_per_s"] = *ev.rocof_max_hz_per_s;
  }
  if (ev.rise_measured) {
    if (ev.rise) {
      j["rise_time_s"] = ev.rise->rise_time_s;
      j["response_peak_mw"] = ev.rise->peak_mw;
      j["t_leave_deadband_s"] = ev.rise->t_leave_deadband_s;
    } else {
      j["rise_time_s"] = nullptr;
    }
    j["response_energy_30s_mws"] = *ev.response_energy_30s_mws;
    j["p_hpp_pre_event_mw"] = *ev.p_hpp_pre_event_mw;
  }
  if (ev.tracking_rms_mw) j["tracking_rms_mw"] = *ev.tracking_rms_mw;

  nlohmann::json frob = nlohmann::json::object(), model = nlohmann::json::object(), counter = nlohmann::json::object();
  double counter_total = 0.0;
  for (const ControllerMetrics& c : m.controllers) {
    frob[c.name] = c.frob_rmse_mw;
    model[c.name] = c.model_rmse_mw;
    counter[c.name] = c.counteraction_mwh;
    counter_total += c.counteraction_mwh;
  }
  j["frob_rmse_mw"] = frob;
  j["model_rmse_mw"] = model;
  j["counteraction_mwh"] = counter;
  j["counteraction_total_mwh"] = counter_total;

  j["ffr_peak_mw"] = m.ffr_peak_mw;
  j["fcr_peak_mw"] = m.fcr_peak_mw;
  if (m.fcr_at_end_mw) j["fcr_at_end_mw"] = *m.fcr_at_end_mw;
  // A metric error is reported in the JSON, never fatal.
  j["nordic"] = m.nordic ? NordicJson(*m.nordic) : nlohmann::json{{"error", m.nordic_error}};
  j["stability"] = m.stability ? StabilityJson(*m.stability) : nlohmann::json{{"error", m.stability_error}};
}

}  // namespace

RunMetrics ComputeRunMetrics(const Scenario& sc, const Recorder& rec) {
  RunMetrics m;
  // Frequency and HPP power series.
  Series f, p_hpp;
  for (const auto& r : rec.grid_frequency()) {
    f.t_s.push_back(T(r.sample.stamp_ns()));
    f.v.push_back(r.sample.f_hz());
  }
  for (const auto& r : rec.meter()) {
    if (r.sample.id() != kHppId) continue;
    p_hpp.t_s.push_back(T(r.sample.stamp_ns()));
    p_hpp.v.push_back(r.sample.p_mw());
  }
  m.event = ComputeEventResponse(sc, rec, f, p_hpp);
  m.controllers = ComputeControllerMetrics(sc, rec);

  // FC activity from the ground truth.
  std::map<std::int64_t, std::pair<double, double>> fc_sum;
  for (const auto& r : rec.asset_diagnostics()) {
    auto& s = fc_sum[r.sample.stamp_ns()];
    s.first += r.sample.p_ffr_mw();
    s.second += r.sample.p_fcr_mw();
  }
  for (const auto& [t, s] : fc_sum) {
    m.ffr_peak_mw = std::max(m.ffr_peak_mw, std::abs(s.first));
    m.fcr_peak_mw = std::max(m.fcr_peak_mw, std::abs(s.second));
  }
  if (!fc_sum.empty()) m.fcr_at_end_mw = fc_sum.rbegin()->second.second;

  try {
    m.nordic = CheckNordic(NordicInputsOf(sc, rec, f, p_hpp, m.event, fc_sum));
  } catch (const std::exception& e) {
    m.nordic_error = e.what();
  }
  try {
    double last_event = -std::numeric_limits<double>::infinity();
    for (const auto& e : sc.events) last_event = std::max(last_event, e.at.seconds());
    m.stability = AssessSignals(StabilitySignals(sc, rec), last_event);
  } catch (const std::exception& e) {
    m.stability_error = e.what();
  }
  return m;
}

nlohmann::json SummaryJson(const Scenario& sc, const RecordManifest& manifest, const RunMetrics* metrics) {
  nlohmann::json j;
  WriteManifestJson(sc, manifest, j);
  if (metrics) WriteMetricsJson(*metrics, j);
  return j;
}

nlohmann::json ComputeSummary(const Scenario& sc, const Recorder& rec, const RecordManifest& manifest, bool metrics) {
  if (!metrics) return SummaryJson(sc, manifest, nullptr);
  const RunMetrics m = ComputeRunMetrics(sc, rec);
  return SummaryJson(sc, manifest, &m);
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << j.dump(2) << "\n";
  if (!out.flush()) throw std::runtime_error("write failed for " + path);
}

nlohmann::json SummarizeRecord(const Scenario& sc, const Recorder& rec, const RecordManifest& manifest) {
  nlohmann::json summary;
  try {
    summary = ComputeSummary(sc, rec, manifest);
  } catch (const std::exception& e) {
    // An incomplete record may not hold what a metric needs: keep the manifest, say why.
    summary = ComputeSummary(sc, rec, manifest, /*metrics=*/false);
    summary["metrics_error"] = e.what();
  }
  double reached = 0.0;
  for (const auto& f : rec.grid_frequency()) reached = std::max(reached, static_cast<double>(f.sample.stamp_ns()) * 1e-9);
  if (!rec.grid_frequency().empty()) reached += sc.timing.asset_period.seconds();
  summary["sim_time_reached_s"] = std::min(reached, sc.timing.duration.seconds());
  return summary;
}

}  // namespace hpp
