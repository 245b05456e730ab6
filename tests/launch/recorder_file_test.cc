// The record as written: gzip files that decode to exactly the bytes of the plain writer,
// per-topic decimation (rows, seq numbers, completeness, summary), and the line reader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <type_traits>
#include <sstream>
#include <string>
#include <typeindex>
#include <vector>

#include <zlib.h>

#include "core/scenario/scenario.h"
#include "launch/record_file.h"
#include "launch/recorder.h"
#include "launch/run_summary.h"

namespace hpp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// 1 s run: 50 grid / asset ticks (20 ms), 10 plant / HPPC ticks (100 ms) per key.
const std::string kScenario =
    "name: rec\n"
    "duration_s: 1\n"
    "hpp: {p_ref_mw: 10}\n"
    "plants:\n"
    "  wpp: {count: 3}\n"
    "  ess: {count: 2}\n";

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hpp_recorder_file_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Decodes a gzip file with zlib directly (not through the code under test).
std::string Gunzip(const fs::path& p) {
  gzFile gz = gzopen(p.string().c_str(), "rb");
  EXPECT_NE(gz, nullptr) << p;
  if (gz == nullptr) return {};
  EXPECT_EQ(gzdirect(gz), 0) << p << " is not gzip-compressed";
  std::string out;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(gz, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  EXPECT_EQ(n, 0) << p;
  EXPECT_EQ(gzclose(gz), Z_OK) << p;
  return out;
}

template <class T>
void Put(Recorder& rec, T m, std::uint32_t id, std::uint64_t seq, SimTime period) {
  const std::int64_t stamp = period.ns() * static_cast<std::int64_t>(seq);
  m.id(id);
  m.seq(seq);
  m.stamp_ns(stamp);
  m.wall_send_ns(1'700'000'000'000'000'000 + stamp + 17);
  rec.Record(typeid(T), &m, 1'700'000'000'000'000'000 + stamp + 4242);
}

// Every expected sample of every topic (so the record is complete), with values that change.
void FillComplete(const Scenario& sc, Recorder& rec) {
  const SimTime fast = sc.timing.asset_period, slow = sc.timing.plant_period, hppc = sc.timing.hppc_period;
  const std::uint64_t n_fast = 50, n_slow = 10;
  std::vector<std::uint32_t> plants{PlantEntityId(PlantId::kWpp), PlantEntityId(PlantId::kEss)};
  for (std::uint64_t k = 0; k < n_fast; ++k) {
    const double t = static_cast<double>(k) * 0.02;
    msg::GridFrequency f;
    f.f_hz(50.0 - 0.1 * std::sin(t));
    Put(rec, f, kHppId, k, fast);
    msg::OperatorCommand op;
    op.agc_on(k > 20);
    op.p_frr_set_mw(0.5 * t);
    Put(rec, op, kHppId, k, fast);
    for (std::uint32_t meter : {kHppId, plants[0], plants[1]}) {
      msg::MeterSample m;
      m.p_mw(10.0 + std::cos(t * meter));
      m.f_hz(49.9 + 1e-3 * t);
      Put(rec, m, meter, k, fast);
    }
    for (const auto& a : sc.Assets()) {
      msg::AssetMeasurement am;
      am.p_mw(1.0 / 3.0 + t * a.id);
      am.soc_pu(0.5 + 1e-4 * static_cast<double>(k));
      am.status_code(static_cast<std::int32_t>(k % 3));
      Put(rec, am, a.id, k, fast);
      msg::AssetDiagnostics ad;
      ad.p_d_mw(std::exp(-t));
      ad.malfunction(k % 7 == 0);
      Put(rec, ad, a.id, k, fast);
    }
  }
  for (std::uint64_t k = 0; k < n_slow; ++k) {
    const double t = static_cast<double>(k) * 0.1;
    for (const auto& a : sc.Assets()) {
      msg::AssetReference ar;
      ar.p_ref_mw(2.0 + t);
      Put(rec, ar, a.id, k, slow);
    }
    for (std::uint32_t p : plants) {
      msg::PlantReference pr;
      pr.p_ref_mw(5.0 + t);
      Put(rec, pr, p, k, hppc);
      msg::PlantMeasurement pm;
      pm.p_mw(4.0 + std::sin(t));
      Put(rec, pm, p, k, slow);
      msg::PlantDiagnostics pd;
      pd.frob_estimate_mw(0.1 * t);
      Put(rec, pd, p, k, slow);
    }
    msg::PlantDiagnostics hd;
    hd.u_mw(3.0 - t);
    Put(rec, hd, kHppId, k, hppc);
  }
}

std::map<std::string, fs::path> FilesIn(const fs::path& dir) {
  std::map<std::string, fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out[e.path().filename().string()] = e.path();
  return out;
}

TEST(RecorderFileTest, GzipRecordDecodesToThePlainRecordByteForByte) {
  const Scenario gz_sc = ParseScenario(kScenario, "rec.yaml");
  const Scenario plain_sc = ParseScenario(kScenario + "record: {compress: false}\n", "rec.yaml");
  ASSERT_TRUE(gz_sc.record.compress);
  Recorder gz_rec(gz_sc), plain_rec(plain_sc);
  FillComplete(gz_sc, gz_rec);
  FillComplete(plain_sc, plain_rec);
  const fs::path gz_dir = FreshDir("gz"), plain_dir = FreshDir("plain");
  const RecordManifest gz_m = gz_rec.Write(gz_dir.string());
  const RecordManifest plain_m = plain_rec.Write(plain_dir.string());
  EXPECT_TRUE(gz_m.complete);
  EXPECT_TRUE(plain_m.complete);
  EXPECT_TRUE(gz_m.compressed);
  EXPECT_FALSE(plain_m.compressed);

  const auto gz_files = FilesIn(gz_dir / "record"), plain_files = FilesIn(plain_dir / "record");
  ASSERT_EQ(gz_files.size(), RecordTopicNames().size());
  ASSERT_EQ(plain_files.size(), RecordTopicNames().size());
  for (const auto& topic : RecordTopicNames()) {
    ASSERT_TRUE(gz_files.count(topic + ".csv.gz")) << topic;
    ASSERT_TRUE(plain_files.count(topic + ".csv")) << topic;
    const std::string plain = ReadBytes(plain_files.at(topic + ".csv"));
    const std::string raw = ReadBytes(gz_files.at(topic + ".csv.gz"));
    ASSERT_GE(raw.size(), 2u);
    EXPECT_EQ(static_cast<unsigned char>(raw[0]), 0x1f) << topic;  // gzip magic
    EXPECT_EQ(static_cast<unsigned char>(raw[1]), 0x8b) << topic;
    EXPECT_GT(plain.size(), 100u) << topic;
    EXPECT_EQ(Gunzip(gz_files.at(topic + ".csv.gz")), plain) << topic;
  }
  // The decoded header and rows are what the plain writer puts, e.g. the grid frequency file.
  const std::string grid = ReadBytes(plain_files.at("grid_frequency.csv"));
  EXPECT_EQ(grid.substr(0, grid.find('\n')), "stamp_ns,t_s,id,seq,f_hz,wall_send_ns,wall_recv_ns");
  EXPECT_EQ(std::count(grid.begin(), grid.end(), '\n'), 51);
  // Same rows give the same compressed bytes (two lockstep runs can be compared as files).
  Recorder again(gz_sc);
  FillComplete(gz_sc, again);
  const fs::path again_dir = FreshDir("gz_again");
  again.Write(again_dir.string());
  for (const auto& topic : RecordTopicNames()) {
    EXPECT_EQ(ReadBytes(again_dir / "record" / (topic + ".csv.gz")), ReadBytes(gz_dir / "record" / (topic + ".csv.gz")))
        << topic;
  }
}

TEST(RecorderFileTest, WritingOneFormRemovesTheOtherFromAnEarlierRun) {
  const Scenario plain_sc = ParseScenario(kScenario + "record: {compress: false}\n", "rec.yaml");
  const Scenario gz_sc = ParseScenario(kScenario, "rec.yaml");
  const fs::path dir = FreshDir("switch");
  Recorder a(plain_sc);
  FillComplete(plain_sc, a);
  a.Write(dir.string());
  ASSERT_TRUE(fs::exists(dir / "record" / "meter_sample.csv"));
  Recorder b(gz_sc);
  FillComplete(gz_sc, b);
  b.Write(dir.string());
  EXPECT_TRUE(fs::exists(dir / "record" / "meter_sample.csv.gz"));
  EXPECT_FALSE(fs::exists(dir / "record" / "meter_sample.csv"));
  EXPECT_EQ(FindRecordFile((dir / "record").string(), "meter_sample"), (dir / "record" / "meter_sample.csv.gz").string());
}

// Data rows of a record file per key: id -> seq numbers, in file order.
std::map<std::uint32_t, std::vector<std::uint64_t>> SeqsPerKey(const fs::path& file) {
  RecordLineReader in(file.string());
  std::string line;
  EXPECT_TRUE(in.Next(line));  // header
  std::map<std::uint32_t, std::vector<std::uint64_t>> out;
  while (in.Next(line)) {
    std::stringstream ss(line);
    std::string stamp, t, id, seq;
    std::getline(ss, stamp, ',');
    std::getline(ss, t, ',');
    std::getline(ss, id, ',');
    std::getline(ss, seq, ',');
    out[static_cast<std::uint32_t>(std::stoul(id))].push_back(std::stoull(seq));
  }
  return out;
}

TEST(RecorderFileTest, DecimationKeepsEveryKthSamplePerKeyAndTheRecordStaysComplete) {
  // 50 asset ticks per key with k = 3 -> ceil(50 / 3) = 17 rows per asset; 10 plant ticks with
  // k = 4 -> 3 rows per plant and for the HPPC's diagnostics.
  const Scenario sc = ParseScenario(kScenario + "record: {decimate: {asset_measurement: 3, plant_diagnostics: 4}}\n", "rec.yaml");
  Recorder rec(sc);
  FillComplete(sc, rec);
  const fs::path dir = FreshDir("decimated");
  const RecordManifest m = rec.Write(dir.string());
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(m.lost_samples, 0u);

  const auto am = SeqsPerKey(dir / "record" / "asset_measurement.csv.gz");
  ASSERT_EQ(am.size(), sc.Assets().size());
  for (const auto& [id, seqs] : am) {
    EXPECT_EQ(seqs.size(), 17u) << id;  // ceil(50 / 3)
    for (std::size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], 3 * i) << id;
  }
  const auto pd = SeqsPerKey(dir / "record" / "plant_diagnostics.csv.gz");
  ASSERT_EQ(pd.size(), 3u);  // HPPC (0), WPP, ESS
  for (const auto& [id, seqs] : pd) EXPECT_EQ(seqs, (std::vector<std::uint64_t>{0, 4, 8})) << id;
  // An undecimated topic keeps every sample.
  for (const auto& [id, seqs] : SeqsPerKey(dir / "record" / "asset_diagnostics.csv.gz")) EXPECT_EQ(seqs.size(), 50u) << id;

  // The manifest judges completeness on every sample and says what the file holds.
  for (const auto& t : m.topics) {
    EXPECT_EQ(t.lost, 0u) << t.topic;
    if (t.topic == "asset_measurement") {
      EXPECT_EQ(t.decimate, 3u);
      EXPECT_EQ(t.received, 50u * sc.Assets().size());
      EXPECT_EQ(t.written, 17u * sc.Assets().size());
    } else if (t.topic == "plant_diagnostics(hppc)") {
      EXPECT_EQ(t.decimate, 4u);
      EXPECT_EQ(t.written, 3u);
    } else if (t.topic == "asset_diagnostics") {
      EXPECT_EQ(t.decimate, 1u);
      EXPECT_EQ(t.written, t.received);
    }
  }
  const nlohmann::json summary = ComputeSummary(sc, rec, m, /*metrics=*/false);
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["record_files"]["format"], "csv.gz");
  EXPECT_EQ(summary["record_files"]["decimated"], (nlohmann::json{{"asset_measurement", 3}, {"plant_diagnostics", 4}}));
  bool found = false;
  for (const auto& f : summary["record_files"]["files"]) {
    if (f["topic"] == "asset_measurement") {
      found = true;
      EXPECT_EQ(f["rows"].get<std::uint64_t>(), 17u * sc.Assets().size());
      EXPECT_EQ(f["file"], "asset_measurement.csv.gz");
    }
  }
  EXPECT_TRUE(found);
  for (const auto& t : summary["record"]) {
    if (t["topic"] == "asset_measurement") {
      EXPECT_EQ(t["decimate"].get<int>(), 3);
    }
    if (t["topic"] == "meter_sample") {
      EXPECT_FALSE(t.contains("decimate"));
    }
  }
}

TEST(RecorderFileTest, DecimationDoesNotHideALostSample) {
  // The check still sees the undecimated samples: a sample missing between kept rows is lost.
  const Scenario sc = ParseScenario(kScenario + "record: {decimate: {grid_frequency: 5}}\n", "rec.yaml");
  Recorder all(sc);
  FillComplete(sc, all);
  all.SortAll();
  // dut gets the same samples except grid_frequency seq 7 (a sample the file would not keep).
  Recorder dut(sc);
  const auto copy = [&](const auto& v) {
    for (const auto& x : v) {
      if constexpr (std::is_same_v<std::decay_t<decltype(x.sample)>, msg::GridFrequency>) {
        if (x.sample.seq() == 7) continue;
      }
      dut.Record(typeid(x.sample), &x.sample, x.wall_recv_ns);
    }
  };
  copy(all.grid_frequency());
  copy(all.meter());
  copy(all.operator_command());
  copy(all.asset_measurement());
  copy(all.asset_diagnostics());
  copy(all.asset_reference());
  copy(all.plant_reference());
  copy(all.plant_measurement());
  copy(all.plant_diagnostics());
  const RecordManifest m = dut.Write(FreshDir("holed").string());
  EXPECT_FALSE(m.complete);
  EXPECT_EQ(m.lost_samples, 1u);
}

TEST(RecordLineReaderTest, ReadsPlainAndGzipFilesAndRefusesATruncatedOne) {
  const fs::path dir = FreshDir("reader");
  std::string text;
  for (int i = 0; i < 100000; ++i) text += std::to_string(i) + "," + std::to_string(i * 0.37) + "\n";
  text += "last line without newline";
  {
    RecordFileWriter plain((dir / "a.csv").string(), false, 0);
    plain.Append(text);
    plain.Close();
    RecordFileWriter gz((dir / "a.csv.gz").string(), true, 1);
    gz.Append(text);
    gz.Close();
  }
  for (const char* name : {"a.csv", "a.csv.gz"}) {
    RecordLineReader in((dir / name).string());
    std::string line, joined;
    int n = 0;
    while (in.Next(line)) {
      joined += line;
      joined += '\n';
      ++n;
    }
    EXPECT_EQ(n, 100001) << name;
    EXPECT_EQ(joined, text + "\n") << name;
  }
  // A gzip file cut short (a writer killed mid-write) is an error, not a silently short record.
  const std::string raw = ReadBytes(dir / "a.csv.gz");
  {
    std::ofstream cut(dir / "cut.csv.gz", std::ios::binary);
    cut.write(raw.data(), static_cast<std::streamsize>(raw.size() / 2));
  }
  RecordLineReader cut((dir / "cut.csv.gz").string());
  std::string line;
  EXPECT_THROW(
      {
        while (cut.Next(line)) {
        }
      },
      std::runtime_error);
  EXPECT_THROW(RecordLineReader((dir / "missing.csv").string()), std::runtime_error);
  EXPECT_THROW(RecordFileWriter((dir / "no_such_dir" / "x.csv.gz").string(), true, 1), std::runtime_error);
}

}  // namespace
}  // namespace hpp
