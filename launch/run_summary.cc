#include "launch/run_summary.h"

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include "core/metrics/event_metrics.h"

namespace hpp {
namespace {

double T(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// Σ P_d over the assets selected by `keep`, at each asset-diagnostics stamp.
std::map<std::int64_t, double> SumPd(const Recorder& rec, const std::function<bool(std::uint32_t)>& keep) {
  std::map<std::int64_t, double> sum;
  for (const auto& r : rec.asset_diagnostics()) {
    if (keep(r.sample.id())) sum[r.sample.stamp_ns()] += r.sample.p_d_mw();
  }
  return sum;
}

struct ControllerSeries {
  Series estimate, truth, correction, p_d;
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
    s.truth.t_s.push_back(t);
    s.truth.v.push_back(it->second);
    s.correction.t_s.push_back(t);
    s.correction.v.push_back(r.sample.u_mw() - r.sample.p_ref_mw());
    s.p_d.t_s.push_back(t);
    s.p_d.v.push_back(it->second);
  }
  return s;
}

}  // namespace

nlohmann::json ComputeSummary(const Scenario& sc, const Recorder& rec, const RecordManifest& manifest, bool metrics) {
  nlohmann::json j;
  j["scenario"] = sc.name;
  j["complete"] = manifest.complete;
  j["lost_samples"] = manifest.lost_samples;
  nlohmann::json topics = nlohmann::json::array();
  for (const auto& t : manifest.topics) {
    topics.push_back({{"topic", t.topic}, {"expected", t.expected}, {"received", t.received}, {"lost", t.lost},
                      {"duplicates", t.duplicates}, {"unexpected", t.unexpected}});
  }
  j["record"] = topics;
  j["definitions"] = {
      {"nadir_hz", "minimum grid frequency after the first load event"},
      {"rocof_max_hz_per_s", "largest |df/dt| over a 500 ms window after the event"},
      {"rise_time_s", "HPP PoC response from f leaving the FCR deadband to 90 % of its first peak (max within 20 s, 0.2 s centred smoothing)"},
      {"frob_rmse_mw", "RMS(FROB estimate - sum of the assets' P_d) over the run"},
      {"counteraction_mwh", "integral of max(0, -(u - r) * sign(sum P_d)) per controller"},
      {"response_energy_30s_mws", "integral of (P_HPP - P_pre) over 30 s from the event"},
      {"tracking_rms_mw", "RMS(P_HPP - r_HPP) over the 60 s before the event"}};
  if (!metrics) return j;

  // Frequency and HPP power series.
  Series f, p_hpp, r_hpp;
  for (const auto& r : rec.grid_frequency()) {
    f.t_s.push_back(T(r.sample.stamp_ns()));
    f.v.push_back(r.sample.f_hz());
  }
  for (const auto& r : rec.meter()) {
    if (r.sample.id() != kHppId) continue;
    p_hpp.t_s.push_back(T(r.sample.stamp_ns()));
    p_hpp.v.push_back(r.sample.p_mw());
  }
  double t_event = -1.0;
  for (const auto& e : sc.events) {
    if (e.kind == EventKind::kLoadStep || e.kind == EventKind::kUnitTrip) {
      t_event = e.at.seconds();
      break;
    }
  }
  j["event_t_s"] = t_event;
  if (f.size() > 2 && t_event >= 0.0) {
    const double t_end = f.t_s.back();
    const Extremum nadir = Minimum(f, t_event, t_end);
    j["nadir_hz"] = nadir.value;
    j["nadir_t_s"] = nadir.t_s;
    j["rocof_max_hz_per_s"] = MaxRateOfChange(f, 0.5, t_event, t_end);
    if (p_hpp.size() > 2) {
      RiseTimeParams rp;
      rp.f_nominal_hz = sc.grid.power_system.f_nominal_hz;
      rp.deadband_hz = sc.fc.fcr_deadband_hz;
      const auto rise = ComputeRiseTime(f, p_hpp, t_event, rp);
      if (rise) {
        j["rise_time_s"] = rise->rise_time_s;
        j["response_peak_mw"] = rise->peak_mw;
        j["t_leave_deadband_s"] = rise->t_leave_deadband_s;
      } else {
        j["rise_time_s"] = nullptr;
      }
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
      j["response_energy_30s_mws"] = energy;
      j["p_hpp_pre_event_mw"] = pre;
    }
  }
  // HPPC reference vs PoC before the event.
  {
    std::map<std::int64_t, double> r_at;
    for (const auto& r : rec.plant_diagnostics()) {
      if (r.sample.id() == kHppId) r_at[r.sample.stamp_ns()] = r.sample.p_ref_mw();
    }
    double sum = 0.0;
    int n = 0;
    for (const auto& m : rec.meter()) {
      if (m.sample.id() != kHppId) continue;
      const double t = T(m.sample.stamp_ns());
      if (t_event < 0.0 || t < t_event - 60.0 || t >= t_event) continue;
      const auto it = r_at.find(m.sample.stamp_ns());
      if (it == r_at.end()) continue;
      sum += (m.sample.p_mw() - it->second) * (m.sample.p_mw() - it->second);
      ++n;
    }
    if (n > 0) j["tracking_rms_mw"] = std::sqrt(sum / n);
  }

  // FROB RMSE and counteraction per controller.
  nlohmann::json frob = nlohmann::json::object(), counter = nlohmann::json::object();
  double counter_total = 0.0;
  auto controller = [&](const std::string& name, std::uint32_t diag_id, const std::function<bool(std::uint32_t)>& keep) {
    const auto pd = SumPd(rec, keep);
    const ControllerSeries s = SeriesFor(rec, diag_id, pd);
    if (s.estimate.size() < 2) return;
    frob[name] = Rmse(s.estimate, s.truth, s.estimate.t_s.front(), s.estimate.t_s.back());
    const double c = CounteractionEnergyMwh(s.correction, s.p_d);
    counter[name] = c;
    counter_total += c;
  };
  for (std::size_t p = 0; p < kPlantCount; ++p) {
    const auto id = static_cast<PlantId>(p);
    if (!sc.plant(id).present()) continue;
    controller(PlantName(id), PlantEntityId(id), [id](std::uint32_t a) { return PlantOfAsset(a) == id; });
  }
  controller("HPPC", kHppId, [](std::uint32_t) { return true; });
  j["frob_rmse_mw"] = frob;
  j["counteraction_mwh"] = counter;
  j["counteraction_total_mwh"] = counter_total;

  // FC activity from the ground truth.
  double ffr_peak = 0.0, fcr_peak = 0.0;
  std::map<std::int64_t, std::pair<double, double>> fc_sum;
  for (const auto& r : rec.asset_diagnostics()) {
    auto& s = fc_sum[r.sample.stamp_ns()];
    s.first += r.sample.p_ffr_mw();
    s.second += r.sample.p_fcr_mw();
  }
  for (const auto& [t, s] : fc_sum) {
    ffr_peak = std::max(ffr_peak, std::abs(s.first));
    fcr_peak = std::max(fcr_peak, std::abs(s.second));
  }
  j["ffr_peak_mw"] = ffr_peak;
  j["fcr_peak_mw"] = fcr_peak;
  if (!fc_sum.empty()) j["fcr_at_end_mw"] = fc_sum.rbegin()->second.second;
  return j;
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << j.dump(2) << "\n";
  if (!out.flush()) throw std::runtime_error("write failed for " + path);
}

}  // namespace hpp
