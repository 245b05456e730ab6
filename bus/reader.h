#pragma once
// Receiving side of the bus: every reader input is declared with its link class; the link model
// (core/link/link_model.h) is applied here, in the receiving process (SPEC R-T4).
//
// Visibility rule (lockstep, R-T2): a sample stamped t_p on a link with drawn delay d becomes
// visible at  v = t_p + base_step + d  (keep_order: never before an earlier sample of the same
// link). Take(now) returns the samples with v <= now, so a node that calls Take at its ticks sees a
// sample at its first tick >= v: zero delay -> tick k+1, delay d -> tick k+1+d/base_step.
// Real-time mode (R-T3): the sample is held d / speed_factor of wall time after its arrival, and
// Take(now) returns those whose hold is over (now is ignored). Each delivered sample carries its
// delivery wall stamp, so wall_recv_ns - wall_send_ns is the one-way latency including the hold.
//
// Lockstep barrier: a reader knows which producers (key + tick schedule) it expects. At tick t
// every sample stamped <= t - base_step must have arrived (FirstMissing). Samples of one writer
// arrive in order, so the highest stamp seen per key is the progress of that producer.
//
// Input hardening (SPEC §9, bus/sample_validation.h): PushRaw checks every sample before it is
// queued or counted as progress. Choice for the lockstep barrier:
//   * bad content (NaN/Inf, out of range): the sample is discarded (never delivered by Take, so
//     the node holds its last valid value) but it still counts as progress of its producer: its
//     stamp proves the producer finished that tick, so FirstMissing does not wait for a sample
//     that will never come again (no deadlock, no grace timeout for a bad value);
//   * bad stamp (lockstep: >= run end, or not after the key's previous stamp): discarded and NOT
//     progress (a replayed or future stamp proves nothing about the producer's current tick);
//   * a key that none of the expected producers (ExpectProducer) has, in both modes: discarded,
//     NOT progress (a participant from outside the run; a reader without expected producers
//     takes every key).
// Rejections are counted per reason (rejected_count) and logged: the first few of each reader one
// by one, then a summary at most every 10 s of wall time. TakeArrivedRaw (recorder, lifecycle)
// still returns rejected samples: the record is the ground truth of what was sent.
//
// Statistics (R-T3): each sample delivered by Take adds its one-way latency wall_recv_ns -
// wall_send_ns to latency_histogram() (transport + injected hold + the wait for the node's next
// Take, i.e. its next tick), its transport latency wall_arrival_ns - wall_send_ns (until the
// transport handed it to this process) to transport_histogram(), and the delay drawn by the link
// model for it to injected_delay_histogram() (all per reader = per link class of this input).
//
// Threads: PushRaw may run on any thread (a DDS listener); all other members are for the one
// node thread that owns the reader.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/link/counter_random.h"
#include "bus/input_signal.h"
#include "bus/latency_histogram.h"
#include "core/link/link_model.h"
#include "bus/message_traits.h"
#include "bus/node_schedule.h"
#include "bus/sample_validation.h"
#include "core/time/sim_time.h"

namespace hpp {

enum class TimeMode { kLockstep, kRealTime };

// What a reader needs from its bus (lives as long as the bus).
struct ReaderContext {
  const LinkTable* links = nullptr;
  std::uint64_t seed = 0;
  SimTime base_step = kDefaultBaseStep;
  TimeMode mode = TimeMode::kLockstep;
  double speed_factor = 1.0;
  InputSignal* signal = nullptr;
  // First sim time not run (lockstep stamp rule); null or INT64_MAX: unknown, not checked.
  const std::atomic<std::int64_t>* run_end_ns = nullptr;
  // Samples stamped before this are skipped (a restarted node starts from fresh inputs only,
  // host/topology.h); null: none skipped.
  const std::atomic<std::int64_t>* ignore_before_ns = nullptr;
};

struct MissingInput {
  std::string topic;
  std::uint32_t key = 0;
  std::int64_t stamp_ns = 0;       // the stamp still missing
  std::int64_t highest_stamp_ns;   // highest stamp received so far (INT64_MIN: none)
  std::string ToString() const;
};

class ReaderBase {
 public:
  ReaderBase(std::string topic, std::string link_class, ReaderContext context);
  virtual ~ReaderBase() = default;
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  const std::string& topic() const { return topic_; }
  const std::string& link_class() const { return link_class_; }

  // Only samples with these keys are accepted (empty: all). Call before samples flow.
  void SetKeyFilter(std::vector<std::uint32_t> keys);
  bool Accepts(std::uint32_t key) const {
    return key_filter_.empty() || std::binary_search(key_filter_.begin(), key_filter_.end(), key);
  }

  // Declares that the producer of `key` writes one sample at each tick of `schedule`.
  void ExpectProducer(std::uint32_t key, const NodeSchedule& schedule);
  // First expected sample due at tick t (stamp <= t - base_step) that has not arrived yet.
  std::optional<MissingInput> FirstMissing(SimTime t) const;
  // How many expected producers have not delivered their sample due at tick t yet.
  std::size_t CountMissing(SimTime t) const;
  std::optional<std::int64_t> HighestStamp(std::uint32_t key) const;

  std::uint64_t arrived_count() const;
  // Real time: samples never delivered, from gaps in each key's sequence numbers (0 in lockstep,
  // where delivery is reliable and complete).
  std::uint64_t missed_count() const;
  // Samples skipped by SkipLocked (stale after a restart, or from a dead producer).
  std::uint64_t skipped_count() const;
  std::uint64_t dropped_count() const { return dropped_; }
  // Samples that reached this reader with a key outside its filter (0 when the transport filters).
  std::uint64_t filtered_out_count() const { return filtered_out_.load(); }
  // Requested-deadline misses reported by the transport (DDS deadline QoS, real-time mode).
  std::uint64_t deadline_missed_count() const { return deadline_missed_.load(); }
  void NoteDeadlineMissed(std::uint64_t total) { deadline_missed_.store(total); }
  // Samples rejected by the input checks (bus/sample_validation.h), in total and per reason.
  std::uint64_t rejected_count() const;
  std::uint64_t rejected_count(RejectReason reason) const;
  // Node thread: latencies of the samples delivered by Take so far.
  const LatencyHistogram& latency_histogram() const { return latency_; }
  const LatencyHistogram& injected_delay_histogram() const { return injected_; }
  const LatencyHistogram& transport_histogram() const { return transport_; }

  // Transport side: a copy of one sample of the reader's type (any thread). `writer` names the
  // writer that sent it (0: unknown); in real time a gap in a key's seq numbers counts as missed
  // only within one writer's stream, so a restarted producer (a new writer) starts a new one.
  virtual void PushRaw(const void* sample, std::int64_t wall_arrival_ns, std::uint64_t writer = 0) = 0;

 protected:
  void NoteArrivalLocked(std::uint32_t key, std::int64_t stamp_ns);
  // Applies the lockstep stamp rule to a sample whose content check gave `content`; returns the
  // final verdict and records progress (see the header comment) and the rejection.
  // Lockstep: a sample stamped before the bus's ignore-before time, or by an expected producer at
  // a stamp where it is dead (an absence window of its schedule), is skipped: it neither counts
  // as progress nor reaches the node (skipped_count).
  bool SkipLocked(std::uint32_t key, std::int64_t stamp_ns);
  SampleCheck AdmitLocked(std::uint32_t key, std::int64_t stamp_ns, std::uint64_t seq, SampleCheck content,
                          bool stamp_is_tick_time, std::uint64_t writer);
  void NoteRejectedLocked(std::uint32_t key, std::int64_t stamp_ns, std::uint64_t seq, const SampleCheck& check);

  std::string topic_;
  std::string link_class_;
  ReaderContext context_;
  std::vector<std::pair<std::uint32_t, NodeSchedule>> expected_;
  std::uint64_t skipped_ = 0;
  bool any_absence_ = false;      // some expected producer has absence windows
  bool lifecycle_channel_;        // link class "clock": never skipped
  std::vector<std::uint32_t> key_filter_;  // sorted
  mutable std::mutex mutex_;  // guards the inbox of the derived class and highest_, arrived_
  std::unordered_map<std::uint32_t, std::int64_t> highest_;
  std::uint64_t arrived_ = 0;
  std::uint64_t missed_ = 0;                               // guarded by mutex_
  struct LastSeq {
    std::uint64_t writer = 0;
    std::uint64_t seq = 0;
  };
  std::unordered_map<std::uint32_t, LastSeq> last_seq_;  // real time, per key; guarded by mutex_
  std::uint64_t dropped_ = 0;
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> filtered_out_{0};
  std::uint64_t rejected_[kRejectReasonCount] = {};  // guarded by mutex_
  std::int64_t last_reject_summary_ns_ = 0;          // steady clock; guarded by mutex_
  std::uint64_t rejects_at_last_summary_ = 0;        // guarded by mutex_
  LatencyHistogram latency_;   // node thread
  LatencyHistogram injected_;  // node thread
  LatencyHistogram transport_;  // node thread
};

template <BusMessage T>
class Reader final : public ReaderBase {
 public:
  struct Item {
    T sample;
    std::int64_t visible_ns;       // lockstep: sim ns; real-time: steady-clock ns
    std::int64_t wall_arrival_ns;  // wall clock when the transport handed the sample over
    std::int64_t wall_recv_ns;     // wall clock at delivery to the node by Take (after any hold)
    std::int64_t delay_ns = 0;     // delay drawn by the link model (sim ns)
  };

  using ReaderBase::ReaderBase;

  void PushRaw(const void* sample, std::int64_t wall_arrival_ns, std::uint64_t writer = 0) override {
    const T& s = *static_cast<const T*>(sample);
    if (!Accepts(s.id())) {
      filtered_out_.fetch_add(1);
      return;
    }
    const SampleCheck content = ValidateSample(s);
    {
      std::lock_guard lock(mutex_);
      if (SkipLocked(s.id(), s.stamp_ns())) return;
      const SampleCheck verdict = AdmitLocked(s.id(), s.stamp_ns(), s.seq(), content, kStampIsTickTime<T>, writer);
      inbox_.push_back({s, SteadyNowNs(), wall_arrival_ns, verdict.ok()});
    }
    if (context_.signal != nullptr) context_.signal->Notify();
  }

  // Samples visible at `now`, ordered by (visible, key, seq). Valid until the next Take.
  const std::vector<Item>& Take(SimTime now) {
    Drain();
    const std::int64_t limit = context_.mode == TimeMode::kLockstep ? now.ns() : SteadyNowNs();
    out_.clear();
    auto split = std::stable_partition(pending_.begin(), pending_.end(),
                                       [limit](const Item& i) { return i.visible_ns > limit; });
    out_.assign(std::make_move_iterator(split), std::make_move_iterator(pending_.end()));
    pending_.erase(split, pending_.end());
    std::sort(out_.begin(), out_.end(), [](const Item& a, const Item& b) {
      if (a.visible_ns != b.visible_ns) return a.visible_ns < b.visible_ns;
      if (a.sample.id() != b.sample.id()) return a.sample.id() < b.sample.id();
      return a.sample.seq() < b.sample.seq();
    });
    const std::int64_t wall = WallNowNs();
    for (auto& i : out_) {
      i.wall_recv_ns = wall;
      latency_.Add(wall - i.sample.wall_send_ns());
      injected_.Add(i.delay_ns);
      transport_.Add(i.wall_arrival_ns - i.sample.wall_send_ns());
    }
    return out_;
  }

  // Everything that has arrived, in arrival order, bypassing the link model and the input
  // checks (lifecycle, recorder).
  std::vector<T> TakeArrivedRaw() {
    std::vector<T> out;
    std::lock_guard lock(mutex_);
    for (auto& a : inbox_) out.push_back(std::move(a.sample));
    inbox_.clear();
    return out;
  }

  std::size_t pending_count() const { return pending_.size(); }

 private:
  struct Arrival {
    T sample;
    std::int64_t steady_ns;
    std::int64_t wall_ns;
    bool valid;  // passed the input checks
  };

  void Drain() {
    {
      std::lock_guard lock(mutex_);
      scratch_.swap(inbox_);
    }
    for (auto& a : scratch_) {
      if (!a.valid) continue;  // rejected in PushRaw (counted and logged there)
      const std::uint32_t key = a.sample.id();
      auto& link = links_[key];
      if (link.hash == 0) {  // first sample of this link: hash its name, cache the model lookup
        link.hash = HashLinkName(LinkTable::LinkName(link_class_, key)) | 1u;
        link.models = context_.links->Find(link_class_, key);
      }
      const LinkModelParams& model = context_.links->Resolve(link.models, a.sample.stamp_ns());
      const LinkDecision d = DecideLink(model, context_.seed, link.hash, a.sample.stamp_ns(), a.sample.seq());
      if (!d.delivered) {
        ++dropped_;
        continue;
      }
      std::int64_t visible;
      if (context_.mode == TimeMode::kLockstep) {
        visible = a.sample.stamp_ns() + context_.base_step.ns() + d.delay_ns;
      } else {
        visible = a.steady_ns + static_cast<std::int64_t>(static_cast<double>(d.delay_ns) / context_.speed_factor);
      }
      visible = ApplyKeepOrder(model, link.order, visible);
      pending_.push_back({std::move(a.sample), visible, a.wall_ns, 0, d.delay_ns});
    }
    scratch_.clear();
  }

  struct LinkSlot {
    std::uint64_t hash = 0;  // hash of "<class>:<key>" (| 1: never 0)
    LinkTable::LinkHandle models;
    LinkOrderState order;
  };
  std::vector<Arrival> inbox_;    // guarded by mutex_
  std::vector<Arrival> scratch_;  // node thread
  std::vector<Item> pending_;
  std::vector<Item> out_;
  std::unordered_map<std::uint32_t, LinkSlot> links_;
};

}  // namespace hpp
