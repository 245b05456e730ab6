#include "launch/process_supervisor.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace hpp {
namespace {

std::int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string ErrnoText(int err) { return std::strerror(err); }

bool IsExecutableFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// Resolves argv[0] to the path handed to execve; throws std::runtime_error with the path.
std::string ResolveExecutable(const ProcessSpec& spec) {
  const std::string& exe = spec.argv.front();
  const std::string who = "ProcessSupervisor: cannot start '" + spec.name + "': ";
  if (exe.find('/') != std::string::npos) {
    if (::access(exe.c_str(), F_OK) != 0) {
      throw std::runtime_error(who + "executable '" + exe + "' not found (" + ErrnoText(errno) + ")");
    }
    if (!IsExecutableFile(exe)) {
      throw std::runtime_error(who + "'" + exe + "' is not an executable file");
    }
    return exe;
  }
  // Bare name: search PATH (the spec's own PATH if it sets one).
  std::string path_var;
  bool overridden = false;
  for (const auto& [key, value] : spec.env) {
    if (key == "PATH") {
      path_var = value;
      overridden = true;
    }
  }
  if (!overridden) {
    const char* p = std::getenv("PATH");
    path_var = (p != nullptr) ? p : "/usr/local/bin:/usr/bin:/bin";
  }
  std::size_t begin = 0;
  while (begin <= path_var.size()) {
    std::size_t end = path_var.find(':', begin);
    if (end == std::string::npos) end = path_var.size();
    std::string dir = path_var.substr(begin, end - begin);
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + exe;
    if (IsExecutableFile(candidate)) return candidate;
    begin = end + 1;
  }
  throw std::runtime_error(who + "executable '" + exe + "' not found in PATH (" + path_var + ")");
}

// Environment of the child: the supervisor's, with the spec's entries added or replaced.
std::vector<std::string> BuildEnvironment(const ProcessSpec& spec) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string key = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const auto& kv : spec.env) {
      if (kv.first == key) replaced = true;
    }
    if (!replaced) env.push_back(entry);
  }
  for (const auto& [key, value] : spec.env) env.push_back(key + "=" + value);
  return env;
}

std::vector<char*> CStrings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  out.reserve(strings.size() + 1);
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// Child side, between fork and exec: async-signal-safe calls only.
void MoveFd(int fd, int target) {
  if (fd == target) {
    ::fcntl(fd, F_SETFD, 0);
  } else {
    ::dup2(fd, target);
  }
}

[[noreturn]] void ExecChild(pid_t parent, const char* path, char* const* argv, char* const* envp,
                            int null_fd, int log_fd, int error_fd) {
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(127);  // the supervisor died before prctl took effect
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGCHLD}) ::sigaction(sig, &dfl, nullptr);
  MoveFd(null_fd, STDIN_FILENO);
  if (log_fd >= 0) {
    MoveFd(log_fd, STDOUT_FILENO);
    MoveFd(log_fd, STDERR_FILENO);
  }
  ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);  // inherited descriptors must not leak into nodes
  ::execve(path, argv, envp);
  const int err = errno;
  [[maybe_unused]] ssize_t n = ::write(error_fd, &err, sizeof err);
  ::_exit(127);
}

}  // namespace

void ProcessSpec::Validate() const {
  if (name.empty()) throw std::invalid_argument("ProcessSpec: name must not be empty");
  if (argv.empty()) {
    throw std::invalid_argument("ProcessSpec '" + name + "': argv must not be empty");
  }
  if (argv.front().empty()) {
    throw std::invalid_argument("ProcessSpec '" + name + "': argv[0] (executable) must not be empty");
  }
  for (const auto& [key, value] : env) {
    if (key.empty() || key.find('=') != std::string::npos) {
      throw std::invalid_argument("ProcessSpec '" + name + "': env key must be non-empty without '=', got '" +
                                  key + "'");
    }
  }
  if (stop_signal <= 0 || stop_signal >= NSIG || stop_signal == SIGKILL) {
    throw std::invalid_argument("ProcessSpec '" + name + "': stop_signal must be a signal number 1.." +
                                std::to_string(NSIG - 1) + " other than SIGKILL (it comes after the grace), got " +
                                std::to_string(stop_signal));
  }
}

std::string DescribeSignal(int signal) {
  const char* abbrev = ::sigabbrev_np(signal);
  return abbrev != nullptr ? "SIG" + std::string(abbrev) : "signal " + std::to_string(signal);
}

std::string DescribeExit(int exit_code, int signal) {
  if (signal != 0) {
    const char* abbrev = ::sigabbrev_np(signal);
    return "killed by signal " + std::to_string(signal) +
           (abbrev != nullptr ? " (SIG" + std::string(abbrev) + ")" : std::string());
  }
  if (exit_code >= 0) return "exit code " + std::to_string(exit_code);
  return "exit status unknown";
}

ProcessSupervisor::~ProcessSupervisor() {
  try {
    StopAll();
  } catch (...) {
    // A destructor must not throw; StopAll only fails on allocation.
  }
}

ProcessSupervisor::Child* ProcessSupervisor::Find(const std::string& name) {
  for (auto& c : children_) {
    if (c.spec.name == name) return &c;
  }
  return nullptr;
}

const ProcessSupervisor::Child* ProcessSupervisor::Find(const std::string& name) const {
  for (const auto& c : children_) {
    if (c.spec.name == name) return &c;
  }
  return nullptr;
}

pid_t ProcessSupervisor::Start(const ProcessSpec& spec) {
  spec.Validate();
  if (const Child* c = Find(spec.name); c != nullptr && c->running) {
    throw std::invalid_argument("ProcessSupervisor: a process named '" + spec.name +
                                "' is already running (pid " + std::to_string(c->pid) + ")");
  }
  const std::string who = "ProcessSupervisor: cannot start '" + spec.name + "': ";
  std::string path = ResolveExecutable(spec);
  std::vector<std::string> argv_strings = spec.argv;
  std::vector<std::string> env_strings = BuildEnvironment(spec);
  std::vector<char*> argv = CStrings(argv_strings);
  std::vector<char*> envp = CStrings(env_strings);

  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null_fd < 0) throw std::runtime_error(who + "cannot open /dev/null: " + ErrnoText(errno));
  int log_fd = -1;
  if (!spec.log_path.empty()) {
    log_fd = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      const int err = errno;
      ::close(null_fd);
      throw std::runtime_error(who + "cannot open log file '" + spec.log_path + "': " + ErrnoText(err));
    }
  }
  int error_pipe[2];
  if (::pipe2(error_pipe, O_CLOEXEC) != 0) {
    const int err = errno;
    ::close(null_fd);
    if (log_fd >= 0) ::close(log_fd);
    throw std::runtime_error(who + "pipe2 failed: " + ErrnoText(err));
  }

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ExecChild(parent, path.c_str(), argv.data(), envp.data(), null_fd, log_fd, error_pipe[1]);
  }
  const int fork_errno = errno;
  ::close(error_pipe[1]);
  ::close(null_fd);
  if (log_fd >= 0) ::close(log_fd);
  if (pid < 0) {
    ::close(error_pipe[0]);
    throw std::runtime_error(who + "fork failed: " + ErrnoText(fork_errno));
  }
  // Blocks until exec succeeded (pipe closed, 0 bytes) or failed (errno sent).
  int exec_errno = 0;
  ssize_t n = 0;
  do {
    n = ::read(error_pipe[0], &exec_errno, sizeof exec_errno);
  } while (n < 0 && errno == EINTR);
  ::close(error_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof exec_errno)) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    throw std::runtime_error(who + "cannot exec '" + path + "': " + ErrnoText(exec_errno));
  }

  ProcessRecord record;
  record.name = spec.name;
  record.pid = pid;
  record.argv = spec.argv;
  record.log_path = spec.log_path;
  record.start_wall_ns = WallNowNs();
  history_.push_back(std::move(record));

  Child* child = Find(spec.name);
  if (child == nullptr) {
    children_.emplace_back();
    child = &children_.back();
  }
  child->spec = spec;
  child->pid = pid;
  child->record = history_.size() - 1;
  child->running = true;
  child->signalled = false;
  spdlog::debug("ProcessSupervisor: started '{}' pid {} ({})", spec.name, pid, path);
  return pid;
}

bool ProcessSupervisor::Reap(Child& child, bool block) {
  if (!child.running) return false;
  int status = 0;
  pid_t r = 0;
  do {
    r = ::waitpid(child.pid, &status, block ? 0 : WNOHANG);
  } while (r < 0 && errno == EINTR);
  if (r == 0) return false;
  ExitEvent ev;
  ev.name = child.spec.name;
  ev.pid = child.pid;
  ev.requested = child.signalled;
  ev.wall_ns = WallNowNs();
  if (r == child.pid) {
    if (WIFEXITED(status)) ev.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) ev.signal = WTERMSIG(status);
  }
  // r < 0 (ECHILD): reaped elsewhere (e.g. SIGCHLD set to SIG_IGN); status unknown.
  child.running = false;
  ProcessRecord& rec = history_[child.record];
  rec.running = false;
  rec.end_wall_ns = ev.wall_ns;
  rec.exit_code = ev.exit_code;
  rec.signal = ev.signal;
  rec.requested = ev.requested;
  pending_.push_back(std::move(ev));
  return true;
}

ExitEvent ProcessSupervisor::Wait(const std::string& name) {
  Child* child = Find(name);
  if (child == nullptr) throw std::invalid_argument("process '" + name + "' was never started");
  Reap(*child, true);
  for (auto it = pending_.begin(); it != pending_.end(); ++it) {
    if (it->name == name) {
      ExitEvent ev = std::move(*it);
      pending_.erase(it);
      return ev;
    }
  }
  throw std::logic_error("process '" + name + "' ended without an exit event");
}

int RunToEnd(const ProcessSpec& spec, std::string* error) {
  if (!spec.log_path.empty()) std::remove(spec.log_path.c_str());  // replace, as '>' would
  ProcessSupervisor sup;
  try {
    sup.Start(spec);
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return -1;
  }
  const ExitEvent ev = sup.Wait(spec.name);
  if (ev.Signaled() && error) *error = DescribeExit(ev.exit_code, ev.signal);
  return ev.Signaled() ? -1 : ev.exit_code;
}

std::vector<ExitEvent> ProcessSupervisor::Poll() {
  for (auto& c : children_) Reap(c, false);
  std::vector<ExitEvent> out = std::move(pending_);
  pending_.clear();
  return out;
}

void ProcessSupervisor::SignalGroup(Child& child, int signal) {
  child.signalled = true;
  if (::kill(-child.pid, signal) != 0 && errno == ESRCH) {
    ::kill(child.pid, signal);  // the child left its process group
  }
}

bool ProcessSupervisor::Kill(const std::string& name, int signal) {
  Child* child = Find(name);
  if (child == nullptr) {
    throw std::invalid_argument("ProcessSupervisor: no process named '" + name + "'");
  }
  if (!child->running) return false;
  SignalGroup(*child, signal);
  return true;
}

void ProcessSupervisor::WaitAll(std::vector<Child*> children, std::chrono::milliseconds grace) {
  const auto deadline = std::chrono::steady_clock::now() + grace;
  for (;;) {
    bool all_done = true;
    for (Child* c : children) {
      Reap(*c, false);
      if (c->running) all_done = false;
    }
    if (all_done) return;
    if (std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (Child* c : children) {
    if (!c->running) continue;
    spdlog::warn("ProcessSupervisor: '{}' (pid {}) did not stop within {} ms, sending SIGKILL",
                 c->spec.name, c->pid, grace.count());
    SignalGroup(*c, SIGKILL);
  }
  for (Child* c : children) Reap(*c, true);
}

void ProcessSupervisor::Stop(const std::string& name, std::chrono::milliseconds grace) {
  Child* child = Find(name);
  if (child == nullptr || !child->running) return;
  SignalGroup(*child, child->spec.stop_signal);
  WaitAll({child}, grace);
}

pid_t ProcessSupervisor::Restart(const std::string& name, std::chrono::milliseconds grace) {
  Child* child = Find(name);
  if (child == nullptr) {
    throw std::invalid_argument("ProcessSupervisor: cannot restart '" + name + "': never started");
  }
  if (child->running) Stop(name, grace);
  const ProcessSpec spec = child->spec;  // copy: Start may touch children_
  return Start(spec);
}

void ProcessSupervisor::StopAll(std::chrono::milliseconds grace) {
  std::vector<Child*> running;
  for (auto& c : children_) {
    if (!c.running) continue;
    SignalGroup(c, c.spec.stop_signal);
    running.push_back(&c);
  }
  if (!running.empty()) WaitAll(std::move(running), grace);
}

std::vector<std::string> ProcessSupervisor::Running() const {
  std::vector<std::string> names;
  for (const auto& c : children_) {
    if (c.running) names.push_back(c.spec.name);
  }
  return names;
}

bool ProcessSupervisor::IsRunning(const std::string& name) const {
  const Child* c = Find(name);
  return c != nullptr && c->running;
}

pid_t ProcessSupervisor::Pid(const std::string& name) const {
  const Child* c = Find(name);
  if (c == nullptr) throw std::invalid_argument("ProcessSupervisor: no process named '" + name + "'");
  return c->pid;
}

}  // namespace hpp
