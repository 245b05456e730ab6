#pragma once
// The run folder of hpp_launch (--out) belongs to one run at a time (issue #12):
//   * while a run uses it, the folder is locked (flock on DIR/.hpp_launch.lock, which also
//     names the launcher's pid): a second hpp_launch on the same folder stops with exit 2
//     instead of interleaving its logs and record with the first;
//   * a folder that holds the files of an earlier run or study is refused, so a summary can
//     never mix an old run's counts with a new one's; --overwrite removes those files first
//     (only the launcher's own entries: other files of the user stay).
// The lock is released when the RunFolder object goes away or the process ends, however it ends.
#include <string>

namespace hpp {

class RunFolder {
 public:
  // What to do with the files of an earlier run: refuse the folder, remove them (--overwrite),
  // or keep them (a study's --resume, which reuses the complete cases).
  enum class Earlier { kRefuse, kRemove, kKeep };
  // Creates `dir` if needed, takes its lock and applies `earlier`. Throws ConfigError naming the
  // folder and what to do.
  RunFolder(std::string dir, Earlier earlier);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  int lock_fd_ = -1;
};

// Draws the PNG plots of a run folder: launch/plot_run.py with Debian's /usr/bin/python3 (its
// matplotlib), started with an argv (no shell), output in RUN_DIR/logs/plots.log. Returns the
// script's exit code; 1 with a message on stderr, prefixed `tool`, when python3 or the script is
// missing or the plotting fails.
int DrawRunPlots(const std::string& run_dir, const std::string& tool);

}  // namespace hpp
