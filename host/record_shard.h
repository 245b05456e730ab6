#pragma once
// Record shards (SPEC R-S3): over DDS every node process writes the samples it sends to a shard
// file of its own; the launcher merges the shards of a run into the record (launch/recorder.h).
// Recording thus never sits on the data path: no process has to receive every topic, nothing
// waits for a recorder, and a node that dies leaves its record up to its last flush.
//
// File layout: the line "HPPSHARD 1\n", then one entry per sample:
//   u8 type tag (ShardTag), u32 payload length, i64 wall_ns, payload (the message in CDR,
//   little endian, as fastcdr writes it for the generated type).
// All integers little endian. The node host calls EndOfTick after every tick, which hands the
// tick's samples to the kernel in one write: a process that dies, even by SIGKILL, loses at most
// the samples of the tick it was in (so the launcher sees from the shard which ticks a dead node
// completed). One write per sample instead cost 10-20 % more CPU on the 40-process plant (A/B of
// 60 s runs on 2 cores). A truncated last entry (killed mid-write) is detected and reported by
// the reader, never read as data. A background thread rewrites the progress file (and writes
// anything recorded outside a tick) at most every 200 ms.

#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <typeindex>

#include "bus/record_sink.h"
#include "idl/hpp_msgs.h"

namespace hpp {

enum class ShardTag : std::uint8_t {
  kGridFrequency = 1,
  kMeterSample,
  kOperatorCommand,
  kAssetMeasurement,
  kAssetDiagnostics,
  kAssetReference,
  kPlantReference,
  kPlantMeasurement,
  kPlantDiagnostics,
};

// Calls f.template operator()<T>() for the recorded message type T that `type` names and returns
// true; false for any other type (the lifecycle is not recorded). Most frequent types first: it
// runs for every sample a node sends.
template <class F>
bool VisitRecordedType(std::type_index type, F&& f) {
  const auto is = [&]<class T>() {
    if (type != std::type_index(typeid(T))) return false;
    f.template operator()<T>();
    return true;
  };
  return is.template operator()<msg::AssetMeasurement>() || is.template operator()<msg::AssetDiagnostics>() ||
         is.template operator()<msg::GridFrequency>() || is.template operator()<msg::MeterSample>() ||
         is.template operator()<msg::AssetReference>() || is.template operator()<msg::OperatorCommand>() ||
         is.template operator()<msg::PlantMeasurement>() || is.template operator()<msg::PlantDiagnostics>() ||
         is.template operator()<msg::PlantReference>();
}

class ShardWriter final : public RecordSink {
 public:
  // Creates (truncates) `path`; throws std::runtime_error naming it if it cannot. With a
  // `progress_path`, every flush also writes the highest sample stamp recorded so far (integer
  // ns, one line) to that file (replaced atomically): the launcher's progress bar. With a
  // `links_path`, the flusher writes there (replaced atomically) the latest text handed to
  // SetLinkStats: the live view's latency panel.
  explicit ShardWriter(std::string path, std::string progress_path = {}, std::string links_path = {});
  ~ShardWriter() override;  // flushes and closes
  ShardWriter(const ShardWriter&) = delete;
  ShardWriter& operator=(const ShardWriter&) = delete;

  void Record(std::type_index type, const void* sample, std::int64_t wall_ns) override;
  // Writes the samples recorded since the last call to the file (the end of a node's tick).
  void EndOfTick();
  // Writes everything buffered to the file now.
  void Flush();
  std::uint64_t samples() const { return samples_; }
  bool wants_link_stats() const { return !links_path_.empty(); }
  // The node's per-link-class input statistics (JSON text), written by the flusher thread.
  void SetLinkStats(std::string json);

 private:
  void FlushLocked();
  void WriteBufferLocked();
  void WriteProgressLocked();
  void WriteLinksLocked();
  void FlusherLoop();

  std::string path_;
  std::string progress_path_;
  std::string links_path_;
  std::string links_json_;      // guarded by mutex_
  bool links_dirty_ = false;    // guarded by mutex_
  std::int64_t highest_stamp_ns_ = -1;  // guarded by mutex_
  std::int64_t progress_written_ns_ = -1;
  std::FILE* file_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::string buffer_;  // guarded by mutex_
  std::uint64_t samples_ = 0;
  bool write_failed_ = false;
  std::thread flusher_;
};

// What ReadShard found in one file.
struct ShardReadResult {
  std::uint64_t samples = 0;
  std::uint64_t truncated_bytes = 0;  // a partial last entry (the writer was killed mid-write)
  std::string error;                  // unreadable file or a corrupt entry (then reading stopped)
};

// Calls `sink.Record(type, sample, wall_ns)` for every complete entry of the shard at `path`.
ShardReadResult ReadShard(const std::string& path, RecordSink& sink);

// Reads a shard while its node is still writing it (the live view, launch/live_view.h): every
// Read decodes the complete entries appended since the previous one and keeps a partial last
// entry for the next call. A file replaced by a new one (another inode, or shorter than what was
// read: a lockstep replay) is read again from its start and reported as `restarted`.
class ShardTail {
 public:
  explicit ShardTail(std::string path);
  struct Poll {
    ShardReadResult result;
    bool restarted = false;
  };
  Poll Read(RecordSink& sink);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::uint64_t inode_ = 0;
  std::uint64_t offset_ = 0;   // bytes of the file read so far
  std::string pending_;        // read, not yet decoded (a partial entry)
  bool header_seen_ = false;
};

// Highest sample stamp [ns] in the shard at `path`; nullopt if it holds no sample (or cannot be
// read). The launcher finds from it where a node that died had got to.
std::optional<std::int64_t> ShardHighestStamp(const std::string& path);

}  // namespace hpp
