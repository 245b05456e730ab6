#pragma once
// hpp_view's input: a finished run folder (scenario.resolved.yaml, record/<topic>.csv[.gz],
// summary.json) read into a LiveState, so the replay page shows what the live one showed.

#include <string>

#include "launch/live_state.h"

namespace hpp {

struct ReplayLoad {
  std::uint64_t rows = 0;
  std::vector<std::string> notes;  // files that were missing or damaged (the rest is shown)
};

// Feeds the record files of `run_dir` to `state` (every sample, in stamp order per topic) and
// its summary.json. Throws std::runtime_error naming the file when the record holds nothing usable.
ReplayLoad LoadRunIntoState(const std::string& run_dir, LiveState& state);

}  // namespace hpp
