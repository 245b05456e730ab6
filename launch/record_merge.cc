#include "launch/record_merge.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <set>

#include <spdlog/spdlog.h>

#include "host/record_shard.h"
#include "launch/recorder.h"
#include "launch/run_summary.h"

namespace fs = std::filesystem;

namespace hpp {

nlohmann::json MergeRecordShards(const Scenario& scenario, const std::string& out_dir,
                                 const std::vector<std::string>& extra_shard_dirs) {
  const fs::path own_dir = fs::path(out_dir) / "record" / "shards";
  std::vector<fs::path> dirs = {own_dir};
  for (const auto& d : extra_shard_dirs) dirs.emplace_back(d);
  const auto started = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  Recorder rec(scenario);
  nlohmann::json shards = nlohmann::json::array();
  std::set<std::string> seen;
  std::size_t read = 0;
  bool shard_trouble = false;
  for (const auto& dir : dirs) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".shard") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      if (!seen.insert(f.filename().string()).second) {
        spdlog::warn("record shard {}: a shard of that name was read already, skipped", f.string());
        continue;
      }
      const ShardReadResult r = ReadShard(f.string(), rec);
      ++read;
      nlohmann::json j = {{"file", f.filename().string()}, {"samples", r.samples}, {"truncated_bytes", r.truncated_bytes}};
      if (dir != own_dir) j["dir"] = dir.string();
      if (!r.error.empty()) j["error"] = r.error;
      if (!r.error.empty() || r.truncated_bytes > 0) {
        shard_trouble = true;
        spdlog::warn("record shard {}: {} samples{}{}", f.string(), r.samples,
                     r.truncated_bytes ? ", truncated last entry (" + std::to_string(r.truncated_bytes) + " bytes)" : "",
                     r.error.empty() ? "" : ", " + r.error);
      }
      shards.push_back(j);
    }
  }
  const double read_s = since(started);
  const RecordManifest manifest = rec.Write(out_dir);
  const auto summarize_started = std::chrono::steady_clock::now();
  nlohmann::json summary = SummarizeRecord(scenario, rec, manifest);
  spdlog::info("record: shards read in {:.2f} s, sorted and written in {:.2f} s, metrics in {:.2f} s", read_s,
               manifest.write_wall_s, since(summarize_started));
  summary["record_shards"] = shards;
  std::error_code ec;
  if (!shard_trouble && manifest.complete) fs::remove_all(own_dir, ec);  // the CSVs hold it all now
  spdlog::info("record: {} samples from {} shard(s), complete: {}, lost: {}", rec.total_samples(), read,
               manifest.complete, manifest.lost_samples);
  return summary;
}

std::vector<std::string> NodesWithoutShard(const std::vector<std::string>& nodes,
                                           const std::vector<std::string>& shard_dirs) {
  std::vector<std::string> out;
  for (const auto& n : nodes) {
    const bool found = std::any_of(shard_dirs.begin(), shard_dirs.end(), [&](const std::string& d) {
      std::error_code ec;
      return fs::exists(fs::path(d) / (n + ".shard"), ec);
    });
    if (!found) out.push_back(n);
  }
  return out;
}

}  // namespace hpp
