#pragma once
// The whole HPP in one process over the in-process bus (SPEC R-P2): the same node objects as the
// node executables, ticked by one deterministic scheduler, with the same recorder. With the same
// scenario and seed the record equals the multi-process lockstep run's, wall_* columns aside.

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.h"
#include "launch/recorder.h"

namespace hpp {

struct InProcessRunResult {
  RecordManifest manifest;
  nlohmann::json summary;
  std::int64_t node_ticks = 0;
  int stopped_by_signal = 0;  // a stop request (bus/stop_signal.h) ended the run early
};

// Runs the scenario, writes DIR/record/*.csv and DIR/summary.json. `progress(sim_t_s)` is called
// every 10 s of simulated time (may be empty). A stop request ends the run before the next
// tick round; the record then holds every tick run so far (and says it is incomplete).
// With a `tap` (the live view, launch/live_state.h), every recorded sample also goes there.
InProcessRunResult RunInProcess(const Scenario& scenario, const std::string& out_dir,
                                const std::function<void(double)>& progress = {}, RecordSink* tap = nullptr);

}  // namespace hpp
