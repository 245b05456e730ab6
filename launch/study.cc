#include "launch/study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "core/config/config_node.h"
#include "core/scenario/scenario.h"
#include "launch/record_file.h"
#include "launch/run_summary.h"

namespace hpp {

namespace fs = std::filesystem;

namespace {

std::string Substitute(const std::string& templ, const std::string& value) {
  std::string out = templ;
  for (std::size_t at = out.find("{}"); at != std::string::npos; at = out.find("{}", at + value.size())) {
    out.replace(at, 2, value);
  }
  return out;
}

std::string Sanitize(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-';
    out += ok ? c : '_';
  }
  return out;
}

StudyVariable ParseSweepOption(const std::string& option) {
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= option.size()) {
    throw ConfigError("--sweep " + option + ": expected key.path=v1,v2,...");
  }
  StudyVariable v;
  v.name = option.substr(0, eq);
  std::stringstream in(option.substr(eq + 1));
  for (std::string item; std::getline(in, item, ',');) {
    if (item.empty()) throw ConfigError("--sweep " + option + ": empty value in the list");
    v.values.push_back(item);
  }
  v.sets = {v.name + "={}"};
  return v;
}

void CheckSpec(const StudySpec& spec, const std::string& where) {
  if (spec.variables.empty()) throw ConfigError(where + ": a study needs at least one variable (or --sweep)");
  for (std::size_t i = 0; i < spec.variables.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (spec.variables[i].name == spec.variables[j].name) {
        throw ConfigError(where + ": variable '" + spec.variables[i].name + "' is given twice");
      }
    }
  }
  for (const auto& [name, value] : spec.reference) {
    const auto it = std::find_if(spec.variables.begin(), spec.variables.end(),
                                 [&](const StudyVariable& v) { return v.name == name; });
    if (it == spec.variables.end()) {
      throw ConfigError(where + ": reference names '" + name + "', which is not a variable of the study");
    }
    bool found = false;
    for (std::size_t i = 0; i < it->values.size(); ++i) found = found || it->Label(i) == value;
    if (!found) {
      throw ConfigError(where + ": reference " + name + "=" + value + " is not among the values of '" + name + "'");
    }
  }
}

}  // namespace

bool IsStudyFile(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  return root.Has("study");
}

StudySpec LoadStudy(const std::string& path) {
  ConfigNode root = ConfigNode::LoadFile(path);
  const ConfigNode s = root.Child("study");
  StudySpec spec;
  spec.source_path = path;
  spec.name = s.String("name");
  if (spec.name.empty() || Sanitize(spec.name) != spec.name) s.Fail("name", "expected a plain name (letters, digits, . -)");
  spec.title = s.String("title", spec.name);
  const std::string base = s.String("scenario");
  spec.scenario_path = (fs::path(path).parent_path() / base).lexically_normal().string();
  if (!fs::exists(spec.scenario_path)) s.Fail("scenario", "file not found: " + spec.scenario_path);
  if (s.Has("set")) spec.sets = s.Strings("set");
  const ConfigNode vars = s.Child("variables");
  for (const std::string& name : vars.Keys()) {
    const ConfigNode v = vars.Child(name);
    StudyVariable sv;
    sv.name = name;
    sv.values = v.Strings("values");
    sv.sets = v.Strings("sets");
    if (sv.values.empty()) v.Fail("values", "expected at least one value");
    if (v.Has("labels")) {
      sv.labels = v.Strings("labels");
      if (sv.labels.size() != sv.values.size()) v.Fail("labels", "expected one label per value");
    }
    for (const auto& t : sv.sets) {
      if (t.find('=') == std::string::npos || t.front() == '=') {
        v.Fail("sets", "each entry must look like key.path=...{}... (or key.path=constant), got '" + t + "'");
      }
    }
    spec.variables.push_back(std::move(sv));
  }
  if (const auto ref = s.OptionalChild("reference")) {
    for (const std::string& k : ref->Keys()) spec.reference[k] = ref->String(k);
  }
  spec.deviation_meter = s.Choice("deviation_meter", "hpp", {"hpp", "wpp", "spp", "ess"});
  if (s.Has("latency_columns")) spec.latency_columns = s.Strings("latency_columns");
  if (const auto paper = s.OptionalChild("paper")) {
    spec.paper_source = paper->String("source", "");
    spec.paper_metric = paper->String("metric");
    for (const auto& row : paper->Sequence("rows")) {
      PaperRow pr;
      for (const std::string& k : row.Keys()) {
        if (k == "value") continue;
        pr.variables[k] = row.String(k);
      }
      pr.value = row.Number("value");
      spec.paper_rows.push_back(std::move(pr));
    }
  }
  root.Finish();
  CheckSpec(spec, path);
  return spec;
}

StudySpec SweepStudy(const std::string& scenario_path, const std::vector<std::string>& sweeps) {
  StudySpec spec;
  spec.scenario_path = scenario_path;
  spec.name = Sanitize(fs::path(scenario_path).stem().string()) + "-sweep";
  spec.title = "sweep of " + scenario_path;
  AddSweeps(spec, sweeps);
  CheckSpec(spec, "--sweep");
  return spec;
}

void AddSweeps(StudySpec& spec, const std::vector<std::string>& sweeps) {
  for (const auto& option : sweeps) {
    StudyVariable v = ParseSweepOption(option);
    auto same = std::find_if(spec.variables.begin(), spec.variables.end(),
                             [&](const StudyVariable& x) { return x.name == v.name; });
    if (same != spec.variables.end()) {
      same->values = v.values;  // the command line replaces the file's values
      same->labels.clear();
    } else {
      spec.variables.push_back(std::move(v));
    }
  }
}

std::vector<StudyCase> ExpandStudy(const StudySpec& spec) {
  std::vector<StudyCase> cases;
  std::vector<std::size_t> digit(spec.variables.size(), 0);
  const auto case_of = [&](const std::vector<std::size_t>& d) {
    std::size_t index = 0;
    for (std::size_t i = 0; i < d.size(); ++i) index = index * spec.variables[i].values.size() + d[i];
    return static_cast<int>(index);
  };
  while (true) {
    StudyCase c;
    c.index = static_cast<int>(cases.size());
    c.overrides = spec.sets;
    std::string folder = fmt::format("cases/{:02d}", c.index);
    for (std::size_t i = 0; i < spec.variables.size(); ++i) {
      const StudyVariable& v = spec.variables[i];
      const std::string& value = v.values[digit[i]];
      c.values.emplace_back(v.name, v.Label(digit[i]));
      for (const auto& t : v.sets) c.overrides.push_back(Substitute(t, value));
      folder.append(1, '_').append(Sanitize(v.name.substr(v.name.rfind('.') + 1)));
      folder.append(1, '=').append(Sanitize(v.Label(digit[i])));
    }
    c.folder = folder;
    if (!spec.reference.empty()) {
      std::vector<std::size_t> ref = digit;
      for (std::size_t i = 0; i < spec.variables.size(); ++i) {
        const auto it = spec.reference.find(spec.variables[i].name);
        if (it == spec.reference.end()) continue;
        for (std::size_t k = 0; k < spec.variables[i].values.size(); ++k) {
          if (spec.variables[i].Label(k) == it->second) ref[i] = k;
        }
      }
      c.reference_index = case_of(ref);
    }
    try {
      (void)LoadScenario(spec.scenario_path, c.overrides);
    } catch (const ConfigError& e) {
      throw ConfigError("case " + std::to_string(c.index) + " (" + c.folder + "): " + e.what());
    }
    cases.push_back(std::move(c));
    // Next combination (last variable fastest).
    std::size_t i = spec.variables.size();
    while (i > 0) {
      --i;
      if (++digit[i] < spec.variables[i].values.size()) break;
      digit[i] = 0;
      if (i == 0) return cases;
    }
    if (spec.variables.empty()) return cases;
  }
}

Series ReadMeterSeries(const std::string& run_dir, unsigned meter_id) {
  const std::string path = FindRecordFile(run_dir + "/record", "meter_sample");  // .csv.gz or .csv
  RecordLineReader in(path);
  std::string line;
  in.Next(line);
  std::vector<std::string> header;
  {
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  }
  const auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(path + ": no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t c_t = col("t_s"), c_id = col("id"), c_p = col("p_mw");
  std::vector<std::pair<double, double>> samples;
  std::vector<std::string> cells;
  int line_no = 1;
  while (in.Next(line)) {
    ++line_no;
    cells.clear();
    std::stringstream r(line);
    for (std::string c; std::getline(r, c, ',');) cells.push_back(c);
    if (cells.size() != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(header.size()) +
                               " cells, got " + std::to_string(cells.size()));
    }
    if (std::stoul(cells[c_id]) != meter_id) continue;
    samples.emplace_back(std::stod(cells[c_t]), std::stod(cells[c_p]));
  }
  std::sort(samples.begin(), samples.end());
  Series out;
  for (const auto& [t, p] : samples) {
    out.t_s.push_back(t);
    out.v.push_back(p);
  }
  return out;
}

namespace {

unsigned MeterId(const std::string& meter) {
  if (meter == "hpp") return kHppId;
  if (meter == "wpp") return PlantEntityId(PlantId::kWpp);
  if (meter == "spp") return PlantEntityId(PlantId::kSpp);
  return PlantEntityId(PlantId::kEss);
}

// Copies a summary value (number, bool, string, null) into the row; missing stays missing.
void Take(nlohmann::json& row, const std::string& column, const nlohmann::json& summary, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  if (summary.contains(p)) row[column] = summary.at(p);
}

}  // namespace

nlohmann::json CaseRow(const StudySpec& spec, const StudyCase& c, const std::string& study_dir,
                       const std::vector<StudyCase>& cases) {
  nlohmann::json row = nlohmann::json::object();
  row["case"] = c.index;
  for (const auto& [name, value] : c.values) row[name] = value;
  const std::string dir = study_dir + "/" + c.folder;
  nlohmann::json summary;
  {
    std::ifstream in(dir + "/summary.json");
    if (!in) {
      row["complete"] = false;
      row["error"] = "no summary.json";
      return row;
    }
    in >> summary;
  }
  Take(row, "complete", summary, "/complete");
  Take(row, "rise_time_s", summary, "/rise_time_s");
  Take(row, "response_peak_mw", summary, "/response_peak_mw");
  Take(row, "nadir_hz", summary, "/nadir_hz");
  Take(row, "rocof_max_hz_per_s", summary, "/rocof_max_hz_per_s");
  if (summary.contains("frob_rmse_mw")) {
    for (const auto& [k, v] : summary["frob_rmse_mw"].items()) row["frob_rmse_" + k + "_mw"] = v;
  }
  Take(row, "counteraction_mwh", summary, "/counteraction_total_mwh");
  Take(row, "response_energy_30s_mws", summary, "/response_energy_30s_mws");
  Take(row, "tracking_rms_mw", summary, "/tracking_rms_mw");
  if (summary.contains("stability")) {
    for (const auto& [k, v] : summary["stability"].items()) {
      if (v.is_object() && v.contains("verdict")) row["stability_" + k] = v["verdict"];
    }
  }
  // Nordic checks (run_summary.h): pass/fail and the measured value of each, ground truth first.
  Take(row, "nordic_pass", summary, "/nordic/pass");
  Take(row, "nordic_ffr_pass", summary, "/nordic/ffr/ground_truth/pass");
  Take(row, "nordic_ffr_activation_s", summary, "/nordic/ffr/ground_truth/activation_time_s/measured");
  Take(row, "nordic_ffr_poc_activation_s", summary, "/nordic/ffr/poc/activation_time_s/measured");
  Take(row, "nordic_ffr_support_s", summary, "/nordic/ffr/ground_truth/support_duration_s/measured");
  Take(row, "nordic_fcr_pass", summary, "/nordic/fcr_d/ground_truth/pass");
  Take(row, "nordic_fcr_t50_s", summary, "/nordic/fcr_d/ground_truth/t50_s/measured");
  Take(row, "nordic_fcr_t100_s", summary, "/nordic/fcr_d/ground_truth/t100_s/measured");
  Take(row, "lost_samples", summary, "/lost_samples");
  for (const auto& cls : spec.latency_columns) {
    if (!summary.contains("latency_ms") || !summary["latency_ms"].contains(cls)) continue;
    const auto& l = summary["latency_ms"][cls];
    for (const char* k : {"p50", "p99", "max", "injected_mean"}) {
      if (l.contains(k)) row["latency_" + cls + "_" + k + "_ms"] = l[k];
    }
  }
  if (summary.contains("overruns") && summary["overruns"].is_object()) {
    std::int64_t total = 0;
    for (const auto& [node, n] : summary["overruns"].items()) {
      (void)node;
      if (n.is_number_integer()) total += n.get<std::int64_t>();
    }
    row["overruns_total"] = total;
  }
  if (c.reference_index && *c.reference_index != c.index) {
    const std::string ref_dir = study_dir + "/" + cases.at(static_cast<std::size_t>(*c.reference_index)).folder;
    try {
      const unsigned id = MeterId(spec.deviation_meter);
      const auto [a, b] = OnCommonTimes(ReadMeterSeries(dir, id), ReadMeterSeries(ref_dir, id));
      const double t_from = summary.value("event_t_s", 0.0);
      constexpr double kEnd = std::numeric_limits<double>::infinity();
      if (!a.t_s.empty() && a.t_s.back() >= t_from) {  // else no shared sample after the event
        row["deviation_rms_mw"] = Rmse(a, b, t_from, kEnd);
        row["deviation_max_mw"] = MaxAbsDifference(a, b, t_from, kEnd);
      }
    } catch (const std::exception& e) {
      row["deviation_error"] = e.what();
    }
  } else if (c.reference_index) {
    row["deviation_rms_mw"] = 0.0;
    row["deviation_max_mw"] = 0.0;
  }
  return row;
}

namespace {

std::string Cell(const nlohmann::json& v) {
  if (v.is_null()) return "n/a";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    return fmt::format("{:.6g}", v.get<double>());
  }
  return v.dump();
}

std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void WriteStudyTable(const StudySpec& spec, const std::vector<StudyCase>& cases,
                     const std::vector<nlohmann::json>& rows, const std::string& study_dir) {
  std::vector<std::string> columns;
  for (const auto& r : rows) {
    for (const auto& [k, v] : r.items()) {
      (void)v;
      if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
    }
  }
  // nlohmann::json orders keys alphabetically: case and the variables first, then the metrics in
  // the order a reader looks for them, then the rest.
  std::vector<std::string> ordered = {"case"};
  for (const auto& v : spec.variables) ordered.push_back(v.name);
  const char* const kFirst[] = {"complete", "rise_time_s", "deviation_rms_mw", "deviation_max_mw", "response_peak_mw", "nadir_hz",
                                "rocof_max_hz_per_s", "response_energy_30s_mws", "counteraction_mwh"};
  const auto add = [&](const std::string& c) {
    if (std::find(columns.begin(), columns.end(), c) != columns.end() &&
        std::find(ordered.begin(), ordered.end(), c) == ordered.end()) {
      ordered.push_back(c);
    }
  };
  for (const char* c : kFirst) add(c);
  for (const char* prefix : {"latency_", "overruns_", "frob_rmse_", "stability_", "nordic_"}) {
    for (const auto& c : columns) {
      if (c.rfind(prefix, 0) == 0) add(c);
    }
  }
  for (const auto& c : columns) add(c);
  std::ofstream csv(study_dir + "/table.csv"), md(study_dir + "/table.md");
  if (!csv || !md) throw std::runtime_error("cannot write the table in " + study_dir);
  for (std::size_t i = 0; i < ordered.size(); ++i) csv << (i ? "," : "") << CsvCell(ordered[i]);
  csv << "\n";
  md << "| " ;
  for (std::size_t i = 0; i < ordered.size(); ++i) md << (i ? " | " : "") << ordered[i];
  md << " |\n|";
  for (std::size_t i = 0; i < ordered.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < ordered.size(); ++i) {
      const std::string cell = r.contains(ordered[i]) ? Cell(r[ordered[i]]) : "";
      csv << (i ? "," : "") << CsvCell(cell);
      md << (i ? " | " : "| ") << cell;
    }
    csv << "\n";
    md << " |\n";
  }
  nlohmann::json study;
  study["name"] = spec.name;
  study["title"] = spec.title;
  study["source"] = spec.source_path;
  study["scenario"] = spec.scenario_path;
  study["set"] = spec.sets;
  study["deviation_meter"] = spec.deviation_meter;
  study["reference"] = spec.reference;
  nlohmann::json vars = nlohmann::json::array();
  for (const auto& v : spec.variables) vars.push_back({{"name", v.name}, {"values", v.values}, {"labels", v.labels}, {"sets", v.sets}});
  study["variables"] = vars;
  nlohmann::json cs = nlohmann::json::array();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [k, v] : cases[i].values) values[k] = v;
    cs.push_back({{"index", cases[i].index},
                  {"folder", cases[i].folder},
                  {"values", values},
                  {"overrides", cases[i].overrides},
                  {"reference", cases[i].reference_index ? nlohmann::json(*cases[i].reference_index) : nlohmann::json()},
                  {"row", i < rows.size() ? rows[i] : nlohmann::json()}});
  }
  study["cases"] = cs;
  study["columns"] = ordered;
  if (!spec.paper_metric.empty()) {
    nlohmann::json prow = nlohmann::json::array();
    for (const auto& r : spec.paper_rows) prow.push_back({{"variables", r.variables}, {"value", r.value}});
    study["paper"] = {{"source", spec.paper_source}, {"metric", spec.paper_metric}, {"rows", prow}};
  }
  WriteJson(study_dir + "/study.json", study);
}

}  // namespace hpp
