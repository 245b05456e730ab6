#include "bus/reader.h"

#include <algorithm>
#include <utility>

#include <spdlog/spdlog.h>

namespace hpp {
namespace {

constexpr std::uint64_t kRejectionsLoggedOneByOne = 5;
constexpr std::int64_t kRejectSummaryIntervalNs = 10'000'000'000;  // wall, 10 s

}  // namespace

std::string MissingInput::ToString() const {
  std::string s = "topic '" + topic + "' key " + std::to_string(key) + " stamp " +
                  SimTime::FromNanoseconds(stamp_ns).ToString() + " (highest received: ";
  s += highest_stamp_ns == std::numeric_limits<std::int64_t>::min()
           ? std::string("none")
           : SimTime::FromNanoseconds(highest_stamp_ns).ToString();
  return s + ")";
}

ReaderBase::ReaderBase(std::string topic, std::string link_class, ReaderContext context)
    : topic_(std::move(topic)),
      link_class_(std::move(link_class)),
      context_(context),
      lifecycle_channel_(link_class_ == "clock") {}

void ReaderBase::SetKeyFilter(std::vector<std::uint32_t> keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  key_filter_ = std::move(keys);
}

void ReaderBase::ExpectProducer(std::uint32_t key, const NodeSchedule& schedule) {
  schedule.Validate(context_.base_step);
  expected_.emplace_back(key, schedule);
  any_absence_ = any_absence_ || !schedule.absent.empty();
}

std::optional<MissingInput> ReaderBase::FirstMissing(SimTime t) const {
  std::lock_guard lock(mutex_);
  for (const auto& [key, schedule] : expected_) {
    const auto need = schedule.LastTickAtOrBefore(t - context_.base_step);
    if (!need) continue;
    auto it = highest_.find(key);
    const std::int64_t have = it == highest_.end() ? std::numeric_limits<std::int64_t>::min() : it->second;
    if (have < need->ns()) return MissingInput{topic_, key, need->ns(), have};
  }
  return std::nullopt;
}

std::size_t ReaderBase::CountMissing(SimTime t) const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [key, schedule] : expected_) {
    const auto need = schedule.LastTickAtOrBefore(t - context_.base_step);
    if (!need) continue;
    auto it = highest_.find(key);
    if (it == highest_.end() || it->second < need->ns()) ++n;
  }
  return n;
}

std::optional<std::int64_t> ReaderBase::HighestStamp(std::uint32_t key) const {
  std::lock_guard lock(mutex_);
  auto it = highest_.find(key);
  if (it == highest_.end()) return std::nullopt;
  return it->second;
}

std::uint64_t ReaderBase::missed_count() const {
  std::lock_guard lock(mutex_);
  return missed_;
}

std::uint64_t ReaderBase::arrived_count() const {
  std::lock_guard lock(mutex_);
  return arrived_;
}

void ReaderBase::NoteArrivalLocked(std::uint32_t key, std::int64_t stamp_ns) {
  ++arrived_;
  auto [it, inserted] = highest_.try_emplace(key, stamp_ns);
  if (!inserted && stamp_ns > it->second) it->second = stamp_ns;
}

std::uint64_t ReaderBase::rejected_count() const {
  std::lock_guard lock(mutex_);
  std::uint64_t n = 0;
  for (auto r : rejected_) n += r;
  return n;
}

std::uint64_t ReaderBase::rejected_count(RejectReason reason) const {
  std::lock_guard lock(mutex_);
  return rejected_[static_cast<int>(reason)];
}

bool ReaderBase::SkipLocked(std::uint32_t key, std::int64_t stamp_ns) {
  if (context_.mode != TimeMode::kLockstep) return false;
  // The lifecycle channel ("clock": START, READY, DONE are stamped 0) is never skipped.
  bool skip = !lifecycle_channel_ && context_.ignore_before_ns != nullptr &&
              stamp_ns < context_.ignore_before_ns->load(std::memory_order_relaxed);
  if (!skip && any_absence_) {
    for (const auto& [k, schedule] : expected_) {
      if (k == key && schedule.IsAbsent(SimTime::FromNanoseconds(stamp_ns))) skip = true;
    }
  }
  if (skip) ++skipped_;
  return skip;
}

std::uint64_t ReaderBase::skipped_count() const {
  std::lock_guard lock(mutex_);
  return skipped_;
}

SampleCheck ReaderBase::AdmitLocked(std::uint32_t key, std::int64_t stamp_ns, std::uint64_t seq, SampleCheck content,
                                    bool stamp_is_tick_time, std::uint64_t writer) {
  if (!expected_.empty() &&
      std::none_of(expected_.begin(), expected_.end(), [key](const auto& e) { return e.first == key; })) {
    ++arrived_;  // a key nobody of this run produces on this input: never delivered, no progress
    const SampleCheck unexpected{RejectReason::kUnexpectedKey, "id", static_cast<double>(key)};
    NoteRejectedLocked(key, stamp_ns, seq, unexpected);
    return unexpected;
  }
  if (stamp_is_tick_time && context_.mode == TimeMode::kLockstep) {
    const std::int64_t end = context_.run_end_ns == nullptr ? std::numeric_limits<std::int64_t>::max()
                                                            : context_.run_end_ns->load(std::memory_order_relaxed);
    auto it = highest_.find(key);
    const std::optional<std::int64_t> previous =
        it == highest_.end() ? std::nullopt : std::optional<std::int64_t>(it->second);
    const SampleCheck stamp = CheckStamp(stamp_ns, previous, end);
    if (!stamp.ok()) {
      ++arrived_;  // arrived, but no progress of its producer
      NoteRejectedLocked(key, stamp_ns, seq, stamp);
      return stamp;
    }
  }
  if (context_.mode == TimeMode::kRealTime) {
    // Real time: a gap in a key's sequence numbers is a sample the transport never delivered
    // (a KEEP_LAST history overwritten under load); counted, never waited for. A sample of
    // another writer (the process of a restarted producer) starts a new stream: the gap is the
    // producer's outage, not a loss.
    auto [it, first] = last_seq_.try_emplace(key, LastSeq{writer, seq});
    if (!first && it->second.writer != writer) {
      it->second = {writer, seq};
    } else if (!first) {
      if (seq > it->second.seq + 1) missed_ += seq - it->second.seq - 1;
      if (seq > it->second.seq) it->second.seq = seq;
    }
  }
  NoteArrivalLocked(key, stamp_ns);  // progress even when the content is bad (see reader.h)
  if (!content.ok()) NoteRejectedLocked(key, stamp_ns, seq, content);
  return content;
}

void ReaderBase::NoteRejectedLocked(std::uint32_t key, std::int64_t stamp_ns, std::uint64_t seq,
                                    const SampleCheck& check) {
  ++rejected_[static_cast<int>(check.reason)];
  std::uint64_t total = 0;
  for (auto r : rejected_) total += r;
  if (total <= kRejectionsLoggedOneByOne) {
    spdlog::warn("bus: rejected a sample on '{}' ({}) key {} stamp {} seq {}: {} = {} is {}{}", topic_, link_class_, key,
                 SimTime::FromNanoseconds(stamp_ns).ToString(), seq, check.field, check.value, ToString(check.reason),
                 total == kRejectionsLoggedOneByOne ? " (further rejections on this input are summarised)" : "");
    last_reject_summary_ns_ = SteadyNowNs();
    rejects_at_last_summary_ = total;
    return;
  }
  const std::int64_t now = SteadyNowNs();
  if (now - last_reject_summary_ns_ >= kRejectSummaryIntervalNs) {
    spdlog::warn("bus: '{}' ({}): {} samples rejected so far ({} since the last report; non-finite {}, out of range {}, "
                 "past run end {}, replayed {}, unexpected key {}); last: key {} {} = {}",
                 topic_, link_class_, total, total - rejects_at_last_summary_,
                 rejected_[static_cast<int>(RejectReason::kNonFinite)],
                 rejected_[static_cast<int>(RejectReason::kOutOfRange)],
                 rejected_[static_cast<int>(RejectReason::kStampPastEnd)],
                 rejected_[static_cast<int>(RejectReason::kStampNotIncreasing)],
                 rejected_[static_cast<int>(RejectReason::kUnexpectedKey)], key, check.field, check.value);
    last_reject_summary_ns_ = now;
    rejects_at_last_summary_ = total;
  }
}

}  // namespace hpp
