#pragma once
// Sending side of the bus. Write() fills the header fields of the sample (stamp_ns, seq per key,
// wall_send_ns) and hands it to the transport. One Writer per (node, topic).

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <typeindex>
#include <utility>
#include <vector>

#include "bus/message_traits.h"
#include "bus/record_sink.h"
#include "core/time/sim_time.h"

namespace hpp {

// Type-erased transport endpoint (in-process or DDS).
class RawWriter {
 public:
  virtual ~RawWriter() = default;
  virtual void WriteRaw(const void* sample) = 0;
};

// The endpoint of a record-only writer (EndpointOptions::send false): sends nothing.
class NullRawWriter final : public RawWriter {
 public:
  void WriteRaw(const void*) override {}
};

template <BusMessage T>
class Writer {
 public:
  Writer(std::unique_ptr<RawWriter> raw, std::string topic, std::uint64_t first_seq = 0, RecordSink* sink = nullptr)
      : raw_(std::move(raw)), topic_(std::move(topic)), first_seq_(first_seq), sink_(sink) {}

  // Stamps the sample with the producer tick time `stamp`, the next seq of its key and the wall
  // clock, records it (bus/record_sink.h), then sends it.
  void Write(T& sample, SimTime stamp) {
    sample.stamp_ns(stamp.ns());
    sample.seq(NextSeq(sample.id()));
    const std::int64_t wall = WallNowNs();
    sample.wall_send_ns(wall);
    if (sink_ != nullptr) sink_->Record(std::type_index(typeid(T)), &sample, wall);
    raw_->WriteRaw(&sample);
  }

  const std::string& topic() const { return topic_; }

 private:
  std::uint64_t NextSeq(std::uint32_t key) {
    for (auto& [k, s] : seq_) {
      if (k == key) return s++;
    }
    seq_.emplace_back(key, first_seq_ + 1);
    return first_seq_;
  }

  std::unique_ptr<RawWriter> raw_;
  std::string topic_;
  std::uint64_t first_seq_ = 0;
  RecordSink* sink_ = nullptr;
  std::vector<std::pair<std::uint32_t, std::uint64_t>> seq_;
};

}  // namespace hpp
