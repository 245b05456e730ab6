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

#include <string>

#include <nlohmann/json.hpp>

#include "core/metrics/event_metrics.h"
#include "core/metrics/nordic_compliance.h"
#include "core/metrics/stability.h"
#include "core/scenario/scenario.h"
#include "launch/recorder.h"

namespace hpp {

// The recorder's data must be sorted (Recorder::SortAll or Write).
// With metrics = false only the record's completeness is summarised.
nlohmann::json ComputeSummary(const Scenario& scenario, const Recorder& recorder, const RecordManifest& manifest,
                              bool metrics = true);
// ComputeSummary for a record that may end early (a failed or stopped run): the metrics a short
// record cannot give are replaced by "metrics_error"; adds "sim_time_reached_s", the grid's last
// exchange in the record plus one grid period (the duration for a whole run).
nlohmann::json SummarizeRecord(const Scenario& scenario, const Recorder& recorder, const RecordManifest& manifest);

// The signals of the "nordic" block, extracted from the record by ComputeSummary.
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
// {"ffr": {"ground_truth": {...}, "poc": {...}}, "fcr_d": {...}, "afrr": {"ground_truth": [...]},
//  "pass": <every applicable ground-truth check passes>, "reserves_mw": {...}}
nlohmann::json NordicSummary(const NordicInputs& in);

// One power signal for the "stability" block.
struct StabilityInput {
  std::string name;  // "HPP", "WPP", ...
  Series p_mw;
  double rating_mw = 0.0;
};
// Each signal's amplitude floor is floor_fraction × its rating (params.amplitude_floor is ignored).
nlohmann::json StabilitySummary(const std::vector<StabilityInput>& signals, double last_event_t_s,
                                StabilityParams params = {}, double floor_fraction = 0.01);

// Writes `j` to path (pretty printed); throws std::runtime_error on failure.
void WriteJson(const std::string& path, const nlohmann::json& j);

}  // namespace hpp
