#pragma once
// What the live view (launch/live_view.h) shows of a run, kept from the samples the producers
// send. LiveState is a RecordSink like the recorder: in process the bus hands it every sample
// (beside the recorder), over DDS the launcher feeds it from the node record shards as they grow
// (host/record_shard.h ShardTail), and hpp_view feeds it from a finished run's record files.
//
// It keeps, per series, one point per display step (display_dt_s of simulated time, 0.1 s by
// default): of every (topic, key) only the first sample in each step is looked at beyond its
// stamp, so the cost per sample is a hash lookup; the page never needs more than that.
//   f           grid frequency (of the first key the grid frequency topic shows)
//   hpp_p       HPP PoC power (meter 0)            hpp_ref  HPPC reference r (diagnostics 0)
//   hpp_est     HPPC FROB estimate                 hpp_truth  sum of every asset's P_d
//   <plant>_p   plant PoC power (meter 1..3)       <plant>_ref  plant reference r (diagnostics)
//   <plant>_est plant FROB estimate                <plant>_truth  sum of its assets' P_d
// The ground-truth sums are added up per display step over the samples with the same stamp,
// and emitted once every asset of the plant gave its sample (or 2 s of simulated time later,
// for assets that are dead), so samples read out of order from the shards sum correctly.
// Per asset it keeps the latest measurement (and a history for replays at a coarser step).
//
// Thread safety: Record and Reset must come from one thread (the in-process scheduler, or the
// launcher's shard tailer); the other members may be called from others (the HTTP server's
// threads). Only the first sample of a display step takes the mutex that guards the state; the
// others cost a table lookup (and, for asset measurements, an atomic store of the stamp).

#include <atomic>
#include <cstdint>
#include <memory>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "bus/record_sink.h"
#include "core/scenario/scenario.h"

namespace hpp {

class LiveState final : public RecordSink {
 public:
  explicit LiveState(const Scenario& sc, double display_dt_s = 0.1);

  void Record(std::type_index type, const void* sample, std::int64_t wall_ns) override;
  // Emits the ground-truth steps still waiting for assets (the end of a run or of a replay load).
  void FlushPending();
  // Forgets every sample (a lockstep replay runs the scenario again from 0); markers stay.
  void Reset();
  // The run's summary.json, shown as the verdicts at the end.
  void SetSummary(nlohmann::json summary);
  // A marker the scenario does not list (e.g. an unplanned fault seen by the launcher).
  void AddMarker(double t_s, const std::string& text);
  // Wall seconds since the run started (for the real-time factor); hpp_view sets the run's.
  void SetWallSeconds(double wall_s);
  // The per-link-class latency table (launch/node_stats.h LatencyTable) of the nodes' inputs so
  // far; a page gets it again whenever it changed.
  void SetLinkLatency(nlohmann::json table);

  // The static description of the run: plants, assets, thresholds, scenario events.
  nlohmann::json Meta() const;

  // Where one page is in the stream of updates.
  struct Cursor {
    std::uint64_t generation = 0;
    std::vector<std::size_t> next;  // per series: the first point not sent yet
    std::size_t markers = 0;
    bool summary_sent = false;
    std::uint64_t links_version = 0;
  };
  // Everything new since `cursor` (a fresh cursor gets everything), the progress and the latest
  // asset rows; advances the cursor. After a Reset the answer has "reset": true and starts over.
  nlohmann::json Delta(Cursor& cursor) const;
  // The asset rows as they were at simulated time t_s (replay; history at the coarser step).
  nlohmann::json AssetsAt(double t_s) const;

  double sim_time_s() const;
  std::uint64_t samples_seen() const;

  static const std::vector<std::string>& SeriesNames();

 private:
  struct Series {
    std::vector<double> t, v;
  };
  struct AssetRow {
    std::int64_t stamp_ns = -1;  // of the measurement this row holds
    double p = 0, p_avail = 0, p_min = 0, soc = 0, p_set = 0;
    int status = 0;
    std::int64_t wall_send_ns = 0;
  };
  struct AssetLive {
    std::uint32_t id = 0;
    int plant = 0;             // 0 WPP, 1 SPP, 2 ESS
    bool battery = false;
    AssetRow latest;
    double p_d = 0;
    bool malfunction = false;
    std::vector<AssetRow> history;    // one row per history step
    std::int64_t history_bucket = -1;
  };
  struct TruthStep {
    double sum[3] = {0, 0, 0};
    int count[3] = {0, 0, 0};
  };

  // True for the first sample of (tag, id) in a new display step of stamp `ns`.
  bool NewStep(int tag, std::uint32_t id, std::int64_t ns);
  void Add(std::size_t series, std::int64_t ns, double v);
  void FlushTruth(bool all);
  nlohmann::json AssetRows(const std::vector<const AssetRow*>& rows, double now_s, bool live) const;

  const Scenario sc_;  // a copy: the launcher replaces its own on a lockstep replay
  const std::int64_t dt_ns_;
  std::int64_t history_dt_ns_;
  std::vector<int> plant_asset_count_;  // per plant id 0..2
  std::optional<std::uint32_t> frequency_key_;  // the key of the grid frequency samples traced

  mutable std::mutex mutex_;
  std::uint64_t generation_ = 0;
  std::vector<Series> series_;
  // Ids below kIdSlots (every id of the scheme in scenario.h) index flat tables.
  static constexpr std::uint32_t kIdSlots = 4096;
  static constexpr int kTags = 6;
  std::vector<std::int64_t> last_step_;  // [tag * kIdSlots + id]: display step of the last sample looked at
  std::vector<std::int32_t> asset_slot_; // [id]: index in assets_, -1 for no asset
  std::unique_ptr<std::atomic<std::int64_t>[]> last_stamp_ns_;  // per asset: its newest measurement's stamp
  std::vector<AssetLive> assets_;        // in id order
  std::map<std::int64_t, TruthStep> truth_;                    // display step -> sums so far
  std::int64_t sim_now_ns_ = 0;              // newest display step of the frequency (guarded)
  std::atomic<std::int64_t> clock_ns_{0};    // newest frequency sample: the page's clock
  std::atomic<std::uint64_t> samples_{0};
  double wall_s_ = 0.0;
  std::vector<nlohmann::json> markers_;
  std::optional<nlohmann::json> summary_;
  nlohmann::json links_;              // guarded
  std::uint64_t links_version_ = 0;   // guarded; 0: no table yet
};

}  // namespace hpp
