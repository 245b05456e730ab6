#include "host/record_shard.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <spdlog/spdlog.h>

#include "idl/hpp_msgs.h"

namespace hpp {
namespace {

constexpr char kMagic[] = "HPPSHARD 1\n";
constexpr std::size_t kMagicLen = sizeof kMagic - 1;
constexpr std::size_t kEntryHead = 1 + 4 + 8;
constexpr std::size_t kMaxPayload = 1 << 16;

template <class T>
struct TagOf;
#define HPP_SHARD_TAG(T, TAG) \
  template <>                 \
  struct TagOf<msg::T> {      \
    static constexpr ShardTag value = ShardTag::TAG; \
  };
HPP_SHARD_TAG(GridFrequency, kGridFrequency)
HPP_SHARD_TAG(MeterSample, kMeterSample)
HPP_SHARD_TAG(OperatorCommand, kOperatorCommand)
HPP_SHARD_TAG(AssetMeasurement, kAssetMeasurement)
HPP_SHARD_TAG(AssetDiagnostics, kAssetDiagnostics)
HPP_SHARD_TAG(AssetReference, kAssetReference)
HPP_SHARD_TAG(PlantReference, kPlantReference)
HPP_SHARD_TAG(PlantMeasurement, kPlantMeasurement)
HPP_SHARD_TAG(PlantDiagnostics, kPlantDiagnostics)
#undef HPP_SHARD_TAG

// Calls f.template operator()<T>() for the recorded type with `tag`; false if none has it.
template <class F>
bool WithTag(ShardTag tag, F&& f) {
  switch (tag) {
    case ShardTag::kGridFrequency: f.template operator()<msg::GridFrequency>(); return true;
    case ShardTag::kMeterSample: f.template operator()<msg::MeterSample>(); return true;
    case ShardTag::kOperatorCommand: f.template operator()<msg::OperatorCommand>(); return true;
    case ShardTag::kAssetMeasurement: f.template operator()<msg::AssetMeasurement>(); return true;
    case ShardTag::kAssetDiagnostics: f.template operator()<msg::AssetDiagnostics>(); return true;
    case ShardTag::kAssetReference: f.template operator()<msg::AssetReference>(); return true;
    case ShardTag::kPlantReference: f.template operator()<msg::PlantReference>(); return true;
    case ShardTag::kPlantMeasurement: f.template operator()<msg::PlantMeasurement>(); return true;
    case ShardTag::kPlantDiagnostics: f.template operator()<msg::PlantDiagnostics>(); return true;
  }
  return false;
}

void PutLe(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
std::uint64_t GetLe(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

template <class T>
void Append(std::string& out, const T& sample, std::int64_t wall_ns) {
  std::array<char, 1024> buf{};
  static_assert(sizeof(buf) >= 512, "room for every recorded message");
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  sample.serialize(cdr);
  const std::size_t len = cdr.getSerializedDataLength();
  out.push_back(static_cast<char>(TagOf<T>::value));
  PutLe(out, len, 4);
  PutLe(out, static_cast<std::uint64_t>(wall_ns), 8);
  out.append(buf.data(), len);
}

// Writes `text` to `path` through a temporary file renamed over it, so a reader never sees a
// partial file. False if it could not be written or renamed.
bool ReplaceFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) return false;
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace

ShardWriter::ShardWriter(std::string path, std::string progress_path, std::string links_path)
    : path_(std::move(path)), progress_path_(std::move(progress_path)), links_path_(std::move(links_path)) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) throw std::runtime_error("record shard: cannot create " + path_ + ": " + std::strerror(errno));
  buffer_.assign(kMagic, kMagicLen);
  FlushLocked();
  flusher_ = std::thread([this] { FlusherLoop(); });
}

ShardWriter::~ShardWriter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  flusher_.join();
  std::lock_guard lock(mutex_);
  FlushLocked();
  std::fclose(file_);
}

void ShardWriter::Record(std::type_index type, const void* sample, std::int64_t wall_ns) {
  VisitRecordedType(type, [&]<class T>() {
    std::lock_guard lock(mutex_);
    const T& m = *static_cast<const T*>(sample);
    Append(buffer_, m, wall_ns);
    highest_stamp_ns_ = std::max<std::int64_t>(highest_stamp_ns_, m.stamp_ns());
    ++samples_;
  });
}

void ShardWriter::EndOfTick() {
  std::lock_guard lock(mutex_);
  WriteBufferLocked();  // in the kernel's hands now: a SIGKILL cannot lose it any more
}

void ShardWriter::Flush() {
  std::lock_guard lock(mutex_);
  FlushLocked();
}

void ShardWriter::FlushLocked() {
  WriteBufferLocked();
  WriteProgressLocked();
  WriteLinksLocked();
}

void ShardWriter::SetLinkStats(std::string json) {
  std::lock_guard lock(mutex_);
  links_json_ = std::move(json);
  links_dirty_ = true;
}

void ShardWriter::WriteLinksLocked() {
  if (links_path_.empty() || !links_dirty_) return;
  ReplaceFile(links_path_, links_json_);
  links_dirty_ = false;
}


void ShardWriter::WriteProgressLocked() {
  if (!progress_path_.empty() && highest_stamp_ns_ != progress_written_ns_) {
    if (ReplaceFile(progress_path_, std::to_string(highest_stamp_ns_) + "\n")) progress_written_ns_ = highest_stamp_ns_;
  }
}

void ShardWriter::WriteBufferLocked() {
  if (buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() || std::fflush(file_) != 0) {
    if (!write_failed_) spdlog::error("record shard: write to {} failed: {}", path_, std::strerror(errno));
    write_failed_ = true;
  }
  buffer_.clear();
}

void ShardWriter::FlusherLoop() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    cv_.wait_for(lock, std::chrono::milliseconds(200), [this] { return stop_; });
    WriteBufferLocked();  // samples sent outside a tick (none today), as a safety net
    WriteProgressLocked();
    WriteLinksLocked();
  }
}

namespace {

// Decodes the complete entries of data[pos, size) into `sink`, advancing `pos` past them. A
// partial last entry is left in place (its bytes counted in r.truncated_bytes); a corrupt one
// stops decoding with r.error set.
void DecodeEntries(const std::string& path, char* data, std::size_t size, std::size_t& pos, RecordSink& sink,
                   ShardReadResult& r) {
  while (pos < size) {
    if (size - pos < kEntryHead) {
      r.truncated_bytes = size - pos;
      return;
    }
    const auto* head = reinterpret_cast<const unsigned char*>(data + pos);
    const auto tag = static_cast<ShardTag>(head[0]);
    const std::size_t len = GetLe(head + 1, 4);
    const auto wall_ns = static_cast<std::int64_t>(GetLe(head + 5, 8));
    if (len > kMaxPayload) {
      r.error = path + ": corrupt entry at byte " + std::to_string(pos) + " (payload length " + std::to_string(len) + ")";
      return;
    }
    if (size - pos - kEntryHead < len) {
      r.truncated_bytes = size - pos;
      return;
    }
    char* payload = data + pos + kEntryHead;
    bool decoded = false;
    try {
      decoded = WithTag(tag, [&]<class T>() {
        eprosima::fastcdr::FastBuffer fb(payload, len);
        eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
        T sample;
        sample.deserialize(cdr);
        sink.Record(std::type_index(typeid(T)), &sample, wall_ns);
      });
    } catch (const std::exception& e) {
      r.error = path + ": corrupt entry at byte " + std::to_string(pos) + ": " + e.what();
      return;
    }
    if (!decoded) {
      r.error = path + ": unknown type tag " + std::to_string(static_cast<int>(tag)) + " at byte " + std::to_string(pos);
      return;
    }
    ++r.samples;
    pos += kEntryHead + len;
  }
}

}  // namespace

ShardReadResult ReadShard(const std::string& path, RecordSink& sink) {
  ShardReadResult r;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.error = "cannot open " + path;
    return r;
  }
  std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < kMagicLen || std::memcmp(data.data(), kMagic, kMagicLen) != 0) {
    r.error = path + ": not a record shard (bad header)";
    return r;
  }
  std::size_t pos = kMagicLen;
  DecodeEntries(path, data.data(), data.size(), pos, sink, r);
  return r;
}

ShardTail::ShardTail(std::string path) : path_(std::move(path)) {}

ShardTail::Poll ShardTail::Read(RecordSink& sink) {
  Poll p;
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return p;  // not there (yet, or any more)
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if ((inode_ != 0 && st.st_ino != inode_) || size < offset_) {
    // A new file in its place (a lockstep replay starts the shards again): read it from the start.
    p.restarted = offset_ > 0;
    offset_ = 0;
    header_seen_ = false;
    pending_.clear();
  }
  inode_ = st.st_ino;
  if (size == offset_) return p;
  std::ifstream in(path_, std::ios::binary);
  if (!in) return p;
  in.seekg(static_cast<std::streamoff>(offset_));
  const std::size_t old = pending_.size();
  pending_.resize(old + (size - offset_));
  in.read(pending_.data() + old, static_cast<std::streamsize>(size - offset_));
  const auto got = static_cast<std::size_t>(in.gcount());
  pending_.resize(old + got);
  offset_ += got;
  std::size_t pos = 0;
  if (!header_seen_) {
    if (pending_.size() < kMagicLen) return p;
    if (std::memcmp(pending_.data(), kMagic, kMagicLen) != 0) {
      p.result.error = path_ + ": not a record shard (bad header)";
      return p;
    }
    header_seen_ = true;
    pos = kMagicLen;
  }
  DecodeEntries(path_, pending_.data(), pending_.size(), pos, sink, p.result);
  pending_.erase(0, pos);  // keep a partial last entry for the next call
  p.result.truncated_bytes = 0;  // a partial entry is normal here: its node is still writing it
  return p;
}

namespace {
// Keeps the highest stamp of the samples it is given.
class HighestStamp final : public RecordSink {
 public:
  void Record(std::type_index type, const void* sample, std::int64_t) override {
    VisitRecordedType(type, [&]<class T>() {
      highest = std::max<std::int64_t>(highest.value_or(INT64_MIN), static_cast<const T*>(sample)->stamp_ns());
    });
  }
  std::optional<std::int64_t> highest;
};
}  // namespace

std::optional<std::int64_t> ShardHighestStamp(const std::string& path) {
  HighestStamp sink;
  ReadShard(path, sink);
  return sink.highest;
}

}  // namespace hpp
