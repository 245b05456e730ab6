// Record shards (host/record_shard.h): what a node process writes is what the merged record
// holds, a truncated last entry is reported and never read as data, and the in-process bus and
// a shard give the same record.
#include "host/record_shard.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/in_process_bus.h"
#include "idl/hpp_msgs.h"
#include "launch/recorder.h"

namespace hpp {
namespace {

namespace fs = std::filesystem;

// Keeps what it is given, by type.
struct Collect final : RecordSink {
  std::vector<msg::AssetMeasurement> measurements;
  std::vector<msg::GridFrequency> frequencies;
  std::vector<std::int64_t> walls;
  void Record(std::type_index type, const void* sample, std::int64_t wall_ns) override {
    if (type == std::type_index(typeid(msg::AssetMeasurement))) {
      measurements.push_back(*static_cast<const msg::AssetMeasurement*>(sample));
    } else if (type == std::type_index(typeid(msg::GridFrequency))) {
      frequencies.push_back(*static_cast<const msg::GridFrequency*>(sample));
    }
    walls.push_back(wall_ns);
  }
};

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hpp_shard_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

msg::AssetMeasurement Measurement(std::uint32_t id, std::int64_t stamp, double p) {
  msg::AssetMeasurement m;
  m.id(id);
  m.stamp_ns(stamp);
  m.seq(static_cast<std::uint64_t>(stamp / 20'000'000));
  m.p_mw(p);
  m.p_available_mw(p + 0.25);
  m.soc_pu(0.5);
  m.status(msg::ASSET_STATUS_LIMITED);
  m.f_hz(49.875);
  return m;
}

TEST(RecordShard, RoundTripKeepsEveryFieldAndTheWallStamp) {
  const std::string path = TempPath("round_trip.shard");
  {
    ShardWriter w(path);
    for (int k = 0; k < 100; ++k) {
      const msg::AssetMeasurement m = Measurement(3001, 20'000'000LL * k, 0.1 * k);
      w.Record(std::type_index(typeid(msg::AssetMeasurement)), &m, 1'000 + k);
    }
    msg::Lifecycle ignored;  // not a recorded type
    w.Record(std::type_index(typeid(msg::Lifecycle)), &ignored, 0);
    EXPECT_EQ(w.samples(), 100u);
  }
  Collect c;
  const ShardReadResult r = ReadShard(path, c);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.samples, 100u);
  EXPECT_EQ(r.truncated_bytes, 0u);
  ASSERT_EQ(c.measurements.size(), 100u);
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(c.measurements[k], Measurement(3001, 20'000'000LL * k, 0.1 * k)) << k;
    EXPECT_EQ(c.walls[k], 1'000 + k);
  }
}

TEST(RecordShard, TruncatedLastEntryIsReportedNotRead) {
  const std::string path = TempPath("truncated.shard");
  {
    ShardWriter w(path);
    for (int k = 0; k < 3; ++k) {
      const msg::AssetMeasurement m = Measurement(1001, 20'000'000LL * k, 1.0);
      w.Record(std::type_index(typeid(msg::AssetMeasurement)), &m, 0);
    }
  }
  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 5);  // a process killed in the middle of its last write
  Collect c;
  const ShardReadResult r = ReadShard(path, c);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.samples, 2u);
  EXPECT_EQ(c.measurements.size(), 2u);
  EXPECT_GT(r.truncated_bytes, 0u);
}

TEST(RecordShard, CorruptOrForeignFilesAreErrorsNamingTheFile) {
  const std::string path = TempPath("foreign.shard");
  std::ofstream(path) << "stamp_ns,t_s\n1,2\n";
  Collect c;
  const ShardReadResult r = ReadShard(path, c);
  EXPECT_NE(r.error.find("foreign.shard"), std::string::npos) << r.error;
  EXPECT_EQ(r.samples, 0u);
  EXPECT_NE(ReadShard(TempPath("missing.shard"), c).error, "");
}

// A process killed by SIGKILL keeps every sample of its completed ticks: EndOfTick hands them to
// the kernel (the launcher finds a dead node's last tick there); the tick in progress is lost.
TEST(RecordShard, ASigkilledWriterKeepsEveryCompletedTick) {
  const std::string path = TempPath("killed.shard");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ShardWriter w(path);
    for (int k = 0; k < 100; ++k) {
      msg::GridFrequency g;
      g.id(0);
      g.stamp_ns(20'000'000LL * k);
      g.f_hz(49.9);
      w.Record(std::type_index(typeid(msg::GridFrequency)), &g, k);
      if (k < 90) w.EndOfTick();  // ticks 0..89 complete, 90..99 in progress at the kill
    }
    ::kill(::getpid(), SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  Collect c;
  const ShardReadResult r = ReadShard(path, c);
  EXPECT_EQ(r.samples, 90u);
  EXPECT_EQ(r.truncated_bytes, 0u);
  ASSERT_EQ(c.frequencies.size(), 90u);
  EXPECT_EQ(ShardHighestStamp(path), std::optional<std::int64_t>(20'000'000LL * 89));
  EXPECT_EQ(ShardHighestStamp(TempPath("no_such.shard")), std::nullopt);
}

// A writer on a bus records what it sends, stamped: the same through a shard as directly.
TEST(RecordShard, WritersOfABusRecordWhatTheySend) {
  InProcessBus bus(BusConfig{});
  const std::string path = TempPath("bus.shard");
  {
    ShardWriter shard(path);
    bus.SetRecordSink(&shard);
    auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
    for (int k = 0; k < 5; ++k) {
      msg::GridFrequency g;
      g.id(0);
      g.f_hz(50.0 - 0.01 * k);
      w.Write(g, SimTime::FromMilliseconds(20 * k));
    }
    bus.SetRecordSink(nullptr);
  }
  Collect c;
  ReadShard(path, c);
  ASSERT_EQ(c.frequencies.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(c.frequencies[k].stamp_ns(), 20'000'000LL * k);
    EXPECT_EQ(c.frequencies[k].seq(), static_cast<std::uint64_t>(k));
    EXPECT_DOUBLE_EQ(c.frequencies[k].f_hz(), 50.0 - 0.01 * k);
    EXPECT_EQ(c.walls[k], c.frequencies[k].wall_send_ns());
  }
}

}  // namespace
}  // namespace hpp

namespace hpp {
namespace {

TEST(RecordShard, LinkStatsAreWrittenWholeByTheFlusher) {
  const std::string shard = TempPath("links.shard"), links = TempPath("links.links.json");
  fs::remove(links);
  {
    ShardWriter w(shard, {}, links);
    EXPECT_TRUE(w.wants_link_stats());
    w.SetLinkStats(R"({"grid->asset":{"n":1}})");
    // The flusher runs every 200 ms: wait for the file (replaced atomically, so never partial).
    for (int i = 0; i < 100 && !fs::exists(links); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(fs::exists(links));
    std::ifstream f(links);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(f), {}), R"({"grid->asset":{"n":1}})");
    w.SetLinkStats(R"({"grid->asset":{"n":2}})");
  }  // the destructor flushes the last one
  std::ifstream f(links);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(f), {}), R"({"grid->asset":{"n":2}})");
  EXPECT_FALSE(fs::exists(links + ".tmp"));
  ShardWriter without(TempPath("plain.shard"));
  EXPECT_FALSE(without.wants_link_stats());
}

}  // namespace
}  // namespace hpp
