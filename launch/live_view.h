#pragma once
// The live view of a run (issue #14): an HTTP server on 127.0.0.1 (cpp-httplib, Debian's
// libcpp-httplib-dev) that serves one page (launch/view_page/, embedded in the executable at
// build time: no CDN, works offline) and a Server-Sent Events stream of a LiveState
// (launch/live_state.h), a few updates a second whatever the speed of the run.
//
//   GET /                 the page (index.html, app.js, style.css)
//   GET /api/meta         the run's description (LiveState::Meta) and whether it is live
//   GET /api/state        everything so far in one answer (LiveState::Delta from a fresh cursor)
//   GET /api/events       SSE: one "data: {json}" message per update period, each with what is
//                         new since the previous one (the first holds everything so far)
//   GET /api/assets?t=S   the asset table at simulated time S (the replay's time slider)
//
// hpp_launch --view feeds the state in process from the bus (beside the recorder) or, over
// DDS, by tailing the node record shards (TailShards: one thread, every kTailPeriod), so no node
// process does any extra work for the view; the per-link latency comes from the small JSON
// files each node renews about once a wall second beside its shard (--link-stats), read every
// kLinkPollEvery tail periods. hpp_view serves a finished run folder (latency: its summary).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "launch/live_state.h"

namespace httplib {
class Server;
}

namespace hpp {

class LiveView {
 public:
  static constexpr int kDefaultPort = 8765;
  static constexpr auto kUpdatePeriod = std::chrono::milliseconds(200);
  static constexpr auto kTailPeriod = std::chrono::milliseconds(200);
  static constexpr int kLinkPollEvery = 5;  // tail periods between reads of the nodes' link stats

  // Serves `state` on 127.0.0.1:`port` (0: a free port the kernel picks). With
  // `try_following_ports` a busy port is followed by the next ones (up to 20). `live`: the page
  // follows a run in progress; otherwise it is a replay with a time slider. Throws
  // std::runtime_error naming the port when it cannot listen.
  LiveView(LiveState& state, int port, bool live, bool try_following_ports = false);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  int port() const { return port_; }
  std::string url() const;

  // Over DDS: reads the record shards in `shard_dir` as the nodes write them, until Finish.
  void TailShards(const std::string& shard_dir);
  // The nodes ended: reads the shards a last time (before the launcher merges and removes them),
  // stops tailing and freezes the wall clock. Idempotent.
  void EndOfRun();
  // Hands the run's summary to the pages (they keep showing the run after the server is gone).
  void Finish(nlohmann::json summary);

 private:
  // The page's files and the /api routes (meta, state, assets, the event stream).
  void AddRoutes();
  // Binds 127.0.0.1:port (0: any free port; or the next 19 ports when asked) and starts the
  // listener thread; throws naming the port when none is free.
  void Listen(int port, bool try_following_ports);
  void TailLoop(std::string shard_dir);
  void PollShardsOnce(const std::string& shard_dir);
  double WallSeconds() const;

  LiveState& state_;
  const bool live_;
  int port_ = 0;
  std::unique_ptr<httplib::Server> server_;
  std::thread listener_;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();

  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;   // the server is going down: streams end
  std::atomic<bool> finished_{false};  // the run ended (no more wall time, no more tailing)
  std::atomic<double> final_wall_s_{0.0};
  std::atomic<int> open_streams_{0};

  struct Tails;
  std::unique_ptr<Tails> tails_;
  std::thread tailer_;
};

}  // namespace hpp
