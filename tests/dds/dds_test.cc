// DDS layer: domain id, QoS profiles, two processes exchanging keyed samples, and the 3-process
// lockstep toy loop (byte-identical logs twice in a row and equal to the in-process run).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "bus/in_process_bus.h"
#include "bus/lifecycle.h"
#include "dds/dds_bus.h"
#include "dds/domain_id.h"
#include "tests/dds/bus_pair.h"
#include "tests/dds/spawn.h"
#include "bus/toy_loop.h"

namespace hpp::testing {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

TEST(DomainId, CommandLineWinsAndIsValidated) {
  EXPECT_EQ(ResolveDomainId(7), 7);
  EXPECT_EQ(ResolveDomainId(232), 232);
  EXPECT_THAT([] { ResolveDomainId(233); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("233")));
  EXPECT_THAT([] { ResolveDomainId(-1); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("domain_id")));
}

TEST(DomainId, EnvironmentIsReadAndValidated) {
  ::setenv("HPP_DOMAIN_ID", "42", 1);
  EXPECT_EQ(ResolveDomainId(std::nullopt), 42);
  ::setenv("HPP_DOMAIN_ID", "300", 1);
  EXPECT_THAT([] { ResolveDomainId(std::nullopt); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("HPP_DOMAIN_ID")));
  ::setenv("HPP_DOMAIN_ID", "4x", 1);
  EXPECT_THAT([] { ResolveDomainId(std::nullopt); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("'4x'")));
  ::unsetenv("HPP_DOMAIN_ID");
  EXPECT_EQ(ResolveDomainId(std::nullopt), 0);
  DdsBusOptions bad;
  bad.domain_id = 250;
  EXPECT_THAT([&] { bad.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("domain_id")));
}

TEST(QosProfiles, TheShippedFileIsFoundAndEveryProfileCreatesEndpoints) {
  const std::string file = FindQosProfilesFile();
  EXPECT_TRUE(std::filesystem::exists(file));
  DdsBusOptions opt;
  opt.domain_id = 150;
  opt.partitions.push_back(UniquePartition("qos"));
  DdsBus dut(BusConfig{}, opt);
  for (const char* profile : {"hpp_lockstep", "hpp_setpoint", "hpp_measurement", "hpp_sensor", "hpp_lifecycle"}) {
    EndpointOptions o;
    o.qos_profile = profile;
    const std::string topic = std::string("qos_test/") + profile;
    EXPECT_NO_THROW(dut.CreateWriter<msg::MeterSample>(topic, o)) << profile;
    EXPECT_NO_THROW(dut.CreateReader<msg::MeterSample>(topic, "meter->plant", o)) << profile;
  }
  EndpointOptions unknown;
  unknown.qos_profile = "no_such_profile";
  EXPECT_THAT([&] { dut.CreateWriter<msg::MeterSample>("qos_test/x", unknown); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no_such_profile")));
}

// Writes `written` (key, p_ref_mw) on an asset-reference writer with `options`; then a second
// participant joins and takes for up to `wait` or until it has `keys_wanted` keys. Returns what
// it got per key, in order.
std::map<std::uint32_t, std::vector<double>> WhatALateReaderGets(TimeMode mode, int domain, const std::string& tag,
                                                                 EndpointOptions options,
                                                                 const std::vector<std::pair<std::uint32_t, double>>& written,
                                                                 std::size_t keys_wanted, std::chrono::milliseconds wait) {
  DdsBusOptions opt;
  opt.domain_id = domain;
  opt.partitions.push_back(UniquePartition(tag));
  BusConfig config;
  config.mode = mode;
  DdsBus writer_bus(config, opt);
  auto w = writer_bus.CreateWriter<msg::AssetReference>(kTopicAssetReference, options);
  std::map<std::uint32_t, int> tick;
  for (const auto& [key, p_mw] : written) {
    msg::AssetReference m;
    m.id(key);
    m.p_ref_mw(p_mw);
    w.Write(m, SimTime::FromMilliseconds(100 * tick[key]++));
  }
  opt.participant_name = "late_reader";
  DdsBus reader_bus(config, opt);
  options.min_matched = 1;
  auto r = reader_bus.CreateReader<msg::AssetReference>(kTopicAssetReference, "plant->asset", options);
  EXPECT_TRUE(reader_bus.WaitForMatched(5s));
  std::map<std::uint32_t, std::vector<double>> got;
  const auto until = std::chrono::steady_clock::now() + wait;
  while (got.size() < keys_wanted && std::chrono::steady_clock::now() < until) {
    for (const auto& i : r->Take(SimTime::FromSeconds(10))) got[i.sample.id()].push_back(i.sample.p_ref_mw());
    std::this_thread::sleep_for(2ms);
  }
  return got;
}

TEST(QosProfiles, SetpointsAreTransientLocalForALateReader) {
  EndpointOptions sp;
  sp.qos_profile = "hpp_setpoint";
  // A "restarted asset" joins afterwards and still gets the last setpoint of each key, and only
  // that one (KEEP_LAST 1).
  const auto got = WhatALateReaderGets(TimeMode::kRealTime, 151, "late", sp,
                                       {{1, 10.0}, {1, 11.0}, {1, 12.0}, {2, 20.0}, {2, 21.0}, {2, 22.0}}, 2, 5s);
  EXPECT_EQ(got, (std::map<std::uint32_t, std::vector<double>>{{1, {12.0}}, {2, {22.0}}}));
}

// EndpointOptions::realtime_qos_profile (the references' "hpp_setpoint") applies in real time
// only: there a reader that joins late gets the last sample of each key; in lockstep the same
// options give the lockstep profile (volatile), and a late reader gets nothing of the past.
TEST(QosProfiles, ARealTimeProfileReplacesTheDefaultOnlyInRealTime) {
  EndpointOptions sp;
  sp.realtime_qos_profile = "hpp_setpoint";
  const std::vector<std::pair<std::uint32_t, double>> written = {{7, 1.0}, {7, 2.0}, {7, 3.0}};
  EXPECT_EQ(WhatALateReaderGets(TimeMode::kRealTime, 157, "rt_profile", sp, written, 1, 5s),
            (std::map<std::uint32_t, std::vector<double>>{{7, {3.0}}}));
  // Transient-local history arrives right after the match; half a second is ample for it.
  EXPECT_TRUE(WhatALateReaderGets(TimeMode::kLockstep, 157, "ls_profile", sp, written, 1, 500ms).empty());
}

TEST(QosProfiles, ADeadlineMissIsCountedForAStaleInputInRealTimeMode) {
  DdsBusOptions opt;
  opt.domain_id = 153;
  opt.partitions.push_back(UniquePartition("deadline"));
  BusConfig config;
  config.mode = TimeMode::kRealTime;
  DdsBus dut(config, opt);
  EndpointOptions o;
  o.qos_profile = "hpp_measurement";  // deadline 0.5 s
  o.min_matched = 1;
  auto w = dut.CreateWriter<msg::AssetMeasurement>(kTopicAssetMeasurement, o);
  auto r = dut.CreateReader<msg::AssetMeasurement>(kTopicAssetMeasurement, "asset->plant", o);
  ASSERT_TRUE(dut.WaitForMatched(5s));
  msg::AssetMeasurement m;
  m.id(3);
  w.Write(m, kZeroTime);
  const auto deadline = std::chrono::steady_clock::now() + 3s;
  while (r->deadline_missed_count() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GE(r->deadline_missed_count(), 1u) << "no sample for > 0.5 s must be reported as stale";
  EXPECT_EQ(r->arrived_count(), 1u);
}

// Diagnostics writers (best effort, volatile) skip the DDS write while no reader is matched; a
// reader that joins later gets what is written from then on, with the writer's seq running on
// (skipped samples are numbered too, as the record has them).
TEST(QosProfiles, ADiagnosticsReaderThatJoinsLateGetsTheSamplesWrittenAfterItMatched) {
  BusPair pair(157, "late_diagnostics", "hpp_node", "diagnostics_reader");
  EndpointOptions diag;
  diag.qos_profile = "hpp_diagnostics";
  auto w = pair.writer_bus.CreateWriter<msg::AssetDiagnostics>(kTopicAssetDiagnostics, diag);
  msg::AssetDiagnostics d;
  d.id(4);
  for (int i = 0; i < 3; ++i) w.Write(d, SimTime::FromMilliseconds(20 * i));  // nobody listens yet
  diag.min_matched = 1;
  auto r = pair.reader_bus.CreateReader<msg::AssetDiagnostics>(kTopicAssetDiagnostics, "recorder", diag);
  ASSERT_TRUE(pair.reader_bus.WaitForMatched(5s));
  ASSERT_TRUE(pair.writer_bus.WaitForMatched(5s));
  std::vector<std::uint64_t> seqs;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  // The writer's side of the match can lag the reader's by a moment: write until one arrives.
  for (int i = 3; seqs.empty() && std::chrono::steady_clock::now() < deadline; ++i) {
    w.Write(d, SimTime::FromMilliseconds(20 * i));
    std::this_thread::sleep_for(10ms);
    for (const auto& s : r->Take(SimTime::FromWholeSeconds(100))) seqs.push_back(s.sample.seq());
  }
  ASSERT_FALSE(seqs.empty()) << "a matched reader must get the diagnostics";
  EXPECT_GE(seqs.front(), 3u) << "samples written before the match are not sent, but they are numbered";
}

// --transport (issue #15): participants with only shared memory and only UDP have no transport
// in common and never discover each other; two UDP-only participants do, and samples flow.
TEST(Transports, OnlyParticipantsWithACommonTransportMatch) {
  EXPECT_EQ(ParseDdsTransport("shm"), DdsTransport::kShm);
  EXPECT_EQ(ParseDdsTransport("udp"), DdsTransport::kUdp);
  EXPECT_EQ(ParseDdsTransport("both"), DdsTransport::kBoth);
  EXPECT_THAT([] { ParseDdsTransport("tcp"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("shm, udp or both")));
  DdsBusOptions opt;
  opt.domain_id = 155;
  opt.partitions.push_back(UniquePartition("transports"));
  BusConfig config;
  config.mode = TimeMode::kRealTime;
  EndpointOptions o;
  o.qos_profile = "hpp_measurement";
  o.min_matched = 1;
  opt.transport = DdsTransport::kUdp;
  opt.participant_name = "udp_writer";
  DdsBus writer_bus(config, opt);
  auto w = writer_bus.CreateWriter<msg::AssetMeasurement>(kTopicAssetMeasurement, o);
  {
    opt.transport = DdsTransport::kShm;
    opt.participant_name = "shm_reader";
    DdsBus shm_bus(config, opt);
    auto r = shm_bus.CreateReader<msg::AssetMeasurement>(kTopicAssetMeasurement, "asset->plant", o);
    EXPECT_FALSE(shm_bus.WaitForMatched(3s)) << "a shared-memory-only reader must not reach a UDP-only writer";
  }
  opt.transport = DdsTransport::kUdp;
  opt.participant_name = "udp_reader";
  DdsBus udp_bus(config, opt);
  auto r = udp_bus.CreateReader<msg::AssetMeasurement>(kTopicAssetMeasurement, "asset->plant", o);
  ASSERT_TRUE(udp_bus.WaitForMatched(10s));
  ASSERT_TRUE(writer_bus.WaitForMatched(10s));
  msg::AssetMeasurement m;
  m.id(3);
  w.Write(m, kZeroTime);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (r->arrived_count() == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(r->arrived_count(), 1u);
}

TEST(RestartDiscovery, ParticipantsCreatedAnewMatchAgainAndCarrySamples) {
  BusPair pair(156, "restart", "hpp_node", "restarted_reader");
  DdsBus& writer_bus = pair.writer_bus;
  DdsBus& reader_bus = pair.reader_bus;
  EndpointOptions one;
  one.min_matched = 1;
  auto w = writer_bus.CreateWriter<msg::AssetReference>(kTopicAssetReference, one);
  auto r = reader_bus.CreateReader<msg::AssetReference>(kTopicAssetReference, "plant->asset", one);
  ASSERT_TRUE(writer_bus.WaitForMatched(5s));
  ASSERT_TRUE(reader_bus.WaitForMatched(5s));
  auto send_and_receive = [&](std::uint32_t key) {
    msg::AssetReference m;
    m.id(key);
    w.Write(m, kZeroTime);
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline) {
      for (const auto& i : r->Take(SimTime::FromWholeSeconds(1))) {
        if (i.sample.id() == key) return true;
      }
      std::this_thread::sleep_for(2ms);
    }
    return false;
  };
  ASSERT_TRUE(send_and_receive(1));
  reader_bus.RestartDiscovery();  // the reader's side anew: the writer loses and regains its reader
  ASSERT_TRUE(reader_bus.WaitForMatched(5s));
  ASSERT_TRUE(writer_bus.WaitForMatched(5s));
  EXPECT_TRUE(send_and_receive(2)) << "the new DataReader feeds the same bus reader";
  writer_bus.RestartDiscovery();  // and the writer's: the Writer handle writes through the new DataWriter
  ASSERT_TRUE(writer_bus.WaitForMatched(5s));
  EXPECT_TRUE(send_and_receive(3));
  EXPECT_EQ(reader_bus.discovery_restarts(), 1);
  EXPECT_EQ(writer_bus.discovery_restarts(), 1);
}

TEST(KeyFilter, AFilteredReaderOverDdsDeliversOnlyItsKeys) {
  BusPair pair(154, "keyfilter", "hpp_node", "filtered_reader");
  DdsBus& writer_bus = pair.writer_bus;
  DdsBus& reader_bus = pair.reader_bus;
  EndpointOptions one;
  one.min_matched = 1;
  auto w = writer_bus.CreateWriter<msg::AssetReference>(kTopicAssetReference, one);
  EndpointOptions mine = one;
  mine.keys = {7, 70000};
  auto r = reader_bus.CreateReader<msg::AssetReference>(kTopicAssetReference, "plant->asset", mine);
  ASSERT_TRUE(writer_bus.WaitForMatched(5s));
  ASSERT_TRUE(reader_bus.WaitForMatched(5s));
  for (std::uint32_t key : {1u, 7u, 8u, 70000u, 70001u}) {
    msg::AssetReference m;
    m.id(key);
    m.p_ref_mw(key);
    w.Write(m, kZeroTime);
  }
  ASSERT_TRUE(writer_bus.WaitForAcknowledgments(5s));
  std::set<std::uint32_t> got;
  const auto deadline = std::chrono::steady_clock::now() + 3s;
  while ((got.size() < 2 || r->filtered_out_count() < 3) && std::chrono::steady_clock::now() < deadline) {
    for (const auto& i : r->Take(SimTime::FromWholeSeconds(1))) got.insert(i.sample.id());
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(got, (std::set<std::uint32_t>{7, 70000}));
  EXPECT_EQ(r->filtered_out_count(), 3u) << "the other keys arrive and are dropped by the reader";
}

TEST(TwoProcesses, ExchangeKeyedSamplesOverDds) {
  const int domain = 152;
  const std::string partition = UniquePartition("two");
  const int keys = 20, per_key = 5;
  const pid_t peer = Spawn(HPP_DDS_PEER_PATH, {"--domain", std::to_string(domain), "--partition", partition,
                                               "--count", std::to_string(keys * per_key)});
  ASSERT_GT(peer, 0);
  DdsBusOptions opt;
  opt.domain_id = domain;
  opt.participant_name = "two_processes_test";
  opt.partitions.push_back(partition);
  DdsBus bus(BusConfig{}, opt);
  EndpointOptions one;
  one.min_matched = 1;
  auto w = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency, one);
  auto r = bus.CreateReader<msg::MeterSample>(kTopicMeterSample, "meter->plant", one);
  ASSERT_TRUE(bus.WaitForMatched(10s));
  for (int i = 0; i < per_key; ++i) {
    for (int k = 0; k < keys; ++k) {
      msg::GridFrequency m;
      m.id(static_cast<std::uint32_t>(k));
      m.f_hz(49.0 + 0.01 * k + 0.1 * i);
      w.Write(m, SimTime::FromMilliseconds(10 * i));
    }
  }
  std::map<std::uint32_t, std::vector<double>> got;
  std::size_t n = 0;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  std::uint64_t seen = bus.signal().count();
  while (n < static_cast<std::size_t>(keys * per_key) && std::chrono::steady_clock::now() < deadline) {
    for (const auto& i : r->Take(SimTime::FromWholeSeconds(1000))) {
      got[i.sample.id()].push_back(i.sample.f_hz());
      ++n;
    }
    seen = bus.signal().WaitChange(seen, std::chrono::steady_clock::now() + 50ms);
  }
  EXPECT_EQ(WaitExit(peer, 10s), 0);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(keys));
  for (const auto& [k, values] : got) {
    ASSERT_EQ(values.size(), static_cast<std::size_t>(per_key)) << "key " << k;
    for (int i = 0; i < per_key; ++i) EXPECT_DOUBLE_EQ(values[i], 49.0 + 0.01 * k + 0.1 * i) << "key " << k;
  }
}

// Runs the toy loop as 3 processes over DDS; returns the three logs (operator, controller, plant).
std::vector<std::string> RunToyMultiProcess(int domain, const std::string& tag, std::uint64_t seed, SimTime end) {
  const std::string partition = UniquePartition(tag);
  const std::string dir = ::testing::TempDir();
  DdsBusOptions opt;
  opt.domain_id = domain;
  opt.participant_name = "toy_master";
  opt.partitions.push_back(partition);
  DdsBus bus(toy::ToyBusConfig(seed), opt);
  LifecycleMaster master(bus, toy::kMasterId);
  std::vector<pid_t> pids;
  std::vector<std::string> logs;
  for (const char* role : {"operator", "controller", "plant"}) {
    logs.push_back(dir + "toy_" + tag + "_" + role + ".csv");
    pids.push_back(Spawn(HPP_TOY_NODE_PATH, {"--role", role, "--domain", std::to_string(domain), "--partition",
                                             partition, "--seed", std::to_string(seed), "--log", logs.back()}));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const bool ready = master.WaitForReady({1, 2, 3}, 20s);
  EXPECT_TRUE(ready);
  const auto t1 = std::chrono::steady_clock::now();
  if (ready) {
    master.Start(end);
    EXPECT_TRUE(master.WaitForDone({1, 2, 3}, 30s));
  }
  const auto t2 = std::chrono::steady_clock::now();
  for (pid_t p : pids) EXPECT_EQ(WaitExit(p, 10s), 0);
  const auto t3 = std::chrono::steady_clock::now();
  auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::printf("toy loop %s: ready %.3f s, run %.3f s, exit %.3f s\n", tag.c_str(), s(t0, t1), s(t1, t2), s(t2, t3));
  std::vector<std::string> out;
  for (const auto& l : logs) out.push_back(toy::ReadFile(l));
  return out;
}

std::vector<std::string> RunToyInProcess(std::uint64_t seed, SimTime end) {
  InProcessBus bus(toy::ToyBusConfig(seed));
  const std::string dir = ::testing::TempDir();
  std::vector<std::string> paths;
  std::vector<std::FILE*> files;
  std::vector<std::unique_ptr<toy::ToyNode>> nodes;
  InProcessScheduler sched(bus.config().base_step);
  for (toy::Role role : {toy::Role::kPlant, toy::Role::kController, toy::Role::kOperator}) {
    paths.push_back(dir + "toy_inproc_" + toy::RoleName(role) + ".csv");
    files.push_back(std::fopen(paths.back().c_str(), "w"));
    nodes.push_back(std::make_unique<toy::ToyNode>(role, bus, files.back(), 1000ms));
    sched.Add(*nodes.back(), &nodes.back()->gate());
  }
  sched.Run(end);
  for (auto* f : files) std::fclose(f);
  // same order as the multi-process run: operator, controller, plant
  return {toy::ReadFile(paths[2]), toy::ReadFile(paths[1]), toy::ReadFile(paths[0])};
}

TEST(ToyLoop, ThreeProcessRunsAreByteIdenticalTwiceAndEqualToTheInProcessRun) {
  const SimTime end = SimTime::FromMilliseconds(2000);
  const auto a = RunToyMultiProcess(160, "a", 3, end);
  const auto b = RunToyMultiProcess(161, "b", 3, end);
  const auto in = RunToyInProcess(3, end);
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("node " + std::to_string(i));
    EXPECT_GT(a[i].size(), 500u);
    EXPECT_EQ(toy::StripWallColumns(a[i]), toy::StripWallColumns(b[i]));
    EXPECT_EQ(toy::StripWallColumns(a[i]), toy::StripWallColumns(in[i]));
    EXPECT_NE(a[i], b[i]) << "the wall_ columns differ between runs (they are real clocks)";
  }
  // The loop did something: the controller received measurements that moved toward r.
  EXPECT_THAT(a[1], HasSubstr(",controller,recv_y,"));
  EXPECT_THAT(a[2], HasSubstr(",plant,recv_u,"));
  // A different seed changes the random delays and losses.
  EXPECT_NE(toy::StripWallColumns(RunToyInProcess(4, end)[1]), toy::StripWallColumns(in[1]));
}

}  // namespace
}  // namespace hpp::testing
