// --rt-priority and --sched-batch (host/rt_priority.h): the range is checked, the check leaves the
// caller on the normal scheduler, and a switch really makes the thread (and the threads it starts)
// SCHED_FIFO or SCHED_BATCH.
#include "host/rt_priority.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <thread>

namespace hpp {
namespace {

TEST(RtPriority, OutOfRangePrioritiesAreRefusedWithTheRange) {
  EXPECT_NE(SetRealTimePriority(0).find("1..98"), std::string::npos);
  EXPECT_NE(SetRealTimePriority(99).find("got 99"), std::string::npos);
  EXPECT_EQ(::sched_getscheduler(0), SCHED_OTHER);
}

TEST(RtPriority, CheckLeavesTheCallerOnTheNormalScheduler) {
  const std::string err = CheckRealTimePriority(5);
  if (!err.empty()) {
    EXPECT_NE(::geteuid(), 0u) << "root must be allowed SCHED_FIFO: " << err;
    GTEST_SKIP() << "no SCHED_FIFO here: " << err;
  }
  EXPECT_EQ(::sched_getscheduler(0), SCHED_OTHER);
}

TEST(RtPriority, ASwitchedThreadAndItsChildrenRunSchedFifo) {
  // In a thread of its own, so that the test process keeps the normal scheduler.
  std::string err;
  int policy = -1, child_policy = -1, prio = -1;
  std::thread t([&] {
    err = SetRealTimePriority(7);
    if (!err.empty()) return;
    policy = ::sched_getscheduler(0);
    sched_param p{};
    ::sched_getparam(0, &p);
    prio = p.sched_priority;
    std::thread child([&] { child_policy = ::sched_getscheduler(0); });
    child.join();
  });
  t.join();
  if (!err.empty()) GTEST_SKIP() << "no SCHED_FIFO here: " << err;
  EXPECT_EQ(policy, SCHED_FIFO);
  EXPECT_EQ(prio, 7);
  EXPECT_EQ(child_policy, SCHED_FIFO);  // DDS threads started after the switch inherit it
  EXPECT_EQ(::sched_getscheduler(0), SCHED_OTHER);
}

TEST(RtPriority, ABatchThreadAndItsChildrenRunSchedBatchAtTheSameNice) {
  std::string err;
  int policy = -1, child_policy = -1, nice_before = 0, nice_after = 0;
  std::thread t([&] {
    errno = 0;
    nice_before = ::nice(0);
    err = SetBatchScheduling();
    if (!err.empty()) return;
    policy = ::sched_getscheduler(0);
    nice_after = ::nice(0);
    std::thread child([&] { child_policy = ::sched_getscheduler(0); });
    child.join();
  });
  t.join();
  ASSERT_EQ(err, "");  // SCHED_BATCH needs no privilege
  EXPECT_EQ(policy, SCHED_BATCH);
  EXPECT_EQ(child_policy, SCHED_BATCH);  // DDS threads started after the switch inherit it
  EXPECT_EQ(nice_after, nice_before);    // the same CPU share as before, only no wake-up preemption
  EXPECT_EQ(::sched_getscheduler(0), SCHED_OTHER);
}

}  // namespace
}  // namespace hpp
