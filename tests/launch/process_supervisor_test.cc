#include "launch/process_supervisor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

namespace hpp {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

ProcessSpec Shell(const std::string& name, const std::string& script, const std::string& log = "") {
  ProcessSpec spec;
  spec.name = name;
  spec.argv = {"/bin/sh", "-c", script};
  spec.log_path = log;
  return spec;
}

// Polls until one exit event arrives or the timeout passes.
std::vector<ExitEvent> PollUntilEvent(ProcessSupervisor& dut, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    std::vector<ExitEvent> events = dut.Poll();
    if (!events.empty() || Clock::now() >= deadline) return events;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// True when this process has no child at all, neither running nor zombie.
bool NoChildrenLeft() {
  errno = 0;
  return ::waitpid(-1, nullptr, WNOHANG) == -1 && errno == ECHILD;
}

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh temporary directory per test.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "hpp_supervisor_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Whether `path` appears within 3 s (a child writes it once its signal traps are set).
bool FileAppears(const std::filesystem::path& path) {
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  while (!std::filesystem::exists(path) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::filesystem::exists(path);
}

// State of a process from /proc ('Z' zombie, 'S', 'R', ...), or 0 when it no longer exists.
char ProcState(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) return 0;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');
  return (close != std::string::npos && close + 2 < text.size()) ? text[close + 2] : 0;
}

TEST(ProcessSupervisor, PollReportsExitCode) {
  ProcessSupervisor dut;
  const pid_t pid = dut.Start(Shell("three", "exit 3"));
  EXPECT_GT(pid, 0);
  const auto events = PollUntilEvent(dut, std::chrono::milliseconds(3000));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].name, "three");
  EXPECT_EQ(events[0].pid, pid);
  EXPECT_EQ(events[0].exit_code, 3);
  EXPECT_EQ(events[0].signal, 0);
  EXPECT_FALSE(events[0].Signaled());
  EXPECT_FALSE(events[0].requested);
  EXPECT_FALSE(dut.IsRunning("three"));
  EXPECT_TRUE(dut.Running().empty());
  ASSERT_EQ(dut.History().size(), 1u);
  EXPECT_EQ(dut.History()[0].exit_code, 3);
  EXPECT_FALSE(dut.History()[0].running);
  EXPECT_GE(dut.History()[0].end_wall_ns, dut.History()[0].start_wall_ns);
  EXPECT_TRUE(NoChildrenLeft());
}

TEST(ProcessSupervisor, PollDoesNotBlockOnRunningChild) {
  ProcessSupervisor dut;
  dut.Start(Shell("sleeper", "exec /bin/sleep 30"));
  const auto t0 = Clock::now();
  EXPECT_TRUE(dut.Poll().empty());
  // A blocking Poll would return only when the child ends, 30 s from now; the bound is a hang
  // guard far from both that and a loaded machine's scheduling delays.
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(10));
  EXPECT_TRUE(dut.IsRunning("sleeper"));
  EXPECT_EQ(dut.Running(), std::vector<std::string>{"sleeper"});
}

TEST(ProcessSupervisor, KillSigkillIsReportedAsSignal9) {
  ProcessSupervisor dut;
  ProcessSpec spec;
  spec.name = "sleep";
  spec.argv = {"/bin/sleep", "30"};
  const pid_t pid = dut.Start(spec);
  EXPECT_TRUE(dut.Kill("sleep", SIGKILL));
  const auto events = PollUntilEvent(dut, std::chrono::milliseconds(3000));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].pid, pid);
  EXPECT_EQ(events[0].signal, 9);
  EXPECT_EQ(events[0].exit_code, -1);
  EXPECT_TRUE(events[0].requested);
  EXPECT_EQ(DescribeExit(events[0].exit_code, events[0].signal), "killed by signal 9 (SIGKILL)");
  EXPECT_FALSE(dut.Kill("sleep", SIGKILL));  // no longer running
  EXPECT_THAT([&] { dut.Kill("nobody", SIGKILL); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("nobody")));
  EXPECT_TRUE(NoChildrenLeft());
}

TEST(ProcessSupervisor, StopAllKillsChildIgnoringSigtermWithinGracePlusBound) {
  TempDir dir;
  const auto ready = dir.path() / "ready";
  ProcessSupervisor dut;
  // The trap is set before the marker file is written, so the test knows SIGTERM is ignored.
  dut.Start(Shell("deaf_to_term", "trap '' TERM; : > '" + ready.string() + "'; while :; do /bin/sleep 1; done"));
  dut.Start(Shell("polite", "exec /bin/sleep 30"));
  ASSERT_TRUE(FileAppears(ready));
  const auto grace = std::chrono::milliseconds(300);
  const auto t0 = Clock::now();
  dut.StopAll(grace);
  const auto took = Clock::now() - t0;
  EXPECT_GE(took, grace);  // the SIGTERM-ignoring one used the whole grace
  // Both children would live 30 s or more on their own (one ignores SIGTERM for ever): StopAll
  // returning well before that means it sent SIGKILL after the grace (the events below say so).
  EXPECT_LT(took, grace + std::chrono::seconds(10));
  EXPECT_TRUE(dut.Running().empty());
  const auto events = dut.Poll();  // reaped inside StopAll, reported by the next Poll
  ASSERT_EQ(events.size(), 2u);
  for (const auto& ev : events) {
    EXPECT_TRUE(ev.requested);
    if (ev.name == "deaf_to_term") {
      EXPECT_EQ(ev.signal, SIGKILL);
    } else {
      EXPECT_EQ(ev.signal, SIGTERM);
    }
  }
  EXPECT_TRUE(NoChildrenLeft());
}

// A child's stop_signal is what Stop and StopAll send first: the child below exits 3 on SIGINT
// and 4 on SIGTERM, so its exit code says which one it got.
TEST(ProcessSupervisor, StopAndStopAllSendTheChildsStopSignal) {
  TempDir dir;
  for (const int sig : {SIGINT, SIGTERM}) {
    for (const bool all : {false, true}) {
      SCOPED_TRACE(std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + (all ? ", StopAll" : ", Stop"));
      const auto ready = dir.path() / "ready";
      std::filesystem::remove(ready);
      ProcessSupervisor dut;
      ProcessSpec spec = Shell("picky", "trap 'exit 3' INT; trap 'exit 4' TERM; : > '" + ready.string() +
                                            "'; while :; do /bin/sleep 0.05; done");
      spec.stop_signal = sig;
      dut.Start(spec);
      ASSERT_TRUE(FileAppears(ready));
      if (all) {
        dut.StopAll(std::chrono::seconds(5));
      } else {
        dut.Stop("picky", std::chrono::seconds(5));
      }
      const auto events = dut.Poll();
      ASSERT_EQ(events.size(), 1u);
      EXPECT_TRUE(events[0].requested);
      EXPECT_EQ(events[0].signal, 0);
      EXPECT_EQ(events[0].exit_code, sig == SIGINT ? 3 : 4);
    }
  }
  ProcessSpec bad = Shell("bad", "true");
  bad.stop_signal = SIGKILL;
  EXPECT_THAT([&] { bad.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("stop_signal")));
  bad.stop_signal = 0;
  EXPECT_THAT([&] { bad.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("stop_signal")));
}

TEST(ProcessSupervisor, StopAllReachesGrandchildrenThroughProcessGroup) {
  TempDir dir;
  const auto pid_file = dir.path() / "grandchild.pid";
  ProcessSupervisor dut;
  const pid_t pid = dut.Start(Shell("parent", "/bin/sleep 30 & echo $! > '" + pid_file.string() + "'; wait"));
  EXPECT_EQ(::getpgid(pid), pid);  // own process group: Ctrl-C on the terminal does not reach it
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  pid_t grandchild = 0;
  while (grandchild == 0 && Clock::now() < deadline) {
    std::ifstream in(pid_file);
    if (!(in >> grandchild)) grandchild = 0;
    if (grandchild == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(grandchild, 0);
  EXPECT_NE(ProcState(grandchild), 0);
  dut.StopAll(std::chrono::milliseconds(1000));
  // The grandchild was re-parented; it is gone, or a zombie of a non-reaping init.
  const auto gone_deadline = Clock::now() + std::chrono::seconds(2);
  char state = ProcState(grandchild);
  while (state != 0 && state != 'Z' && Clock::now() < gone_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    state = ProcState(grandchild);
  }
  EXPECT_TRUE(state == 0 || state == 'Z') << "grandchild state " << state;
  EXPECT_TRUE(NoChildrenLeft());
}

TEST(ProcessSupervisor, RestartGivesNewPidAndKeepsHistory) {
  ProcessSupervisor dut;
  ProcessSpec spec;
  spec.name = "node";
  spec.argv = {"/bin/sleep", "30"};
  const pid_t first = dut.Start(spec);
  ASSERT_TRUE(dut.Kill("node", SIGKILL));
  ASSERT_EQ(PollUntilEvent(dut, std::chrono::milliseconds(3000)).size(), 1u);
  const pid_t second = dut.Restart("node");
  EXPECT_NE(second, first);
  EXPECT_TRUE(dut.IsRunning("node"));
  EXPECT_EQ(dut.Pid("node"), second);
  // Restart of a running process stops it first.
  const pid_t third = dut.Restart("node", std::chrono::milliseconds(500));
  EXPECT_NE(third, second);
  const auto events = dut.Poll();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].pid, second);
  EXPECT_EQ(events[0].signal, SIGTERM);
  ASSERT_EQ(dut.History().size(), 3u);
  EXPECT_EQ(dut.History()[0].pid, first);
  EXPECT_EQ(dut.History()[1].pid, second);
  EXPECT_EQ(dut.History()[2].pid, third);
  EXPECT_TRUE(dut.History()[2].running);
  EXPECT_EQ(dut.History()[2].argv, spec.argv);
  EXPECT_THAT([&] { dut.Restart("ghost"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("ghost")));
  dut.StopAll(std::chrono::milliseconds(500));
  EXPECT_TRUE(NoChildrenLeft());
}

TEST(ProcessSupervisor, StartingARunningNameThrows) {
  ProcessSupervisor dut;
  ProcessSpec spec;
  spec.name = "twice";
  spec.argv = {"/bin/sleep", "30"};
  dut.Start(spec);
  EXPECT_THAT([&] { dut.Start(spec); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("already running")));
}

TEST(ProcessSupervisor, OutputAndErrorsAreAppendedToLog) {
  TempDir dir;
  const auto log = dir.path() / "node.log";
  ProcessSupervisor dut;
  ProcessSpec spec = Shell("talker", "echo to-stdout; echo to-stderr >&2; echo \"var=$HPP_TEST_VAR home=$HOME\"",
                           log.string());
  spec.env = {{"HPP_TEST_VAR", "forty-two"}, {"HOME", "/nowhere"}};
  dut.Start(spec);
  auto events = PollUntilEvent(dut, std::chrono::milliseconds(3000));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].exit_code, 0);
  dut.Restart("talker");  // same spec: appends to the same log
  events = PollUntilEvent(dut, std::chrono::milliseconds(3000));
  ASSERT_EQ(events.size(), 1u);
  const std::string text = ReadFile(log);
  EXPECT_EQ(text,
            "to-stdout\nto-stderr\nvar=forty-two home=/nowhere\n"
            "to-stdout\nto-stderr\nvar=forty-two home=/nowhere\n");
}

TEST(ProcessSupervisor, ChildStdinIsDevNull) {
  TempDir dir;
  const auto log = dir.path() / "stdin.log";
  ProcessSupervisor dut;
  dut.Start(Shell("reader", "if read line; then echo got-line; else echo eof; fi", log.string()));
  ASSERT_EQ(PollUntilEvent(dut, std::chrono::milliseconds(3000)).size(), 1u);
  EXPECT_EQ(ReadFile(log), "eof\n");
}

TEST(ProcessSupervisor, MissingExecutableGivesClearError) {
  ProcessSupervisor dut;
  ProcessSpec spec;
  spec.name = "asset_wt_1001";
  spec.argv = {"/nonexistent/dir/asset_node", "--id", "1001"};
  EXPECT_THAT([&] { dut.Start(spec); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  ::testing::AllOf(HasSubstr("/nonexistent/dir/asset_node"), HasSubstr("asset_wt_1001"),
                                   HasSubstr("not found"))));
  spec.argv = {"no_such_program_hpp_xyz"};
  EXPECT_THAT([&] { dut.Start(spec); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  ::testing::AllOf(HasSubstr("no_such_program_hpp_xyz"), HasSubstr("PATH"))));
  EXPECT_TRUE(dut.History().empty());
  EXPECT_TRUE(NoChildrenLeft());
}

TEST(ProcessSupervisor, ExecFailureIsReportedWithPath) {
  TempDir dir;
  // Executable bit set but not a valid program: the check before fork passes, execve fails.
  const auto fake = dir.path() / "broken_node";
  { std::ofstream(fake) << std::string("\x7f" "ELF garbage", 12); }
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  ProcessSupervisor dut;
  ProcessSpec spec;
  spec.name = "broken";
  spec.argv = {fake.string()};
  EXPECT_THAT([&] { dut.Start(spec); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  ::testing::AllOf(HasSubstr("cannot exec"), HasSubstr(fake.string()))));
  spec.argv = {"/etc/hostname"};  // not executable
  EXPECT_THAT([&] { dut.Start(spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("/etc/hostname")));
  EXPECT_TRUE(NoChildrenLeft());  // the failed child was reaped
}

TEST(ProcessSupervisor, UnwritableLogPathGivesClearError) {
  ProcessSupervisor dut;
  ProcessSpec spec = Shell("logless", "exit 0", "/nonexistent/dir/node.log");
  EXPECT_THAT([&] { dut.Start(spec); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("/nonexistent/dir/node.log")));
}

TEST(ProcessSupervisor, BadSpecThrowsNamingTheField) {
  ProcessSupervisor dut;
  ProcessSpec spec;
  spec.argv = {"/bin/true"};
  EXPECT_THAT([&] { dut.Start(spec); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("name")));
  spec.name = "x";
  spec.argv.clear();
  EXPECT_THAT([&] { dut.Start(spec); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("argv")));
  spec.argv = {"/bin/true"};
  spec.env = {{"A=B", "c"}};
  EXPECT_THAT([&] { dut.Start(spec); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("env key")));
}

TEST(ProcessSupervisor, DestructorLeavesNoChildren) {
  pid_t pid = 0;
  {
    ProcessSupervisor dut;
    pid = dut.Start(Shell("sleeper", "exec /bin/sleep 30"));
    dut.Start(Shell("quick", "exit 0"));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // "quick" becomes a zombie
  }
  EXPECT_EQ(ProcState(pid), 0);
  EXPECT_TRUE(NoChildrenLeft());
}

TEST(ProcessSupervisor, DescribeExitTexts) {
  EXPECT_EQ(DescribeExit(3, 0), "exit code 3");
  EXPECT_EQ(DescribeExit(-1, SIGTERM), "killed by signal 15 (SIGTERM)");
  EXPECT_EQ(DescribeExit(-1, 0), "exit status unknown");
}

TEST(StopSignal, SigintAndSigtermOnlySetTheFlag) {
  ResetStopRequest();
  InstallStopSignalHandlers();
  EXPECT_FALSE(StopRequested());
  ASSERT_EQ(::raise(SIGINT), 0);  // the process survives: the handler only sets the flag
  EXPECT_TRUE(StopRequested());
  EXPECT_EQ(StopSignal(), SIGINT);
  ResetStopRequest();
  EXPECT_FALSE(StopRequested());
  ASSERT_EQ(::raise(SIGTERM), 0);
  EXPECT_EQ(StopSignal(), SIGTERM);
  ResetStopRequest();
}

TEST(StopSignal, ChildrenDoNotInheritTheHandler) {
  InstallStopSignalHandlers();
  ProcessSupervisor dut;
  ProcessSpec spec;
  spec.name = "sleep";
  spec.argv = {"/bin/sleep", "30"};
  dut.Start(spec);
  dut.Kill("sleep", SIGINT);
  const auto events = PollUntilEvent(dut, std::chrono::milliseconds(3000));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].signal, SIGINT);
  EXPECT_FALSE(StopRequested());  // the signal went to the child's group only
}

}  // namespace
}  // namespace hpp
