// hpp_recorder: subscribes to every topic of a run and writes the record (CSV per topic),
// its completeness check and summary.json. Stops when every expected sample has arrived, or on
// SIGTERM/SIGINT (then the record is written as it is and marked incomplete if samples miss).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "bus/lifecycle.h"
#include "dds/dds_bus.h"
#include "dds/domain_id.h"
#include "host/topology.h"
#include "launch/process_supervisor.h"
#include "launch/recorder.h"
#include "launch/run_summary.h"

int main(int argc, char** argv) {
  CLI::App app{"Run recorder: subscribes to every topic and writes the run record and summary.json.", "hpp_recorder"};
  std::string scenario_path, out_dir;
  std::vector<std::string> overrides;
  std::optional<int> domain;
  std::string partition;
  app.add_option("--scenario", scenario_path, "scenario YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override a scenario value (repeatable)");
  app.add_option("--out", out_dir, "run folder")->required();
  app.add_option("--domain", domain, "DDS domain id 0..232");
  app.add_option("--partition", partition, "DDS partition of the run");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_pattern("[%H:%M:%S.%e] [hpp_recorder] [%l] %v");
  using namespace std::chrono_literals;
  hpp::InstallStopSignalHandlers();
  try {
    const hpp::Scenario sc = hpp::LoadScenario(scenario_path, overrides);
    hpp::DdsBusOptions opts;
    opts.domain_id = hpp::ResolveDomainId(domain);
    opts.participant_name = "hpp_recorder";
    if (!partition.empty()) opts.partitions.push_back(partition);
    hpp::DdsBus bus(hpp::MakeBusConfig(sc), opts);
    hpp::Recorder rec(sc, bus);
    hpp::LifecycleMember member(bus, hpp::kRecorderNodeId, "recorder");
    if (!bus.WaitForMatched(60s)) {
      spdlog::error("discovery incomplete after 60 s");
      return 3;
    }
    member.AnnounceReady();
    if (!member.WaitForStart(180s)) return 3;
    // The full completeness check sorts every sample: run it only when the count says it can
    // succeed, and at most once a second.
    auto last_check = std::chrono::steady_clock::now() - 1s;
    while (!hpp::StopRequested()) {
      std::this_thread::sleep_for(20ms);
      rec.Drain();
      if (std::chrono::steady_clock::now() - last_check >= 1s && rec.MayBeComplete()) {
        last_check = std::chrono::steady_clock::now();
        if (rec.HasEverything()) break;
      }
    }
    if (hpp::StopRequested()) {
      // Give samples in flight a moment, then write what there is.
      for (int i = 0; i < 25; ++i) {
        std::this_thread::sleep_for(40ms);
        rec.Drain();
      }
    }
    const hpp::RecordManifest manifest = rec.Write(out_dir);
    nlohmann::json summary;
    try {
      summary = hpp::ComputeSummary(sc, rec, manifest);
    } catch (const std::exception& e) {
      // An incomplete record may not hold what a metric needs: keep the manifest, say why.
      summary = hpp::ComputeSummary(sc, rec, manifest, /*metrics=*/false);
      summary["metrics_error"] = e.what();
    }
    hpp::WriteJson(out_dir + "/summary.json", summary);
    spdlog::info("{} samples written, complete: {}, lost: {}", rec.total_samples(), manifest.complete,
                 manifest.lost_samples);
    member.AnnounceDone(manifest.complete ? "" : "incomplete");
    bus.WaitForAcknowledgments(5s);  // DONE must reach the master before the participant goes
    return 0;
  } catch (const hpp::ConfigError& e) {
    std::fprintf(stderr, "hpp_recorder: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_recorder: %s\n", e.what());
    return 3;
  }
}
