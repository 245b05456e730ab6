#include "launch/live_view.h"

#include <httplib.h>
#include <sys/socket.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "bus/bus_stats.h"
#include "host/record_shard.h"
#include "launch/node_stats.h"
#include "launch/view_assets.h"

namespace hpp {

namespace fs = std::filesystem;

struct LiveView::Tails {
  std::map<std::string, std::unique_ptr<ShardTail>> by_path;
  std::map<std::string, bool> reported;  // paths whose read error was logged
  int polls = 0;
};

namespace {

// The nodes' input latency per link class (--link-stats files beside the shards, renewed about
// every wall second by each node), merged bin by bin as the summary merges the stats files.
// A file that cannot be read or parsed is left out of this round (it is replaced atomically, so
// that means a node that has not written one yet); its error is logged once.
std::map<std::string, LinkClassStats> ReadLinkStats(const std::string& shard_dir, std::map<std::string, bool>& reported) {
  BusStats all;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(shard_dir, ec)) {
    if (!e.path().filename().string().ends_with(".links.json")) continue;
    try {
      std::ifstream f(e.path());
      const nlohmann::json links = nlohmann::json::parse(f);
      all.Merge(BusStatsFromJson({{"topics", nlohmann::json::object()}, {"links", links}}));
    } catch (const std::exception& ex) {
      if (!reported[e.path().string()]) spdlog::warn("live view: {}: {}", e.path().string(), ex.what());
      reported[e.path().string()] = true;
    }
  }
  return all.links;
}

}  // namespace

LiveView::LiveView(LiveState& state, int port, bool live, bool try_following_ports)
    : state_(state), live_(live), server_(std::make_unique<httplib::Server>()), tails_(std::make_unique<Tails>()) {
  AddRoutes();
  Listen(port, try_following_ports);
}

void LiveView::AddRoutes() {
  httplib::Server& s = *server_;
  // httplib's default sets SO_REUSEPORT, with which a second server binds a port already in use
  // (and the kernel shares the connections between the two): SO_REUSEADDR only, so a busy port
  // is refused.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  for (const ViewAsset& a : ViewAssets()) {
    std::string path = "/";
    if (a.name != "index.html") path.append(a.name);
    const std::string body(a.text), type(a.content_type);
    s.Get(path, [body, type](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_content(body, type.c_str());
    });
  }
  s.Get("/api/meta", [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::json j = state_.Meta();
    j["live"] = live_;
    res.set_content(j.dump(), "application/json");
  });
  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    LiveState::Cursor c;
    if (live_) state_.SetWallSeconds(WallSeconds());
    res.set_content(state_.Delta(c).dump(), "application/json");
  });
  s.Get("/api/assets", [this](const httplib::Request& req, httplib::Response& res) {
    double t = state_.sim_time_s();
    if (req.has_param("t")) {
      try {
        t = std::stod(req.get_param_value("t"));
      } catch (const std::exception&) {
        res.status = 400;
        res.set_content("t: a number of seconds expected\n", "text/plain");
        return;
      }
    }
    res.set_content(state_.AssetsAt(t).dump(), "application/json");
  });
  s.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    auto cursor = std::make_shared<LiveState::Cursor>();
    auto first = std::make_shared<bool>(true);
    res.set_header("Cache-Control", "no-store");
    ++open_streams_;
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, cursor, first](std::size_t, httplib::DataSink& sink) {
          bool stopping = false;
          {
            std::unique_lock lock(mutex_);
            if (!*first) cv_.wait_for(lock, kUpdatePeriod, [this] { return stopping_; });
            stopping = stopping_;
          }
          *first = false;
          if (live_) state_.SetWallSeconds(WallSeconds());
          nlohmann::json d = state_.Delta(*cursor);
          d["live"] = live_;
          if (stopping) d["closing"] = true;
          const std::string msg = "data: " + d.dump() + "\n\n";
          if (!sink.write(msg.data(), msg.size())) return false;
          if (stopping) sink.done();
          return true;
        },
        [this](bool) { --open_streams_; });
  });
}

void LiveView::Listen(int port, bool try_following_ports) {
  httplib::Server& s = *server_;
  bool bound = false;
  if (port == 0) {
    port_ = s.bind_to_any_port("127.0.0.1");
    bound = port_ > 0;
  } else {
    for (int p = port; p < port + (try_following_ports ? 20 : 1) && !bound; ++p) {
      if (s.bind_to_port("127.0.0.1", p)) {
        port_ = p;
        bound = true;
      }
    }
  }
  if (!bound) {
    throw std::runtime_error("live view: cannot listen on 127.0.0.1:" + std::to_string(port) +
                             (try_following_ports ? " (nor the 19 ports after it)" : "") +
                             " (in use? give another port, or 0 for any free one)");
  }
  listener_ = std::thread([this] { server_->listen_after_bind(); });
}

LiveView::~LiveView() {
  EndOfRun();
  // Give open pages the last update (the summary) before the streams close.
  const auto deadline = std::chrono::steady_clock::now() + 2 * kUpdatePeriod;
  while (open_streams_ > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the closing message goes out
  server_->stop();
  if (listener_.joinable()) listener_.join();
}

std::string LiveView::url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/"; }

double LiveView::WallSeconds() const {
  if (finished_) return final_wall_s_.load();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void LiveView::TailShards(const std::string& shard_dir) {
  tailer_ = std::thread([this, shard_dir] { TailLoop(shard_dir); });
}

void LiveView::PollShardsOnce(const std::string& shard_dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(shard_dir, ec)) {
    if (e.path().extension() != ".shard") continue;
    auto& tail = tails_->by_path[e.path().string()];
    if (!tail) tail = std::make_unique<ShardTail>(e.path().string());
  }
  bool restarted = false;
  for (auto& [path, tail] : tails_->by_path) {
    const ShardTail::Poll p = tail->Read(state_);
    restarted = restarted || p.restarted;
    if (!p.result.error.empty() && !tails_->reported[path]) {
      spdlog::warn("live view: {}", p.result.error);
      tails_->reported[path] = true;
    }
  }
  if (restarted) {
    // A lockstep replay: the run starts again from 0 with new shards. Start the view over too.
    state_.Reset();
    tails_->by_path.clear();
  }
  if (tails_->polls++ % kLinkPollEvery == 0) {
    const auto links = ReadLinkStats(shard_dir, tails_->reported);
    if (!links.empty()) state_.SetLinkLatency(LatencyTable(links));
  }
}

void LiveView::TailLoop(std::string shard_dir) {
  std::unique_lock lock(mutex_);
  while (!finished_) {
    lock.unlock();
    PollShardsOnce(shard_dir);
    lock.lock();
    cv_.wait_for(lock, kTailPeriod, [this] { return finished_.load(); });
  }
  lock.unlock();
  PollShardsOnce(shard_dir);  // what the nodes wrote last
}

void LiveView::EndOfRun() {
  {
    std::lock_guard lock(mutex_);
    if (!finished_) {
      final_wall_s_ = WallSeconds();
      finished_ = true;
    }
  }
  cv_.notify_all();
  if (tailer_.joinable()) tailer_.join();
  if (live_) {
    state_.FlushPending();
    state_.SetWallSeconds(final_wall_s_.load());
  }
}

void LiveView::Finish(nlohmann::json summary) {
  EndOfRun();
  if (!summary.is_null()) state_.SetSummary(std::move(summary));
}

}  // namespace hpp
