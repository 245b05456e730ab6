#pragma once
// Metrics of a run (SPEC §8) from the recorder's typed data, written as summary.json.
// Definitions (also in the JSON under "definitions"):
//   nadir_hz            minimum grid frequency after the first load event
//   rocof_max_hz_per_s  largest |df/dt| over a 500 ms window after the event
//   rise_time_s         HPP PoC response from the frequency leaving the FCR deadband to 90 % of
//                       its first peak (peak = max within 20 s; 0.2 s centred smoothing;
//                       core/metrics/event_metrics.h)
//   frob_rmse_mw        RMS of (FROB estimate − ground truth) over the whole run, per plant and
//                       for the HPPC; ground truth = Σ P_d of the assets below it (diagnostics)
//   counteraction_mwh   ∫ max(0, −(u − r)·sign(ΣP_d)) dt per controller: the part of its
//                       correction (command u minus its reference r) that opposes the assets' FC
//   response_energy_30s_mws  ∫ (P_HPP − P_pre) dt over 30 s from the event
//   tracking_rms_mw     RMS of (P_HPP − r_HPP) over the 60 s before the event
//   nordic              pass/fail against the Nordic FFR, FCR-D and aFRR requirements
//                       (core/metrics/nordic_compliance.h), each measured on the ground truth
//                       ("ground_truth": Σ assets' p_ffr_mw, Σ assets' p_fcr_mw, HPPC p_frr_mw)
//                       and, where meaningful, on the HPP PoC response ΔP = P_HPP − P_pre
//                       ("poc": FFR activation and support; FCR-D only when FFR stayed idle,
//                       since ΔP then holds no FFR). Reserves: Σ over plants of the HPPC's
//                       plant references (reserve_up) before the event.
//   stability           verdict per plant meter and the HPP meter after the last event
//                       (core/metrics/stability.h; amplitude floor 1 % of the meter's rating)

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/metrics/event_metrics.h"
#include "core/metrics/nordic_compliance.h"
#include "core/metrics/stability.h"
#include "core/scenario/scenario.h"
#include "launch/recorder.h"

namespace hpp {

// ---- What the summary computes (no output format) -----------------------------------------

// The signals of the "nordic" block, extracted from the record by ComputeRunMetrics.
struct NordicInputs {
  Series f_hz;              // grid frequency
  Series ffr_truth_mw;      // Σ assets' p_ffr_mw
  Series fcr_truth_mw;      // Σ assets' p_fcr_mw
  Series frr_truth_mw;      // HPPC (id 0) p_frr_mw
  Series poc_response_mw;   // P_HPP − P_pre (empty: no PoC measurement)
  double ffr_reserve_mw = 0.0;
  double fcr_reserve_mw = 0.0;
  std::vector<FrrRequest> frr_requests;  // changes of the operator's P_FRR_set
  FfrCheckParams ffr;
  FcrCheckParams fcr;
  FrrCheckParams frr;
};
// The Nordic checks on the ground truth and on the PoC response.
struct NordicResult {
  double ffr_reserve_mw = 0.0;
  double fcr_reserve_mw = 0.0;
  FfrCompliance ffr_truth;
  std::optional<FfrCompliance> ffr_poc;   // unset: no PoC measurement
  FcrCompliance fcr_truth;
  std::optional<FcrCompliance> fcr_poc;   // unset: no PoC measurement, or FFR was active
  bool has_poc = false;
  bool ffr_idle = true;                   // the assets' FFR stayed at 0
  std::vector<FrrCompliance> afrr;        // per change of P_FRR_set
  bool pass = true;                       // every applicable ground-truth check passes
};
NordicResult CheckNordic(const NordicInputs& in);

// One power signal for the "stability" block, and its verdict.
struct StabilityInput {
  std::string name;  // "HPP", "WPP", ...
  Series p_mw;
  double rating_mw = 0.0;
};
struct StabilityOfSignal {
  std::string name;
  StabilityResult result;
  double amplitude_floor_mw = 0.0;
  double window_s = 0.0;
};
// Each signal's amplitude floor is floor_fraction × its rating (params.amplitude_floor is ignored).
std::vector<StabilityOfSignal> AssessSignals(const std::vector<StabilityInput>& signals, double last_event_t_s,
                                             StabilityParams params = {}, double floor_fraction = 0.01);

// A node's outage from the scenario's kill / restart (restart and rejoin unset: dead at the end).
struct NodeOutage {
  std::string node;
  double killed_at_s = 0.0;
  std::optional<double> restart_at_s;
  std::optional<double> rejoined_at_s;
};

// The response to the first load event (t_event_s < 0: no such event; the rest unset).
struct EventResponse {
  double t_event_s = -1.0;
  std::optional<Extremum> nadir;
  std::optional<double> rocof_max_hz_per_s;
  bool rise_measured = false;             // the HPP meter has data: rise, energy, pre-event set
  std::optional<RiseTime> rise;           // unset when measured: no rise found
  std::optional<double> response_energy_30s_mws;
  std::optional<double> p_hpp_pre_event_mw;
  std::optional<double> tracking_rms_mw;
};

struct ControllerMetrics {
  std::string name;  // "WPP", ..., "HPPC"
  double frob_rmse_mw = 0.0;
  double model_rmse_mw = 0.0;
  double counteraction_mwh = 0.0;
};

struct RunMetrics {
  EventResponse event;
  std::vector<ControllerMetrics> controllers;
  double ffr_peak_mw = 0.0;
  double fcr_peak_mw = 0.0;
  std::optional<double> fcr_at_end_mw;
  std::optional<NordicResult> nordic;   // unset: nordic_error says why
  std::string nordic_error;
  std::optional<std::vector<StabilityOfSignal>> stability;  // unset: stability_error says why
  std::string stability_error;
};

// The recorder's data must be sorted (Recorder::SortAll or Write). Throws when the record
// lacks what the event metrics need; the Nordic and stability blocks catch their own errors.
RunMetrics ComputeRunMetrics(const Scenario& scenario, const Recorder& recorder);

// ---- summary.json --------------------------------------------------------------------------

// The manifest's part and, with metrics, the metrics' part of summary.json.
nlohmann::json SummaryJson(const Scenario& scenario, const RecordManifest& manifest, const RunMetrics* metrics);
// SummaryJson of ComputeRunMetrics; with metrics = false only the record's completeness.
nlohmann::json ComputeSummary(const Scenario& scenario, const Recorder& recorder, const RecordManifest& manifest,
                              bool metrics = true);
// ComputeSummary for a record that may end early (a failed or stopped run): the metrics a short
// record cannot give are replaced by "metrics_error"; adds "sim_time_reached_s", the grid's last
// exchange in the record plus one grid period (the duration for a whole run).
nlohmann::json SummarizeRecord(const Scenario& scenario, const Recorder& recorder, const RecordManifest& manifest);

// {"ffr": {"ground_truth": {...}, "poc": {...}}, "fcr_d": {...}, "afrr": {"ground_truth": [...]},
//  "pass": <every applicable ground-truth check passes>, "reserves_mw": {...}}
nlohmann::json NordicJson(const NordicResult& r);
nlohmann::json NordicSummary(const NordicInputs& in);  // NordicJson(CheckNordic(in))
nlohmann::json StabilityJson(const std::vector<StabilityOfSignal>& verdicts);
nlohmann::json StabilitySummary(const std::vector<StabilityInput>& signals, double last_event_t_s,
                                StabilityParams params = {}, double floor_fraction = 0.01);

// Writes `j` to path (pretty printed); throws std::runtime_error on failure.
void WriteJson(const std::string& path, const nlohmann::json& j);

}  // namespace hpp
