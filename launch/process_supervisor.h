#pragma once
// Process supervisor of the launcher (Linux only): starts every node as its own child process,
// reaps exits without blocking, injects faults (kill, restart) and stops everything cleanly.
//
// Process groups and Ctrl-C
//   Each child is made the leader of a NEW process group (setpgid(0, 0) before exec). The
//   terminal therefore delivers Ctrl-C (SIGINT) only to the launcher, which is in the
//   foreground group: the launcher's handler (InstallStopSignalHandlers) sets a flag, its loop
//   sees StopRequested() and calls StopAll(), so every node gets an orderly SIGTERM and the
//   record can be marked incomplete. Had the children shared the launcher's group, the nodes
//   would die of SIGINT in random order before the launcher could act.
//   Signals from the supervisor go to the child's whole group (kill(-pid, sig)), so a child
//   that forks helpers (e.g. `/bin/sh -c '...'`) takes them down with it.
//   If the launcher itself dies (even by SIGKILL), the kernel sends SIGTERM to every child
//   (prctl PR_SET_PDEATHSIG). Linux ties that to the *thread* that started the child: call
//   Start/Restart from the main thread or another thread that lives as long as the children.
//
// Start uses fork + execve. Everything the child needs (argv, envp, log and /dev/null file
// descriptors) is prepared before fork; between fork and exec the child makes only
// async-signal-safe calls. An exec failure is sent back over a close-on-exec pipe, so Start
// reports "cannot exec '/path': No such file or directory" synchronously instead of a child
// that dies with code 127. stdin of a child is /dev/null; stdout and stderr are appended to
// log_path (or inherited when log_path is empty). Other inherited descriptors are marked
// close-on-exec.
//
// State is updated only by the supervisor's own calls: a child that has died is still
// "running" until Poll (or a Stop) reaps it. Not thread-safe: use one supervisor from one
// thread. The destructor stops every child (StopAll with the default grace), so a supervisor
// never leaves running children or zombies behind.

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bus/stop_signal.h"  // the launcher's stop flag (InstallStopSignalHandlers, StopRequested)

namespace hpp {

// What to run. argv[0] is the executable: a path (containing '/'), or a bare name that is
// looked up in PATH by the supervisor before fork.
struct ProcessSpec {
  std::string name;                                     // unique among running children
  std::vector<std::string> argv;                        // argv[0] = executable
  std::vector<std::pair<std::string, std::string>> env; // added to (or overriding) the environment
  std::string log_path;                                 // stdout+stderr appended here; "" = inherit
  // What Stop, StopAll and Restart send first (SIGKILL follows after the grace). SIGINT for a
  // program that cleans up only on it: Fast DDS's discovery server removes its shared-memory
  // files on SIGINT and leaves them in /dev/shm on SIGTERM.
  int stop_signal = SIGTERM;

  // Throws std::invalid_argument naming the field (name, argv, argv[0], env key, stop_signal).
  void Validate() const;
};

// How one child ended, as returned by Poll.
struct ExitEvent {
  std::string name;
  pid_t pid = -1;
  int exit_code = -1;      // exit status when the child exited, -1 when killed by a signal
  int signal = 0;          // terminating signal, 0 when the child exited normally
  bool requested = false;  // the supervisor had signalled it (Kill, Stop, StopAll, Restart)
  std::int64_t wall_ns = 0;  // wall clock (ns since the Unix epoch) when it was reaped

  bool Signaled() const { return signal != 0; }
};

// One entry per process ever started (restarts make new entries): the summary.json material.
struct ProcessRecord {
  std::string name;
  pid_t pid = -1;
  std::vector<std::string> argv;
  std::string log_path;
  std::int64_t start_wall_ns = 0;  // ns since the Unix epoch
  std::int64_t end_wall_ns = 0;    // 0 while running
  bool running = true;
  int exit_code = -1;              // see ExitEvent
  int signal = 0;
  bool requested = false;
};

// "exit code 3", "killed by signal 9 (SIGKILL)".
std::string DescribeExit(int exit_code, int signal);
// "SIGINT" for 2, "signal 64" for a number without a name.
std::string DescribeSignal(int signal);

class ProcessSupervisor;

// Runs one command to its end (argv, no shell): its output replaces the file log_path. Returns
// its exit code, or -1 when it could not be started or was killed by a signal (`error` then
// says why).
int RunToEnd(const ProcessSpec& spec, std::string* error = nullptr);

class ProcessSupervisor {
 public:
  static constexpr std::chrono::milliseconds kDefaultGrace{2000};

  ProcessSupervisor() = default;
  ~ProcessSupervisor();
  ProcessSupervisor(const ProcessSupervisor&) = delete;
  ProcessSupervisor& operator=(const ProcessSupervisor&) = delete;

  // Starts a child and returns its pid once exec has succeeded. Throws std::invalid_argument
  // for a bad spec or a name that is already running, std::runtime_error (message names the
  // process and the path) when the executable is missing or cannot be executed, or the log file
  // cannot be opened. A name whose previous process has ended may be started again.
  pid_t Start(const ProcessSpec& spec);

  // Reaps every child that has ended, without blocking, and returns their exit events
  // (preceded by events of children reaped inside Stop/StopAll/Restart since the last Poll).
  std::vector<ExitEvent> Poll();

  // Sends `signal` to the running process `name` (to its process group). Returns false when
  // it is no longer running. Throws std::invalid_argument for a name never started.
  bool Kill(const std::string& name, int signal);

  // Its stop_signal (SIGTERM) to `name`, waits up to `grace`, then SIGKILL; reaps it. No-op if
  // not running.
  void Stop(const std::string& name, std::chrono::milliseconds grace = kDefaultGrace);

  // Starts `name` again with its last spec (stopping it first if it is still running) and
  // returns the new pid. Throws std::invalid_argument for a name never started.
  pid_t Restart(const std::string& name, std::chrono::milliseconds grace = kDefaultGrace);

  // Blocks until `name` has ended and returns how (its event is not reported by Poll again).
  // Throws std::invalid_argument for a name never started.
  ExitEvent Wait(const std::string& name);

  // Its stop_signal (SIGTERM) to every running child, waits up to `grace` for all of them,
  // SIGKILL to the rest; returns when every child is reaped.
  void StopAll(std::chrono::milliseconds grace = kDefaultGrace);

  // Names of the children not yet reaped, in start order.
  std::vector<std::string> Running() const;
  bool IsRunning(const std::string& name) const;
  // pid of the latest process of `name` (running or not); throws std::invalid_argument if none.
  pid_t Pid(const std::string& name) const;
  // Every process ever started, in start order.
  const std::vector<ProcessRecord>& History() const { return history_; }

 private:
  struct Child {
    ProcessSpec spec;
    pid_t pid = -1;
    std::size_t record = 0;  // index into history_
    bool running = false;
    bool signalled = false;
  };

  Child* Find(const std::string& name);
  const Child* Find(const std::string& name) const;
  // Non-blocking (or blocking) reap of one child; true if it was reaped.
  bool Reap(Child& child, bool block);
  void SignalGroup(Child& child, int signal);
  void WaitAll(std::vector<Child*> children, std::chrono::milliseconds grace);

  std::vector<Child> children_;  // one per name, latest spec
  std::vector<ProcessRecord> history_;
  std::vector<ExitEvent> pending_;
};

}  // namespace hpp
