#include "launch/view_replay.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string_view>
#include <typeindex>

#include "idl/hpp_msgs.h"
#include "launch/record_file.h"

namespace hpp {
namespace {

namespace fs = std::filesystem;

// The columns of one record file by name, and the fields of the current row.
class CsvRow {
 public:
  explicit CsvRow(const std::string& header) {
    std::size_t i = 0;
    Split(header);
    for (const auto& f : fields_) index_[std::string(f)] = i++;
  }
  bool Parse(const std::string& line) {
    Split(line);
    return fields_.size() == index_.size();
  }
  bool Has(const std::string& name) const { return index_.count(name) > 0; }
  double Num(const std::string& name) const {
    const auto it = index_.find(name);
    if (it == index_.end()) return 0.0;
    const std::string_view f = fields_[it->second];
    double v = 0.0;
    std::from_chars(f.data(), f.data() + f.size(), v);
    return v;
  }
  std::int64_t Int(const std::string& name) const {
    const auto it = index_.find(name);
    if (it == index_.end()) return 0;
    const std::string_view f = fields_[it->second];
    std::int64_t v = 0;
    std::from_chars(f.data(), f.data() + f.size(), v);
    return v;
  }

 private:
  void Split(const std::string& line) {
    fields_.clear();
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      fields_.emplace_back(line.data() + start, (comma == std::string::npos ? line.size() : comma) - start);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  std::map<std::string, std::size_t> index_;
  std::vector<std::string_view> fields_;
};

template <class T>
void Common(T& m, const CsvRow& r) {
  m.id(static_cast<std::uint32_t>(r.Int("id")));
  m.stamp_ns(r.Int("stamp_ns"));
  m.seq(static_cast<std::uint64_t>(r.Int("seq")));
  m.wall_send_ns(r.Int("wall_send_ns"));
}

void Fill(msg::GridFrequency& m, const CsvRow& r) { m.f_hz(r.Num("f_hz")); }
void Fill(msg::MeterSample& m, const CsvRow& r) {
  m.p_mw(r.Num("p_mw"));
  m.f_hz(r.Num("f_hz"));
}
void Fill(msg::PlantDiagnostics& m, const CsvRow& r) {
  m.y_d_hat_mw(r.Num("y_d_hat_mw"));
  m.p_ref_mw(r.Num("p_ref_mw"));
  m.u_mw(r.Num("u_mw"));
  m.frob_estimate_mw(r.Num("frob_estimate_mw"));
  m.y_d_model_mw(r.Num("y_d_model_mw"));
  m.p_frr_mw(r.Num("p_frr_mw"));
}
void Fill(msg::AssetMeasurement& m, const CsvRow& r) {
  m.p_mw(r.Num("p_mw"));
  m.p_available_mw(r.Num("p_available_mw"));
  m.p_min_mw(r.Num("p_min_mw"));
  m.soc_pu(r.Num("soc_pu"));
  m.status(static_cast<msg::AssetStatus>(r.Int("status")));
  m.status_code(static_cast<std::uint32_t>(r.Int("status_code")));
  m.f_hz(r.Num("f_hz"));
  m.p_setpoint_mw(r.Num("p_setpoint_mw"));
}
void Fill(msg::AssetDiagnostics& m, const CsvRow& r) {
  m.p_d_mw(r.Num("p_d_mw"));
  m.p_ffr_mw(r.Num("p_ffr_mw"));
  m.p_fcr_mw(r.Num("p_fcr_mw"));
  m.malfunction(r.Int("malfunction") != 0);
}

template <class T>
void LoadTopic(const std::string& record_dir, const std::string& topic, LiveState& state, ReplayLoad& out) {
  const std::string path = FindRecordFile(record_dir, topic);
  if (!fs::exists(path)) {
    out.notes.push_back(path + ": missing");
    return;
  }
  try {
    RecordLineReader in(path);
    std::string line;
    if (!in.Next(line)) {
      out.notes.push_back(path + ": empty");
      return;
    }
    CsvRow row(line);
    for (const char* needed : {"stamp_ns", "id", "seq"}) {
      if (!row.Has(needed)) {
        out.notes.push_back(path + ": no column " + needed);
        return;
      }
    }
    std::uint64_t bad = 0;
    while (in.Next(line)) {
      if (!row.Parse(line)) {
        ++bad;
        continue;
      }
      T m;
      Common(m, row);
      Fill(m, row);
      state.Record(std::type_index(typeid(T)), &m, m.wall_send_ns());
      ++out.rows;
    }
    if (bad > 0) out.notes.push_back(path + ": " + std::to_string(bad) + " malformed line(s) skipped");
  } catch (const std::exception& e) {
    out.notes.push_back(std::string(e.what()) + " (the rows before it are shown)");
  }
}

}  // namespace

ReplayLoad LoadRunIntoState(const std::string& run_dir, LiveState& state) {
  ReplayLoad out;
  const std::string record_dir = run_dir + "/record";
  if (!fs::is_directory(record_dir)) throw std::runtime_error(record_dir + ": no record folder (not a run folder?)");
  // The asset and plant topics first, the grid frequency (the view's clock) last: the ground
  // truth sums of a step are complete before the clock passes them.
  LoadTopic<msg::AssetDiagnostics>(record_dir, "asset_diagnostics", state, out);
  LoadTopic<msg::AssetMeasurement>(record_dir, "asset_measurement", state, out);
  LoadTopic<msg::PlantDiagnostics>(record_dir, "plant_diagnostics", state, out);
  LoadTopic<msg::MeterSample>(record_dir, "meter_sample", state, out);
  LoadTopic<msg::GridFrequency>(record_dir, "grid_frequency", state, out);
  state.FlushPending();
  if (out.rows == 0) throw std::runtime_error(record_dir + ": no sample in the record files");
  const std::string summary_path = run_dir + "/summary.json";
  std::ifstream in(summary_path);
  if (in) {
    try {
      nlohmann::json s = nlohmann::json::parse(in);
      if (s.contains("wall_time_s") && s["wall_time_s"].is_number()) state.SetWallSeconds(s["wall_time_s"].get<double>());
      state.SetSummary(std::move(s));
    } catch (const std::exception& e) {
      out.notes.push_back(summary_path + ": " + e.what());
    }
  } else {
    out.notes.push_back(summary_path + ": missing (no verdicts shown)");
  }
  return out;
}

}  // namespace hpp
