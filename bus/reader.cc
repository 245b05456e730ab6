#include "bus/reader.h"

#include <algorithm>
#include <utility>

namespace hpp {

std::string MissingInput::ToString() const {
  std::string s = "topic '" + topic + "' key " + std::to_string(key) + " stamp " +
                  SimTime::FromNanoseconds(stamp_ns).ToString() + " (highest received: ";
  s += highest_stamp_ns == std::numeric_limits<std::int64_t>::min()
           ? std::string("none")
           : SimTime::FromNanoseconds(highest_stamp_ns).ToString();
  return s + ")";
}

ReaderBase::ReaderBase(std::string topic, std::string link_class, ReaderContext context)
    : topic_(std::move(topic)), link_class_(std::move(link_class)), context_(context) {}

void ReaderBase::SetKeyFilter(std::vector<std::uint32_t> keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  key_filter_ = std::move(keys);
}

void ReaderBase::ExpectProducer(std::uint32_t key, const NodeSchedule& schedule) {
  schedule.Validate(context_.base_step);
  expected_.emplace_back(key, schedule);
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

std::optional<std::int64_t> ReaderBase::HighestStamp(std::uint32_t key) const {
  std::lock_guard lock(mutex_);
  auto it = highest_.find(key);
  if (it == highest_.end()) return std::nullopt;
  return it->second;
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

}  // namespace hpp
