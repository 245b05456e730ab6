// hpp_merge: completes the record of a run split over hosts (hpp_launch --run-id ID --nodes ...).
// Every host's launcher leaves the shards of its own nodes in its run folder; copy the other
// hosts' run folders to the host that ran the grid and run
//   hpp_merge GRID_RUN_DIR OTHER_RUN_DIR...
// It reads the shards of all folders into GRID_RUN_DIR's record, merges every node's statistics
// (logs/<node>.stats.json of whichever folder has it) and rewrites GRID_RUN_DIR/summary.json: the
// record's metrics and completeness from all shards, the launcher's own entries kept.
// Exit codes: 0 complete record, 2 bad input, 4 the record is incomplete (summary.json says what
// misses, "shards_elsewhere" the nodes whose shard was in no folder).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "core/scenario/scenario.h"
#include "launch/node_selection.h"
#include "launch/node_stats.h"
#include "launch/record_merge.h"
#include "launch/run_folder.h"
#include "launch/run_summary.h"

namespace fs = std::filesystem;

namespace {

// Each node's statistics file: the first folder that has it (the grid's folder first).
std::vector<std::pair<std::string, std::string>> StatsFiles(const std::vector<std::string>& nodes,
                                                            const std::vector<std::string>& log_dirs) {
  std::vector<std::pair<std::string, std::string>> stats;
  for (const auto& n : nodes) {
    std::string path = log_dirs.front() + "/" + n + ".stats.json";
    for (const auto& d : log_dirs) {
      if (fs::exists(d + "/" + n + ".stats.json")) {
        path = d + "/" + n + ".stats.json";
        break;
      }
    }
    stats.emplace_back(n, path);
  }
  return stats;
}

// What the other launchers did with their own nodes (processes, kills, restarts, faults), and
// their failures by folder.
void AddOtherLaunchers(const std::vector<std::string>& others, nlohmann::json& summary) {
  for (const auto& o : others) {
    std::ifstream in(o + "/summary.json");
    if (!in) {
      spdlog::warn("{}/summary.json missing: that launcher's processes and faults are not listed", o);
      continue;
    }
    const nlohmann::json theirs = nlohmann::json::parse(in);
    for (const char* key : {"processes", "process_faults_executed", "shutdown_aborts", "unplanned_faults",
                            "stopped_after_end"}) {
      if (!theirs.contains(key) || !theirs[key].is_array()) continue;
      if (!summary.contains(key) || !summary[key].is_array()) summary[key] = nlohmann::json::array();
      for (const auto& e : theirs[key]) summary[key].push_back(e);
    }
    if (theirs.contains("failure")) summary["failure_elsewhere"][o] = theirs["failure"];
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Merge the record shards and node statistics of a run split over hosts into the grid host's run "
               "folder (record/, summary.json).",
               "hpp_merge"};
  std::string run_dir;
  std::vector<std::string> others;
  app.add_option("run_dir", run_dir, "run folder of the launcher that ran the grid (hpp_launch --nodes with grid)")
      ->required()
      ->check(CLI::ExistingDirectory);
  bool no_plots = false;
  app.add_flag("--no-plots", no_plots, "do not draw the PNG plots (launch/plot_run.py, as hpp_launch does)");
  app.add_option("other_run_dirs", others, "run folders of the other hosts' launchers (copied here)")
      ->check(CLI::ExistingDirectory);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_pattern("[%H:%M:%S.%e] [hpp_merge] [%l] %v");
  try {
    const hpp::Scenario sc = hpp::LoadScenario(run_dir + "/scenario.resolved.yaml", {});
    nlohmann::json old = nlohmann::json::object();
    if (std::ifstream in(run_dir + "/summary.json"); in) old = nlohmann::json::parse(in);
    if (old.contains("split") && !old["split"]["nodes_here"].empty()) {
      const auto here = old["split"]["nodes_here"].get<std::vector<std::string>>();
      if (std::find(here.begin(), here.end(), "grid") == here.end()) {
        throw hpp::ConfigError(run_dir + "/summary.json: this launcher did not run the grid; give the grid's run "
                               "folder first");
      }
    }
    std::vector<std::string> shard_dirs = {run_dir + "/record/shards"}, extra, log_dirs = {run_dir + "/logs"};
    for (const auto& o : others) {
      if (fs::equivalent(o, run_dir)) throw hpp::ConfigError(o + ": the grid's run folder itself");
      extra.push_back(o + "/record/shards");
      log_dirs.push_back(o + "/logs");
    }
    shard_dirs.insert(shard_dirs.end(), extra.begin(), extra.end());
    const std::vector<std::string> nodes = hpp::LauncherNodeNames(sc);
    const std::vector<std::string> missing = hpp::NodesWithoutShard(nodes, shard_dirs);
    nlohmann::json summary = hpp::MergeRecordShards(sc, run_dir, extra);
    hpp::AddToSummary(summary, hpp::MergeNodeStatsFiles(StatsFiles(nodes, log_dirs)));
    for (auto it = old.begin(); it != old.end(); ++it) {
      if (!summary.contains(it.key())) summary[it.key()] = it.value();
    }
    AddOtherLaunchers(others, summary);
    summary["shards_elsewhere"] = missing;
    summary["merged_from"] = others;
    // A launcher that failed (its own nodes) makes the run fail, whatever the shards hold.
    if (old.contains("failure") || summary.contains("failure_elsewhere")) summary["complete"] = false;
    hpp::WriteJson(run_dir + "/summary.json", summary);
    const bool complete = summary.value("complete", false);
    if (!no_plots) hpp::DrawRunPlots(run_dir, "hpp_merge");
    std::printf("hpp_merge: %s: record %s (%zu folder(s), nodes without a shard: %zu)\n", run_dir.c_str(),
                complete ? "complete" : "INCOMPLETE", 1 + others.size(), missing.size());
    return complete ? 0 : 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_merge: %s\n", e.what());
    return 2;
  }
}
