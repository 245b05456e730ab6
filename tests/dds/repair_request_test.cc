// The token a secured participant announces so that a peer may signal it (dds/repair_request.h):
// it names this process and no other, and only on this host.
#include "dds/repair_request.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

namespace hpp {
namespace {

TEST(RepairRequest, ThisProcessTokenNamesThisProcessOnThisHost) {
  const std::string token = ThisProcessToken();
  EXPECT_EQ(token.substr(0, token.find(':')), std::to_string(::getpid())) << token;
  EXPECT_EQ(SignalablePid(token, BootId()), ::getpid());
  EXPECT_EQ(BootId().size(), 36u) << BootId();  // a UUID
}

TEST(RepairRequest, AnotherHostAStaleStartTimeOrAMalformedTokenNamesNoProcess) {
  const std::string token = ThisProcessToken();
  const std::string pid = std::to_string(::getpid());
  EXPECT_EQ(SignalablePid(token, "00000000-0000-0000-0000-000000000000"), 0);
  EXPECT_EQ(SignalablePid(token, ""), 0);
  EXPECT_EQ(SignalablePid(pid + ":1", BootId()), 0);  // the pid, recycled: another start time
  EXPECT_EQ(SignalablePid(pid, BootId()), 0);
  EXPECT_EQ(SignalablePid(pid + ":", BootId()), 0);
  EXPECT_EQ(SignalablePid("x" + token, BootId()), 0);
  EXPECT_EQ(SignalablePid("1:" + token.substr(token.find(':') + 1), BootId()), 0);  // never init
}

TEST(RepairRequest, AProcessThatHasEndedIsNotNamed) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::pause();  // killed below
    ::_exit(0);
  }
  // The child's token, read the way a peer would: its pid and its own start time.
  std::string stat;
  {
    FILE* f = std::fopen(("/proc/" + std::to_string(child) + "/stat").c_str(), "r");
    ASSERT_NE(f, nullptr);
    char buf[1024];
    stat.assign(buf, std::fread(buf, 1, sizeof buf, f));
    std::fclose(f);
  }
  std::string rest = stat.substr(stat.rfind(')') + 2);
  for (int k = 3; k < 22; ++k) rest = rest.substr(rest.find(' ') + 1);
  const std::string token = std::to_string(child) + ":" + rest.substr(0, rest.find(' '));
  EXPECT_EQ(SignalablePid(token, BootId()), child);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_EQ(SignalablePid(token, BootId()), 0);
}

}  // namespace
}  // namespace hpp
