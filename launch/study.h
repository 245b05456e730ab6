#pragma once
// Studies and sweeps (issue #6, SPEC §8 "Sweeps produce one table"): one base scenario, a few
// variables, every combination of their values run as its own case (a normal run folder), and one
// table with a row per case.
//
// A study file (launch/studies/*.yaml) has one top-level key, `study`:
//   study:
//     name: delay_comparison                # folder and report name
//     title: "..."                          # one line for the report
//     scenario: ../benchmark_wpp_ess.yaml   # base scenario, relative to the study file
//     set: ["duration_s=60", ...]           # overrides applied to every case (like --set)
//     variables:                            # swept, in this order (the first varies slowest)
//       architecture:
//         values: [distributed, centralized]
//         sets: ["hpp.architecture={}"]     # scenario overrides; {} is replaced by the value
//                                           # (an entry without {} is set in every case of it)
//       T_cd_s:
//         values: [0, 0.1, 1, 2]
//         sets: ["links.plant->asset.delay_s={}"]
//       (a value may be a whole YAML map, "{t_cc_msc_s: 0.1, kp_pc_msc: 0.15}", with
//        `labels: [upper, ...]` naming each value for tables and folders)
//     reference: {strategy: open_loop}      # optional: the case each case is compared with
//     deviation_meter: hpp                  # meter compared against the reference (hpp|wpp|spp|ess)
//     latency_columns: [plant->asset]       # real-time studies: measured one-way latency p50/p99
//                                           # and the injected mean of these link classes
//     paper:                                # optional: the paper's numbers for the report
//       source: "Table I"
//       metric: rise_time_s
//       rows: [{architecture: distributed, T_cd_s: 0, value: 1.9}, ...]
// `hpp_launch SCENARIO --sweep key=v1,v2` makes the same from a plain scenario: a variable named
// `key` that sets `key={}`; several --sweep options give the product.
//
// Deviation from the reference case (strategy #1 in the paper's robustness studies): over the
// stamps both records share, d(t) = P_case(t) − P_ref(t) of the chosen PoC meter;
// deviation_rms_mw = sqrt(mean d²), deviation_max_mw = max |d|, both from the first event on.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/metrics/event_metrics.h"

namespace hpp {

struct StudyVariable {
  std::string name;
  std::vector<std::string> values;  // as written in the file (YAML scalars or flow maps)
  std::vector<std::string> labels;  // names shown in tables, folders and `reference` (default: values)
  const std::string& Label(std::size_t i) const { return labels.empty() ? values[i] : labels[i]; }
  std::vector<std::string> sets;    // override templates with {}
};

struct PaperRow {
  std::map<std::string, std::string> variables;
  double value = 0.0;
};

struct StudySpec {
  std::string name;
  std::string title;
  std::string source_path;            // the study file ("" for a --sweep of a plain scenario)
  std::string scenario_path;          // resolved base scenario
  std::vector<std::string> sets;      // common overrides
  std::vector<StudyVariable> variables;
  std::map<std::string, std::string> reference;  // variable -> value
  std::string deviation_meter = "hpp";
  std::vector<std::string> latency_columns;  // link classes whose measured latency goes in the table
  std::string paper_source;
  std::string paper_metric;
  std::vector<PaperRow> paper_rows;
};

struct StudyCase {
  int index = 0;                                     // 0-based, in product order
  std::vector<std::pair<std::string, std::string>> values;  // (variable, label) in variable order
  std::vector<std::string> overrides;                // study sets + variable sets
  std::string folder;                                // "cases/03_architecture=centralized_T_cd_s=1"
  std::optional<int> reference_index;                // case to compare with
};

// True when `path` is a study file (top-level key `study`). Throws ConfigError for bad YAML.
bool IsStudyFile(const std::string& path);
// Reads a study file. Throws ConfigError naming file:line and field.
StudySpec LoadStudy(const std::string& path);
// A study from a plain scenario and --sweep options ("key=v1,v2,..."). Throws ConfigError.
StudySpec SweepStudy(const std::string& scenario_path, const std::vector<std::string>& sweeps);
// Adds --sweep options and --set overrides from the command line to a spec.
void AddSweeps(StudySpec& spec, const std::vector<std::string>& sweeps);

// Every combination of the variables' values; each case's scenario is loaded once to check it
// (a bad value fails here, naming the case, before anything runs). Throws ConfigError.
std::vector<StudyCase> ExpandStudy(const StudySpec& spec);

// Row of the table for one finished case: the variables, then metrics from its summary.json and
// the deviation from its reference case (read from the two records).
nlohmann::json CaseRow(const StudySpec& spec, const StudyCase& c, const std::string& study_dir,
                       const std::vector<StudyCase>& cases);
// Writes table.csv, table.md and study.json into study_dir.
void WriteStudyTable(const StudySpec& spec, const std::vector<StudyCase>& cases,
                     const std::vector<nlohmann::json>& rows, const std::string& study_dir);

// P(t) of one meter from a run folder's record/meter_sample.csv.gz (or .csv), sorted by time (a separate
// process wrote it, so the record is only on disk here). Throws std::runtime_error.
Series ReadMeterSeries(const std::string& run_dir, unsigned meter_id);

}  // namespace hpp
