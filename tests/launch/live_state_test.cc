// The live view's state (launch/live_state.h) and the shard tail it is fed from over DDS
// (host/record_shard.h ShardTail): one point per display step, ground-truth sums that do not
// depend on the order the assets' samples come in, the asset table at a replay time, and a tail
// that decodes only complete entries and starts over on a replaced file.
#include "launch/live_state.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <typeindex>

#include "host/record_shard.h"
#include "idl/hpp_msgs.h"

namespace hpp {
namespace {

namespace fs = std::filesystem;

const std::string kScenario =
    "name: live\n"
    "duration_s: 10\n"
    "hpp: {p_ref_mw: 10}\n"
    "plants:\n"
    "  wpp: {count: 3}\n"
    "  ess: {count: 2}\n";

constexpr std::int64_t kMs = 1'000'000;

template <class T>
void Feed(RecordSink& s, const T& m) {
  s.Record(std::type_index(typeid(T)), &m, 0);
}

msg::AssetDiagnostics Diag(std::uint32_t id, std::int64_t ns, double p_d) {
  msg::AssetDiagnostics d;
  d.id(id);
  d.stamp_ns(ns);
  d.p_d_mw(p_d);
  return d;
}

msg::AssetMeasurement Meas(std::uint32_t id, std::int64_t ns, double p) {
  msg::AssetMeasurement m;
  m.id(id);
  m.stamp_ns(ns);
  m.p_mw(p);
  m.p_available_mw(p + 1.0);
  m.p_min_mw(-2.0);
  m.soc_pu(0.5);
  return m;
}

msg::GridFrequency Freq(std::int64_t ns, double f) {
  msg::GridFrequency g;
  g.id(0);
  g.stamp_ns(ns);
  g.f_hz(f);
  return g;
}

// Series name -> (t, v) of everything so far.
nlohmann::json Everything(const LiveState& s) {
  LiveState::Cursor c;
  return s.Delta(c);
}

TEST(LiveState, KeepsTheFirstSampleOfEveryDisplayStep) {
  const Scenario sc = ParseScenario(kScenario, "live.yaml");
  LiveState s(sc, 0.1);
  for (int k = 0; k < 50; ++k) Feed(s, Freq(20 * kMs * k, 50.0 - 0.001 * k));  // 1 s at 20 ms
  const nlohmann::json d = Everything(s);
  const auto& t = d["series"]["f"][0];
  const auto& v = d["series"]["f"][1];
  ASSERT_EQ(t.size(), 10u);  // 0.0, 0.1, ..., 0.9
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_DOUBLE_EQ(t[i].get<double>(), 0.1 * static_cast<double>(i));
    EXPECT_NEAR(v[i].get<double>(), 50.0 - 0.001 * 5.0 * static_cast<double>(i), 1e-9);  // sample k = 5 i
  }
  EXPECT_NEAR(d["t"].get<double>(), 0.98, 1e-12);  // the clock: the newest frequency sample
  EXPECT_EQ(d["samples"].get<std::uint64_t>(), 50u);
}

TEST(LiveState, GroundTruthSumsDoNotDependOnTheOrderOfTheAssets) {
  const Scenario sc = ParseScenario(kScenario, "live.yaml");
  LiveState in_order(sc), shuffled(sc);
  std::vector<msg::AssetDiagnostics> samples;
  const std::vector<std::uint32_t> ids = {1001, 1002, 1003, 3001, 3002};
  for (int k = 0; k < 100; ++k) {
    for (std::size_t i = 0; i < ids.size(); ++i) samples.push_back(Diag(ids[i], 20 * kMs * k, 0.01 * k + static_cast<double>(i)));
  }
  for (const auto& d : samples) Feed(in_order, d);
  // One shard after the other (as the tailer reads them): each asset's samples in order, the
  // assets apart by up to the whole run.
  std::vector<msg::AssetDiagnostics> by_asset = samples;
  std::stable_sort(by_asset.begin(), by_asset.end(), [](const auto& a, const auto& b) { return a.id() < b.id(); });
  for (const auto& d : by_asset) Feed(shuffled, d);
  const nlohmann::json a = Everything(in_order), b = Everything(shuffled);
  ASSERT_TRUE(a["series"].contains("wpp_truth"));
  EXPECT_EQ(a["series"]["wpp_truth"], b["series"]["wpp_truth"]);
  EXPECT_EQ(a["series"]["ess_truth"], b["series"]["ess_truth"]);
  EXPECT_EQ(a["series"]["hpp_truth"], b["series"]["hpp_truth"]);
  // Step 3 (t = 0.3 s, sample k = 15): WPP = sum over i = 0..2 of (0.15 + i), ESS of i = 3, 4.
  const auto& wpp = a["series"]["wpp_truth"];
  ASSERT_GE(wpp[0].size(), 4u);
  EXPECT_DOUBLE_EQ(wpp[0][3].get<double>(), 0.3);
  EXPECT_NEAR(wpp[1][3].get<double>(), 3 * 0.15 + 3.0, 1e-9);
  EXPECT_NEAR(a["series"]["ess_truth"][1][3].get<double>(), 2 * 0.15 + 7.0, 1e-9);
  EXPECT_NEAR(a["series"]["hpp_truth"][1][3].get<double>(), 5 * 0.15 + 10.0, 1e-9);
  EXPECT_FALSE(a["series"].contains("spp_truth"));  // no SPP in this plant
}

TEST(LiveState, AStepWaitsForEveryAssetUnlessTheClockIsTwoSecondsPast) {
  const Scenario sc = ParseScenario(kScenario, "live.yaml");
  LiveState s(sc);
  // es02 is dead: only four of the five assets report.
  for (std::uint32_t id : {1001u, 1002u, 1003u, 3001u}) Feed(s, Diag(id, 0, 1.0));
  LiveState::Cursor c;
  EXPECT_FALSE(s.Delta(c)["series"].contains("ess_truth"));  // still waiting for es02
  Feed(s, Freq(2100 * kMs, 50.0));                             // the clock moves on
  for (std::uint32_t id : {1001u}) Feed(s, Diag(id, 2100 * kMs, 1.0));
  const nlohmann::json d = s.Delta(c);
  ASSERT_TRUE(d["series"].contains("ess_truth"));
  EXPECT_NEAR(d["series"]["ess_truth"][1][0].get<double>(), 1.0, 1e-12);  // es01 alone
  EXPECT_NEAR(d["series"]["wpp_truth"][1][0].get<double>(), 3.0, 1e-12);
}

TEST(LiveState, DeltaSendsOnlyWhatIsNewAndStartsOverAfterAReset) {
  const Scenario sc = ParseScenario(kScenario, "live.yaml");
  LiveState s(sc);
  LiveState::Cursor c;
  for (int k = 0; k < 10; ++k) Feed(s, Freq(100 * kMs * k, 50.0));
  EXPECT_EQ(s.Delta(c)["series"]["f"][0].size(), 10u);
  EXPECT_FALSE(s.Delta(c)["series"].contains("f"));
  Feed(s, Freq(1000 * kMs, 49.9));
  EXPECT_EQ(s.Delta(c)["series"]["f"][0].size(), 1u);
  s.Reset();
  Feed(s, Freq(0, 50.0));
  const nlohmann::json d = s.Delta(c);
  EXPECT_TRUE(d.value("reset", false));
  EXPECT_EQ(d["series"]["f"][0].size(), 1u);
}

TEST(LiveState, AssetTableAtAReplayTimeAndItsHeadroom) {
  const Scenario sc = ParseScenario(kScenario, "live.yaml");
  LiveState s(sc);
  for (int k = 0; k < 250; ++k) Feed(s, Meas(3001, 20 * kMs * k, 0.01 * k));  // 5 s
  const nlohmann::json at = s.AssetsAt(2.0);  // history rows (here every 0.1 s): the one of 2.0 s
  const auto row = *std::find_if(at["assets"].begin(), at["assets"].end(), [](const auto& r) { return r[0] == 3001; });
  EXPECT_NEAR(row[1].get<double>(), 1.0, 1e-9);        // P at 2.0 s (k = 100)
  EXPECT_NEAR(row[3].get<double>(), 1.0, 1e-9);        // headroom up = available - P
  EXPECT_NEAR(row[4].get<double>(), 1.0 + 2.0, 1e-9);  // headroom down = P - P min
  EXPECT_NEAR(row[5].get<double>(), 0.5, 1e-9);        // SOC of a battery
  const auto none = *std::find_if(at["assets"].begin(), at["assets"].end(), [](const auto& r) { return r[0] == 1001; });
  EXPECT_TRUE(none[1].is_null());  // nothing from wt01 yet
}

TEST(ShardTail, DecodesOnlyCompleteEntriesAndStartsOverOnANewFile) {
  const fs::path dir = fs::temp_directory_path() / ("hpp_live_state_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "a.shard").string();
  {
    ShardWriter w(path);
    for (int k = 0; k < 10; ++k) {
      const msg::GridFrequency g = Freq(20 * kMs * k, 50.0);
      w.Record(std::type_index(typeid(msg::GridFrequency)), &g, 0);
    }
  }
  const auto full = fs::file_size(path);
  std::string bytes(full, '\0');
  std::ifstream(path, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(full));
  const std::string grow = (dir / "grow.shard").string();
  struct Count final : RecordSink {
    int n = 0;
    void Record(std::type_index, const void*, std::int64_t) override { ++n; }
  } count;
  ShardTail tail(grow);
  EXPECT_EQ(tail.Read(count).result.samples, 0u);  // not there yet
  // The file grows in pieces that cut entries: every sample is decoded exactly once.
  for (std::size_t cut : {std::size_t{5}, std::size_t{40}, full - 3, full}) {
    std::ofstream(grow, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(cut));
    const ShardTail::Poll p = tail.Read(count);
    EXPECT_TRUE(p.result.error.empty()) << p.result.error;
    EXPECT_FALSE(p.restarted);
  }
  EXPECT_EQ(count.n, 10);
  // A lockstep replay: a new, shorter file in its place.
  fs::remove(grow);
  std::ofstream(grow, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(full / 2));
  const ShardTail::Poll p = tail.Read(count);
  EXPECT_TRUE(p.restarted);
  EXPECT_GT(count.n, 10);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hpp

namespace hpp {
namespace {

TEST(LiveState, LinkTableGoesToEveryPageOnceAfterEachChange) {
  const Scenario sc = ParseScenario(kScenario, "live.yaml");
  LiveState s(sc);
  LiveState::Cursor a, b;
  EXPECT_FALSE(s.Delta(a).contains("links"));  // none yet
  const nlohmann::json t1 = {{"grid->asset", {{"count", 10}, {"transport_p99", 0.4}}}};
  s.SetLinkLatency(t1);
  EXPECT_EQ(s.Delta(a)["links"], t1);
  EXPECT_FALSE(s.Delta(a).contains("links"));  // unchanged: not sent again
  s.SetLinkLatency(t1);                        // the same table again is no change
  EXPECT_FALSE(s.Delta(a).contains("links"));
  const nlohmann::json t2 = {{"grid->asset", {{"count", 25}, {"transport_p99", 0.5}}}};
  s.SetLinkLatency(t2);
  EXPECT_EQ(s.Delta(a)["links"], t2);
  EXPECT_EQ(s.Delta(b)["links"], t2);  // a page that connects later gets the newest
  s.Reset();                           // a replay starts over: the table is sent again
  EXPECT_EQ(s.Delta(a)["links"], t2);
}

}  // namespace
}  // namespace hpp
