#include "bus/lifecycle.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "bus/stop_signal.h"

namespace hpp {
namespace {

// Waits end at least once per wall second, so that a stop request (bus/stop_signal.h) is seen.
std::chrono::steady_clock::time_point StopAwareDeadline(std::chrono::steady_clock::time_point deadline) {
  return std::min(deadline, std::chrono::steady_clock::now() + std::chrono::seconds(1));
}

EndpointOptions LifecycleOptions(int min_matched) {
  EndpointOptions o;
  o.qos_profile = "hpp_lifecycle";
  o.min_matched = min_matched;
  return o;
}

}  // namespace

LifecycleMember::LifecycleMember(Bus& bus, std::uint32_t node_id, std::string node_name, bool hear_peers)
    : bus_(bus),
      id_(node_id),
      name_(std::move(node_name)),
      writer_(bus.CreateWriter<msg::Lifecycle>(kTopicLifecycleUp, LifecycleOptions(1))),
      reader_(bus.CreateReader<msg::Lifecycle>(kTopicLifecycleDown, "clock", LifecycleOptions(1))) {
  if (hear_peers) peers_ = bus.CreateReader<msg::Lifecycle>(kTopicLifecycleUp, "clock", LifecycleOptions(0));
}

void LifecycleMember::Drain() {
  for (const auto& m : reader_->TakeArrivedRaw()) Sort(m);
  if (peers_) {
    for (const auto& m : peers_->TakeArrivedRaw()) Sort(m);
  }
}

void LifecycleMember::Send(msg::LifecycleKind kind, const std::string& text, SimTime stamp) {
  msg::Lifecycle m;
  m.id(id_);
  m.kind(kind);
  m.node_name(name_);
  m.text(text);
  writer_.Write(m, stamp);
}

void LifecycleMember::Sort(const msg::Lifecycle& m) {
  if (m.kind() == msg::LIFECYCLE_START) {
    run_end_ = SimTime::FromNanoseconds(m.run_end_ns());
    start_wall_ns_ = m.wall_send_ns();
  }
  if (m.kind() == msg::LIFECYCLE_READY && m.text() == "rejoin") rejoins_.emplace(m.id(), m.stamp_ns());
}

void LifecycleMember::AnnounceRejoin(SimTime restart_at) { Send(msg::LIFECYCLE_READY, "rejoin", restart_at); }

bool LifecycleMember::WaitForRejoin(std::uint32_t node_id, SimTime restart_at, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint64_t seen = bus_.signal().count();
  if (!peers_) {
    spdlog::error("lifecycle: '{}' waits for a rejoin but was built without hear_peers", name_);
    return false;
  }
  while (true) {
    Drain();
    if (rejoins_.count({node_id, restart_at.ns()})) return true;
    if (StopRequested()) return false;
    if (std::chrono::steady_clock::now() >= deadline) {
      spdlog::error("lifecycle: node {} did not rejoin (restart at {}) within {} ms", node_id, restart_at.ToString(),
                    timeout.count());
      return false;
    }
    seen = bus_.signal().WaitChange(seen, StopAwareDeadline(deadline));
  }
}

void LifecycleMember::AnnounceReady() { Send(msg::LIFECYCLE_READY, ""); }
void LifecycleMember::AnnounceDone(const std::string& text) { Send(msg::LIFECYCLE_DONE, text); }

std::optional<SimTime> LifecycleMember::WaitForStart(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint64_t seen = bus_.signal().count();
  while (true) {
    Drain();
    if (run_end_) return run_end_;
    if (StopRequested()) return std::nullopt;
    if (std::chrono::steady_clock::now() >= deadline) {
      spdlog::error("lifecycle: node '{}' ({}) got no START within {} ms", name_, id_, timeout.count());
      return std::nullopt;
    }
    seen = bus_.signal().WaitChange(seen, StopAwareDeadline(deadline));
  }
}

LifecycleMaster::LifecycleMaster(Bus& bus, std::uint32_t master_id)
    : bus_(bus),
      id_(master_id),
      writer_(bus.CreateWriter<msg::Lifecycle>(kTopicLifecycleDown, LifecycleOptions(0))),
      reader_(bus.CreateReader<msg::Lifecycle>(kTopicLifecycleUp, "clock", LifecycleOptions(0))) {}

bool LifecycleMaster::WaitFor(const std::vector<std::uint32_t>& ids, bool done,
                              std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint64_t seen = bus_.signal().count();
  while (true) {
    for (const auto& m : reader_->TakeArrivedRaw()) {
      if (m.id() == id_) continue;
      if (m.kind() == msg::LIFECYCLE_READY) ready_.insert(m.id());
      if (m.kind() == msg::LIFECYCLE_DONE) {
        ready_.insert(m.id());
        done_.insert(m.id());
      }
    }
    const auto& have = done ? done_ : ready_;
    std::vector<std::uint32_t> missing;
    for (auto id : ids) {
      if (!have.count(id)) missing.push_back(id);
    }
    if (missing.empty()) return true;
    if (StopRequested()) return false;
    if (std::chrono::steady_clock::now() >= deadline) {
      std::string list;
      for (auto id : missing) list += (list.empty() ? "" : ", ") + std::to_string(id);
      spdlog::error("lifecycle: no {} from node(s) {} within {} ms", done ? "DONE" : "READY", list,
                    timeout.count());
      return false;
    }
    seen = bus_.signal().WaitChange(seen, StopAwareDeadline(deadline));
  }
}

bool LifecycleMaster::WaitForReady(const std::vector<std::uint32_t>& ids, std::chrono::milliseconds timeout) {
  return WaitFor(ids, false, timeout);
}

bool LifecycleMaster::WaitForDone(const std::vector<std::uint32_t>& ids, std::chrono::milliseconds timeout) {
  return WaitFor(ids, true, timeout);
}

void LifecycleMaster::Start(SimTime run_end) {
  msg::Lifecycle m;
  m.id(id_);
  m.kind(msg::LIFECYCLE_START);
  m.run_end_ns(run_end.ns());
  m.node_name("master");
  writer_.Write(m, kZeroTime);
}

}  // namespace hpp
