#include "launch/study_runner.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <spdlog/spdlog.h>

#include "core/config/config_node.h"
#include "launch/process_supervisor.h"

namespace hpp {

namespace fs = std::filesystem;

namespace {

bool CaseComplete(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  if (!in) return false;
  try {
    nlohmann::json j;
    in >> j;
    return j.value("complete", false);
  } catch (const std::exception&) {
    return false;
  }
}

// One case as a child hpp_launch writing into its own folder.
ProcessSpec CaseProcess(const StudySpec& spec, const StudyRunOptions& options, const StudyCase& c,
                        const std::string& dir) {
  ProcessSpec p;
  p.name = "case" + std::to_string(c.index);
  // The study's folder was checked (and locked) by the parent: a case folder rerun here
  // (a new study, or an incomplete case under --resume) replaces what it held.
  p.argv = {options.launch_exe, spec.scenario_path, "--out", dir, "--no-plots", "--overwrite"};
  for (const auto& o : c.overrides) {
    p.argv.push_back("--set");
    p.argv.push_back(o);
  }
  p.argv.insert(p.argv.end(), options.case_args.begin(), options.case_args.end());
  p.log_path = dir + "/launch.log";
  return p;
}

// The study table, a row per case (`failure[i]`: why case i's process failed, empty if it did
// not). Returns whether every case is complete.
bool WriteTable(const StudySpec& spec, const std::vector<StudyCase>& cases, const std::vector<std::string>& failure,
                const std::string& out_dir) {
  std::vector<nlohmann::json> rows;
  bool all_ok = true;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    nlohmann::json row = CaseRow(spec, cases[i], out_dir, cases);
    if (!failure[i].empty()) {
      row["complete"] = false;
      row["error"] = failure[i];
    }
    all_ok = all_ok && row.value("complete", false);
    rows.push_back(std::move(row));
  }
  WriteStudyTable(spec, cases, rows, out_dir);
  return all_ok;
}

}  // namespace

int RunStudyReport(const std::string& study_dir) {
  const std::string script = std::string(HPP_SOURCE_DIR) + "/launch/study_report.py";
  if (!fs::exists("/usr/bin/python3") || !fs::exists(script)) {
    std::fprintf(stderr, "hpp_launch: report skipped (/usr/bin/python3 or %s missing)\n", script.c_str());
    return 1;
  }
  const int rc = RunToEnd({"report", {"/usr/bin/python3", script, study_dir}, {}, study_dir + "/report.log"});
  if (rc != 0) std::fprintf(stderr, "hpp_launch: the report failed, see %s/report.log\n", study_dir.c_str());
  return rc;
}

int RunStudy(const StudySpec& spec, const StudyRunOptions& options) {
  std::vector<StudyCase> cases;
  try {
    cases = ExpandStudy(spec);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "hpp_launch: %s\n", e.what());
    return 2;
  }
  std::error_code ec;
  fs::create_directories(options.out_dir + "/cases", ec);
  if (ec) {
    std::fprintf(stderr, "hpp_launch: --out %s: cannot create the study folder: %s\n", options.out_dir.c_str(),
                 ec.message().c_str());
    return 2;
  }
  std::printf("study %s: %zu cases -> %s\n", spec.name.c_str(), cases.size(), options.out_dir.c_str());
  std::fflush(stdout);

  ProcessSupervisor sup;
  std::map<std::string, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
  std::vector<std::string> failure(cases.size());
  std::size_t next = 0, done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (done < cases.size()) {
    if (StopRequested()) {
      sup.StopAll(std::chrono::milliseconds(10'000));
      std::fprintf(stderr, "hpp_launch: study stopped by signal; the table is not written\n");
      return 3;
    }
    while (next < cases.size() && static_cast<int>(running.size()) < options.jobs) {
      const StudyCase& c = cases[next];
      const std::string dir = options.out_dir + "/" + c.folder;
      if (options.resume && CaseComplete(dir)) {
        std::printf("[%zu/%zu] %s: kept (complete)\n", ++done, cases.size(), c.folder.c_str());
        ++next;
        continue;
      }
      fs::create_directories(dir);
      const ProcessSpec p = CaseProcess(spec, options, c, dir);
      sup.Start(p);
      running[p.name] = {next, std::chrono::steady_clock::now()};
      ++next;
    }
    for (const auto& e : sup.Poll()) {
      const auto [index, start] = running.at(e.name);
      running.erase(e.name);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (e.exit_code != 0) {
        failure[index] = "hpp_launch " + DescribeExit(e.exit_code, e.signal) + ", see " + cases[index].folder + "/launch.log";
      }
      std::printf("[%zu/%zu] %s: %s in %.1f s\n", ++done, cases.size(), cases[index].folder.c_str(),
                  failure[index].empty() ? "done" : failure[index].c_str(), wall);
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const bool all_ok = WriteTable(spec, cases, failure, options.out_dir);
  std::printf("study %s: %zu cases in %.1f s; table: %s/table.md\n", spec.name.c_str(), cases.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), options.out_dir.c_str());
  if (!options.no_plots && RunStudyReport(options.out_dir) == 0) {
    std::printf("report: %s/report.md\n", options.out_dir.c_str());
  }
  if (!all_ok) {
    std::fprintf(stderr, "hpp_launch: some cases failed or are incomplete (see table.md)\n");
    return 3;
  }
  return 0;
}

}  // namespace hpp
