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

#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.h"
#include "launch/recorder.h"

namespace hpp {

// The recorder's data must be sorted (Recorder::SortAll or Write).
// With metrics = false only the record's completeness is summarised.
nlohmann::json ComputeSummary(const Scenario& scenario, const Recorder& recorder, const RecordManifest& manifest,
                              bool metrics = true);

// Writes `j` to path (pretty printed); throws std::runtime_error on failure.
void WriteJson(const std::string& path, const nlohmann::json& j);

}  // namespace hpp
