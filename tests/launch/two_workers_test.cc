// RunOnTwoWorkers (launch/two_workers.h): every job runs once, on two threads at the same time,
// and an exception waits for the other jobs, then the lowest index's is rethrown.
#include "launch/two_workers.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hpp {
namespace {

TEST(TwoWorkers, EveryJobRunsOnceAndBothWorkersTakeJobs) {
  std::vector<int> runs(50, 0);
  std::mutex m;
  std::set<int> workers;
  std::set<std::thread::id> threads;
  RunOnTwoWorkers(runs.size(), [&](std::size_t i, int worker) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // long enough for the helper to start
    std::lock_guard lock(m);
    ++runs[i];
    workers.insert(worker);
    threads.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(runs, std::vector<int>(50, 1));
  EXPECT_EQ(workers, (std::set<int>{0, 1}));
  EXPECT_EQ(threads.size(), 2u);
}

TEST(TwoWorkers, TwoJobsRunAtTheSameTime) {
  // Each job waits for the other to have started: this only ends if both run at once.
  std::atomic<int> started{0};
  RunOnTwoWorkers(2, [&](std::size_t, int) {
    ++started;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (started.load() < 2 && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
  });
  EXPECT_EQ(started.load(), 2);
}

TEST(TwoWorkers, TheLowestThrowingIndexIsRethrownAfterEveryJobRan) {
  std::atomic<int> ran{0};
  try {
    RunOnTwoWorkers(10, [&](std::size_t i, int) {
      ++ran;
      if (i == 3 || i == 7) throw std::runtime_error("job " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "job 3");
  }
  EXPECT_EQ(ran.load(), 10);
}

TEST(TwoWorkers, NoJobIsFine) {
  int calls = 0;
  RunOnTwoWorkers(0, [&](std::size_t, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace hpp
