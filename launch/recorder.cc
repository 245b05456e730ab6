#include "launch/recorder.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <functional>
#include <set>
#include <stdexcept>

#include "launch/record_file.h"
#include "launch/two_workers.h"

namespace hpp {
namespace {

// ---- CSV row formatting ------------------------------------------------------------------------

// Appends `v` as text: integers in decimal, doubles as the shortest text that reads back as the
// same double (std::to_chars; "0.1", not "0.10000000000000001").
template <class N>
void AppendNumber(std::string& out, N v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, end);  // 32 chars hold any int64 and any shortest double (at most 24)
}

class Row {
 public:
  explicit Row(std::string& out) : out_(out) {}
  Row& Num(double v) {
    out_ += ',';
    AppendNumber(out_, v);
    return *this;
  }
  Row& Int(std::int64_t v) {
    out_ += ',';
    AppendNumber(out_, v);
    return *this;
  }
  Row& Bool(bool v) {
    out_ += v ? ",1" : ",0";
    return *this;
  }
  Row& Reserve(const msg::ReserveVector& r) { return Num(r.ffr_mw()).Num(r.fcr_mw()).Num(r.frr_mw()); }
  Row& Timing(const msg::FfrTiming& t) { return Num(t.rise_s()).Num(t.duration_s()).Num(t.fall_s()); }

 private:
  std::string& out_;
};

std::string ReserveColumns(const std::string& prefix) {
  return "," + prefix + "_ffr_mw," + prefix + "_fcr_mw," + prefix + "_frr_mw";
}

// Message-specific columns (between "stamp_ns,t_s,id,seq" and "wall_send_ns,wall_recv_ns").
std::string Columns(const msg::GridFrequency*) { return ",f_hz"; }
void Fields(Row& r, const msg::GridFrequency& m) { r.Num(m.f_hz()); }
std::string Columns(const msg::MeterSample*) { return ",p_mw,f_hz"; }
void Fields(Row& r, const msg::MeterSample& m) { r.Num(m.p_mw()).Num(m.f_hz()); }
std::string Columns(const msg::OperatorCommand*) { return ",agc_on,p_frr_set_mw"; }
void Fields(Row& r, const msg::OperatorCommand& m) { r.Bool(m.agc_on()).Num(m.p_frr_set_mw()); }
std::string Columns(const msg::AssetMeasurement*) {
  return ",p_mw,p_available_mw,p_min_mw,soc_pu,status,status_code,f_hz,p_setpoint_mw";
}
void Fields(Row& r, const msg::AssetMeasurement& m) {
  r.Num(m.p_mw()).Num(m.p_available_mw()).Num(m.p_min_mw()).Num(m.soc_pu()).Int(static_cast<std::int64_t>(m.status()));
  r.Int(m.status_code()).Num(m.f_hz()).Num(m.p_setpoint_mw());
}
std::string Columns(const msg::AssetDiagnostics*) { return ",p_d_mw,p_ffr_mw,p_fcr_mw,malfunction"; }
void Fields(Row& r, const msg::AssetDiagnostics& m) {
  r.Num(m.p_d_mw()).Num(m.p_ffr_mw()).Num(m.p_fcr_mw()).Bool(m.malfunction());
}
std::string Columns(const msg::AssetReference*) {
  return ",p_ref_mw" + ReserveColumns("reserve_up") + ReserveColumns("reserve_down") +
         ",t_ffr_rise_s,t_ffr_duration_s,t_ffr_fall_s,db_ffr_hz,db_fcr_hz,r_fcr_pu";
}
void Fields(Row& r, const msg::AssetReference& m) {
  r.Num(m.p_ref_mw()).Reserve(m.reserve_up()).Reserve(m.reserve_down()).Timing(m.t_ffr());
  r.Num(m.db_ffr_hz()).Num(m.db_fcr_hz()).Num(m.r_fcr_pu());
}
std::string Columns(const msg::PlantReference*) {
  return ",p_ref_mw" + ReserveColumns("reserve_up") + ReserveColumns("reserve_down") +
         ",t_ffr_rise_s,t_ffr_duration_s,t_ffr_fall_s,db_ffr_hz,db_fcr_hz,r_fcr_pu,p_offset_mw";
}
void Fields(Row& r, const msg::PlantReference& m) {
  r.Num(m.p_ref_mw()).Reserve(m.reserve_up()).Reserve(m.reserve_down()).Timing(m.t_ffr());
  r.Num(m.db_ffr_hz()).Num(m.db_fcr_hz()).Num(m.r_fcr_pu()).Num(m.p_offset_mw());
}
std::string Columns(const msg::PlantMeasurement*) {
  return ",p_mw,p_available_mw,p_min_mw" + ReserveColumns("reserve_capability_up") +
         ReserveColumns("reserve_capability_down") + ",y_d_hat_mw,p_ref_mw";
}
void Fields(Row& r, const msg::PlantMeasurement& m) {
  r.Num(m.p_mw()).Num(m.p_available_mw()).Num(m.p_min_mw()).Reserve(m.reserve_capability_up());
  r.Reserve(m.reserve_capability_down()).Num(m.y_d_hat_mw()).Num(m.p_ref_mw());
}
std::string Columns(const msg::PlantDiagnostics*) {
  return ",y_d_hat_mw,p_ref_mw,u_mw,frob_estimate_mw,y_d_model_mw,p_frr_mw";
}
void Fields(Row& r, const msg::PlantDiagnostics& m) {
  r.Num(m.y_d_hat_mw()).Num(m.p_ref_mw()).Num(m.u_mw()).Num(m.frob_estimate_mw()).Num(m.y_d_model_mw());
  r.Num(m.p_frr_mw());
}

template <class T>
void SortSamples(std::vector<Recorded<T>>& v) {
  std::stable_sort(v.begin(), v.end(), [](const Recorded<T>& a, const Recorded<T>& b) {
    if (a.sample.stamp_ns() != b.sample.stamp_ns()) return a.sample.stamp_ns() < b.sample.stamp_ns();
    if (a.sample.id() != b.sample.id()) return a.sample.id() < b.sample.id();
    return a.sample.seq() < b.sample.seq();
  });
}

// Decimation keeps the samples of producer ticks 0, k, 2k, ... of every key: the same instants
// for all keys of a topic, and the same rows in two runs even if one of them lost samples.
template <class T>
bool Kept(const T& m, std::uint32_t decimate) {
  return decimate <= 1 || static_cast<std::uint64_t>(m.seq()) % decimate == 0;
}

// Writes one topic's file (plain or gzip, RecordSpec) and returns the number of data rows.
template <class T>
std::uint64_t WriteCsv(const std::filesystem::path& path, const std::vector<Recorded<T>>& v, const RecordSpec& spec,
                       std::uint32_t decimate) {
  RecordFileWriter out(path.string(), spec.compress, spec.level);
  std::string line = "stamp_ns,t_s,id,seq" + Columns(static_cast<const T*>(nullptr)) + ",wall_send_ns,wall_recv_ns\n";
  out.Append(line);
  std::uint64_t rows = 0;
  for (const auto& rec : v) {
    const T& m = rec.sample;
    if (!Kept(m, decimate)) continue;
    line.clear();
    // t_s from the integer stamp (>= 0), exact to the nanosecond: whole seconds, '.', 9 digits.
    const std::int64_t ns = m.stamp_ns();
    AppendNumber(line, ns);
    line += ',';
    AppendNumber(line, ns / 1'000'000'000);
    char frac[16];
    const auto [frac_end, frac_ec] = std::to_chars(frac, frac + sizeof frac, ns % 1'000'000'000);
    line += '.';
    line.append(9 - static_cast<std::size_t>(frac_end - frac), '0');
    line.append(frac, frac_end);
    line += ',';
    AppendNumber(line, m.id());
    line += ',';
    AppendNumber(line, m.seq());
    Row row(line);
    Fields(row, m);
    row.Int(m.wall_send_ns()).Int(rec.wall_recv_ns);
    line += '\n';
    out.Append(line);
    ++rows;
  }
  out.Close();
  return rows;
}

// Seq k of a key is expected when tick k of its producer (offset 0: t_k = k·period) lies before
// the run end and outside the producer's absence windows (a scenario kill, host/topology.h).
bool SeqExpected(const NodeSchedule& producer, std::uint64_t seq, std::uint64_t per_key) {
  return seq < per_key && !producer.IsAbsent(producer.period * static_cast<std::int64_t>(seq));
}

template <class T>
TopicCompleteness CheckTopic(const std::string& topic, const std::vector<Recorded<T>>& v,
                             const std::vector<std::uint32_t>& keys, std::uint64_t per_key,
                             const std::map<std::uint32_t, NodeSchedule>& producer, std::uint32_t decimate) {
  TopicCompleteness c;
  c.topic = topic;
  c.received = v.size();
  c.decimate = std::max<std::uint32_t>(decimate, 1);
  for (const auto& r : v) c.written += Kept(r.sample, decimate) ? 1 : 0;
  for (auto key : keys) {
    const NodeSchedule& p = producer.at(key);
    for (std::uint64_t k = 0; k < per_key; ++k) c.expected += SeqExpected(p, k, per_key) ? 1 : 0;
  }
  std::map<std::uint32_t, std::set<std::uint64_t>> seen;
  const std::set<std::uint32_t> key_set(keys.begin(), keys.end());
  for (const auto& r : v) {
    const std::uint32_t key = r.sample.id();
    if (key_set.count(key) == 0 || !SeqExpected(producer.at(key), r.sample.seq(), per_key)) {
      ++c.unexpected;
      continue;
    }
    if (!seen[key].insert(r.sample.seq()).second) ++c.duplicates;
  }
  std::uint64_t got = 0;
  for (const auto& [k, s] : seen) got += s.size();
  c.lost = c.expected - got;
  return c;
}

std::uint64_t TicksBefore(SimTime end, SimTime period) {
  return static_cast<std::uint64_t>((end.ns() + period.ns() - 1) / period.ns());
}

}  // namespace

Recorder::Recorder(const Scenario& sc, Bus& bus) : Recorder(sc) { bus.SetRecordSink(this); }

Recorder::Recorder(const Scenario& sc) : scenario_(sc), topology_(sc) {
  const SimTime end = sc.timing.duration;
  const std::uint64_t n_grid = TicksBefore(end, topology_.grid_schedule.period);
  const std::uint64_t n_asset = TicksBefore(end, topology_.asset_schedule.period);
  const std::uint64_t n_plant = TicksBefore(end, topology_.plant_schedule.period);
  const std::uint64_t n_hppc = TicksBefore(end, topology_.hppc_schedule.period);
  std::vector<std::uint32_t> asset_ids, plant_ids, meter_ids{kHppId};
  for (const auto& a : sc.Assets()) asset_ids.push_back(a.id);
  for (PlantId p : topology_.plants) {
    plant_ids.push_back(PlantEntityId(p));
    meter_ids.push_back(PlantEntityId(p));
  }
  // Producer of each key (with its absence windows) per topic.
  const auto of = [&](const std::vector<std::uint32_t>& keys, auto producer_of) {
    std::map<std::uint32_t, NodeSchedule> m;
    for (auto k : keys) m[k] = topology_.ScheduleOf(producer_of(k));
    return m;
  };
  const auto grid = [](std::uint32_t) { return kGridNodeId; };
  const auto self = [](std::uint32_t k) { return k; };
  const auto hppc = [](std::uint32_t) { return kHppcNodeId; };
  const auto plant_of = [](std::uint32_t asset) { return PlantEntityId(PlantOfAsset(asset)); };
  expected_["grid_frequency"] = {{kHppId}, n_grid, of({kHppId}, grid)};
  expected_["meter_sample"] = {meter_ids, n_grid, of(meter_ids, grid)};
  expected_["operator_command"] = {{kHppId}, n_grid, of({kHppId}, grid)};
  expected_["asset_measurement"] = {asset_ids, n_asset, of(asset_ids, self)};
  expected_["asset_diagnostics"] = {asset_ids, n_asset, of(asset_ids, self)};
  expected_["asset_reference"] = {asset_ids, n_plant, of(asset_ids, plant_of)};
  expected_["plant_reference"] = {plant_ids, n_hppc, of(plant_ids, hppc)};
  expected_["plant_measurement"] = {plant_ids, n_plant, of(plant_ids, self)};
  expected_["plant_diagnostics_plants"] = {plant_ids, n_plant, of(plant_ids, self)};
  expected_["plant_diagnostics_hppc"] = {{kHppId}, n_hppc, of({kHppId}, hppc)};
  for (const auto& [name, e] : expected_) {
    for (auto k : e.keys) {
      for (std::uint64_t i = 0; i < e.per_key; ++i) expected_total_ += SeqExpected(e.producer.at(k), i, e.per_key) ? 1 : 0;
    }
  }
}

template <>
std::vector<Recorded<msg::GridFrequency>>& Recorder::Samples() { return grid_frequency_; }
template <>
std::vector<Recorded<msg::MeterSample>>& Recorder::Samples() { return meter_; }
template <>
std::vector<Recorded<msg::OperatorCommand>>& Recorder::Samples() { return operator_; }
template <>
std::vector<Recorded<msg::AssetMeasurement>>& Recorder::Samples() { return asset_measurement_; }
template <>
std::vector<Recorded<msg::AssetDiagnostics>>& Recorder::Samples() { return asset_diagnostics_; }
template <>
std::vector<Recorded<msg::AssetReference>>& Recorder::Samples() { return asset_reference_; }
template <>
std::vector<Recorded<msg::PlantReference>>& Recorder::Samples() { return plant_reference_; }
template <>
std::vector<Recorded<msg::PlantMeasurement>>& Recorder::Samples() { return plant_measurement_; }
template <>
std::vector<Recorded<msg::PlantDiagnostics>>& Recorder::Samples() { return plant_diagnostics_; }

void Recorder::Record(std::type_index type, const void* sample, std::int64_t wall_ns) {
  VisitRecordedType(type, [&]<class T>() { Samples<T>().push_back({*static_cast<const T*>(sample), wall_ns}); });
}

std::uint64_t Recorder::total_samples() const {
  return grid_frequency_.size() + meter_.size() + operator_.size() + asset_measurement_.size() +
         asset_diagnostics_.size() + asset_reference_.size() + plant_reference_.size() +
         plant_measurement_.size() + plant_diagnostics_.size();
}

RecordManifest Recorder::Check() const {
  RecordManifest m;
  // `file`: the record file of the topic (its decimation applies).
  auto add = [&](const std::string& topic, const auto& v, const Expectation& e, const std::string& file) {
    m.topics.push_back(CheckTopic(topic, v, e.keys, e.per_key, e.producer, scenario_.record.DecimationOf(file)));
  };
  add("grid_frequency", grid_frequency_, expected_.at("grid_frequency"), "grid_frequency");
  add("meter_sample", meter_, expected_.at("meter_sample"), "meter_sample");
  add("operator_command", operator_, expected_.at("operator_command"), "operator_command");
  add("asset_measurement", asset_measurement_, expected_.at("asset_measurement"), "asset_measurement");
  add("asset_diagnostics", asset_diagnostics_, expected_.at("asset_diagnostics"), "asset_diagnostics");
  add("asset_reference", asset_reference_, expected_.at("asset_reference"), "asset_reference");
  add("plant_reference", plant_reference_, expected_.at("plant_reference"), "plant_reference");
  add("plant_measurement", plant_measurement_, expected_.at("plant_measurement"), "plant_measurement");
  // Plant diagnostics come from two producer kinds with different periods.
  std::vector<Recorded<msg::PlantDiagnostics>> plants, hppc;
  for (const auto& r : plant_diagnostics_) (r.sample.id() == kHppId ? hppc : plants).push_back(r);
  add("plant_diagnostics", plants, expected_.at("plant_diagnostics_plants"), "plant_diagnostics");
  add("plant_diagnostics(hppc)", hppc, expected_.at("plant_diagnostics_hppc"), "plant_diagnostics");
  for (const auto& t : m.topics) {
    m.lost_samples += t.lost;
    if (t.lost != 0 || t.duplicates != 0 || t.unexpected != 0) m.complete = false;
  }
  return m;
}

bool Recorder::HasEverything() const {
  if (!MayBeComplete()) return false;
  return Check().complete;
}

void Recorder::SortAll() {
  SortSamples(grid_frequency_);
  SortSamples(meter_);
  SortSamples(operator_);
  SortSamples(asset_measurement_);
  SortSamples(asset_diagnostics_);
  SortSamples(asset_reference_);
  SortSamples(plant_reference_);
  SortSamples(plant_measurement_);
  SortSamples(plant_diagnostics_);
}

RecordManifest Recorder::Write(const std::string& dir) {
  const auto started = std::chrono::steady_clock::now();
  const std::filesystem::path rec = std::filesystem::path(dir) / "record";
  std::filesystem::create_directories(rec);
  const RecordSpec& spec = scenario_.record;
  // One job per topic file: sort its samples, write them; on two threads, the largest first.
  struct Job {
    std::size_t samples = 0;
    std::size_t index = 0;  // in the manifest's file list
    std::function<RecordFileEntry()> run;
  };
  std::vector<Job> jobs;
  const auto add = [&](const std::string& topic, auto& samples) {
    jobs.push_back({samples.size(), jobs.size(), [&rec, &spec, topic, &samples] {
                      SortSamples(samples);
                      // A file of the other form left by an earlier run would shadow or contradict this one.
                      std::error_code ec;
                      std::filesystem::remove(rec / RecordFileName(topic, !spec.compress), ec);
                      const std::uint32_t k = spec.DecimationOf(topic);
                      const std::string name = RecordFileName(topic, spec.compress);
                      const std::uint64_t rows = WriteCsv(rec / name, samples, spec, k);
                      return RecordFileEntry{topic, name, rows, k};
                    }});
  };
  add("grid_frequency", grid_frequency_);
  add("meter_sample", meter_);
  add("operator_command", operator_);
  add("asset_measurement", asset_measurement_);
  add("asset_diagnostics", asset_diagnostics_);
  add("asset_reference", asset_reference_);
  add("plant_reference", plant_reference_);
  add("plant_measurement", plant_measurement_);
  add("plant_diagnostics", plant_diagnostics_);
  std::stable_sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.samples > b.samples; });
  std::vector<RecordFileEntry> entries(jobs.size());
  RunOnTwoWorkers(jobs.size(), [&](std::size_t n, int) { entries[jobs[n].index] = jobs[n].run(); });
  RecordManifest manifest = Check();
  manifest.compressed = spec.compress;
  manifest.files = std::move(entries);
  manifest.write_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return manifest;
}

}  // namespace hpp
