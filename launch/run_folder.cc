#include "launch/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "core/config/config_node.h"
#include "launch/process_supervisor.h"

namespace hpp {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLockName = ".hpp_launch.lock";

// What hpp_launch writes into a run folder (a run) or a study folder (a study, a sweep).
constexpr std::array<std::string_view, 11> kOwnEntries = {
    "summary.json", "scenario.resolved.yaml", "record", "logs", "plots", "attempts",
    "cases", "table.csv", "table.md", "report.md", "study.json"};

}  // namespace

RunFolder::RunFolder(std::string dir, Earlier earlier) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw ConfigError("--out " + dir_ + ": cannot create the run folder: " + ec.message());
  const std::string lock_path = dir_ + "/" + kLockName;
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw ConfigError("--out " + dir_ + ": cannot open " + lock_path);
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    std::string owner;
    std::getline(std::ifstream(lock_path), owner);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw ConfigError("--out " + dir_ + ": the folder is in use by another hpp_launch (" +
                      (owner.empty() ? std::string("pid unknown") : owner) + "); choose another --out");
  }
  const std::string me = "pid " + std::to_string(::getpid()) + "\n";
  // The pid is only a courtesy for the message above (a failed write is harmless): the lock counts.
  [[maybe_unused]] const bool named = ::ftruncate(lock_fd_, 0) == 0 && ::write(lock_fd_, me.data(), me.size()) > 0;
  std::string found;
  for (const auto& name : kOwnEntries) {
    if (earlier == Earlier::kKeep) break;
    if (!fs::exists(fs::path(dir_) / name, ec)) continue;
    if (earlier == Earlier::kRemove) {
      fs::remove_all(fs::path(dir_) / name, ec);
      if (ec) throw ConfigError("--out " + dir_ + ": --overwrite cannot remove " + std::string(name) + ": " + ec.message());
    } else {
      found += (found.empty() ? "" : ", ") + std::string(name);
    }
  }
  if (!found.empty()) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw ConfigError("--out " + dir_ + ": the folder holds an earlier run (" + found +
                      "); choose a new --out, or pass --overwrite to replace that run");
  }
}

RunFolder::~RunFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

int DrawRunPlots(const std::string& run_dir, const std::string& tool) {
  const std::string script = std::string(HPP_SOURCE_DIR) + "/launch/plot_run.py";
  if (!std::filesystem::exists("/usr/bin/python3") || !std::filesystem::exists(script)) {
    std::fprintf(stderr, "%s: plots skipped (/usr/bin/python3 or %s missing)\n", tool.c_str(), script.c_str());
    return 1;
  }
  std::filesystem::create_directories(run_dir + "/logs");
  const int rc = RunToEnd({"plots", {"/usr/bin/python3", script, run_dir}, {}, run_dir + "/logs/plots.log"});
  if (rc != 0) std::fprintf(stderr, "%s: plotting failed, see %s/logs/plots.log\n", tool.c_str(), run_dir.c_str());
  return rc;
}

}  // namespace hpp
