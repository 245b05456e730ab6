// The pure parts of the unplanned-fault handling (launch/unplanned_faults.h): where a dead node
// had got to, the kill event added to the scenario, and the process state from /proc.
#include "launch/unplanned_faults.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <yaml-cpp/yaml.h>

namespace hpp {
namespace {

TEST(DeathStamp, IsTheFirstTickAfterTheLastSampleSent) {
  const NodeSchedule asset{SimTime::FromMilliseconds(20), kZeroTime};
  EXPECT_EQ(DeathStamp(asset, 40'000'000, kZeroTime), SimTime::FromMilliseconds(60));
  const NodeSchedule plant{SimTime::FromMilliseconds(100), SimTime::FromMilliseconds(10)};
  EXPECT_EQ(DeathStamp(plant, 210'000'000, kZeroTime), SimTime::FromMilliseconds(310));
  // Nothing sent: it died before its first tick (after a restart: its first tick from then).
  EXPECT_EQ(DeathStamp(plant, std::nullopt, kZeroTime), SimTime::FromMilliseconds(10));
  EXPECT_EQ(DeathStamp(plant, std::nullopt, SimTime::FromMilliseconds(250)), SimTime::FromMilliseconds(310));
}

TEST(AddKillEvent, AppendsALowerCaseKillAtTheExactNanosecond) {
  const std::string with = AddKillEvent("name: x\nevents:\n  - {at_s: 5, kind: agc_on}\n", "WPP",
                                        SimTime::FromNanoseconds(176'740'000'001));
  const YAML::Node root = YAML::Load(with);
  ASSERT_EQ(root["events"].size(), 2u);
  EXPECT_EQ(root["events"][0]["kind"].as<std::string>(), "agc_on");
  EXPECT_EQ(root["events"][1]["kind"].as<std::string>(), "kill");
  EXPECT_EQ(root["events"][1]["node"].as<std::string>(), "wpp");
  EXPECT_EQ(root["events"][1]["at_s"].as<std::string>(), "176.740000001");
  EXPECT_EQ(SimTime::FromSeconds(root["events"][1]["at_s"].as<double>()).ns(), 176'740'000'001);
  const YAML::Node none = YAML::Load(AddKillEvent("name: x\n", "wt01", SimTime::FromWholeSeconds(3)));
  ASSERT_EQ(none["events"].size(), 1u);
  EXPECT_EQ(none["events"][0]["node"].as<std::string>(), "wt01");
}

TEST(ProcessState, SeesAStoppedChild) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::pause();
    ::_exit(0);
  }
  ::kill(child, SIGSTOP);
  char state = 0;
  for (int i = 0; i < 500 && state != 'T'; ++i) {  // the stop takes effect asynchronously
    state = ProcessState(child);
    if (state != 'T') std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(state, 'T');
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_EQ(ProcessState(child), 0);  // reaped: no /proc entry
  EXPECT_NE(ProcessState(::getpid()), 0);
}

}  // namespace
}  // namespace hpp
