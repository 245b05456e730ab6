// hpp_view: serves the live view's page (launch/live_view.h) over a finished run folder, with a
// time slider: the same charts, asset table, event markers and verdicts as hpp_launch --view.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "bus/stop_signal.h"
#include "core/scenario/scenario.h"
#include "launch/live_view.h"
#include "launch/view_replay.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"Serve the live view's page over a finished run folder (replay with a time slider) on 127.0.0.1.",
               "hpp_view"};
  std::string run_dir;
  std::optional<int> port;
  bool once = false;
  app.add_option("run_dir", run_dir, "run folder written by hpp_launch (scenario.resolved.yaml, record/, summary.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--port", port,
                 "TCP port on 127.0.0.1 (default " + std::to_string(hpp::LiveView::kDefaultPort) +
                     ", or the next free one; 0: any free port)")
      ->check(CLI::Range(0, 65535));
  app.add_flag("--check", once, "load the run folder, print what it holds and exit (no server)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_pattern("[%H:%M:%S.%e] [hpp_view] [%l] %v");
  const std::string scenario_file = run_dir + "/scenario.resolved.yaml";
  std::optional<hpp::Scenario> sc;
  try {
    if (!fs::exists(scenario_file)) throw std::runtime_error(scenario_file + ": missing (not a run folder?)");
    sc.emplace(hpp::LoadScenario(scenario_file));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_view: %s\n", e.what());
    return 2;
  }
  hpp::LiveState state(*sc);
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const hpp::ReplayLoad load = hpp::LoadRunIntoState(run_dir, state);
    for (const auto& n : load.notes) spdlog::warn("{}", n);
    spdlog::info("{} samples read in {:.1f} s, up to sim {:.1f} s", load.rows,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), state.sim_time_s());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_view: %s\n", e.what());
    return 2;
  }
  if (once) return 0;
  try {
    hpp::InstallStopSignalHandlers();
    hpp::LiveView view(state, port.value_or(hpp::LiveView::kDefaultPort), false, !port.has_value());
    std::printf("hpp_view: %s serves %s (Ctrl-C ends)\n", view.url().c_str(), run_dir.c_str());
    std::fflush(stdout);
    while (!hpp::StopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_view: %s\n", e.what());
    return 2;
  }
  return 0;
}
