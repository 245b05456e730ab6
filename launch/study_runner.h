#pragma once
// Runs a study (launch/study.h): every case as its own `hpp_launch` child process writing a
// normal run folder under <out>/cases/, up to `jobs` at a time, then the table (table.csv,
// table.md, study.json) and, unless no_plots, the report (launch/study_report.py: overlay plots
// and report.md). A failed case is recorded as such in the table (complete = false, error) and
// makes the command exit non-zero; the other cases still run.

#include <string>
#include <vector>

#include "launch/study.h"

namespace hpp {

struct StudyRunOptions {
  std::string out_dir;
  std::string launch_exe;              // path of hpp_launch
  std::vector<std::string> case_args;  // passed to every case (--inprocess, --realtime, ...)
  int jobs = 1;                        // cases run at the same time
  bool resume = false;                 // keep cases whose summary.json says complete
  bool no_plots = false;
};

// Returns 0 when every case completed, 3 when some failed, 2 for a bad study.
int RunStudy(const StudySpec& spec, const StudyRunOptions& options);

// Runs launch/study_report.py on a finished study folder; returns its exit code.
int RunStudyReport(const std::string& study_dir);

}  // namespace hpp
