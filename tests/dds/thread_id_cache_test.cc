// dds/thread_id_cache.cc answers syscall(SYS_gettid) from a per-thread copy: the answer must be
// the kernel's on every thread, in a forked child, and every other call must pass unchanged.
#include "dds/thread_id_cache.h"

#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <string>
#include <thread>
#include <vector>

namespace hpp {
namespace {

// The kernel's id of the calling thread, from /proc/thread-self -> "<pid>/task/<tid>".
long KernelThreadId() {
  char link[PATH_MAX] = {};
  const ssize_t n = readlink("/proc/thread-self", link, sizeof link - 1);
  if (n <= 0) return -1;
  const std::string text(link, static_cast<std::size_t>(n));
  return std::stol(text.substr(text.rfind('/') + 1));
}

TEST(ThreadIdCache, BoundForSharedLibraries) { EXPECT_TRUE(ThreadIdCacheActive()); }

TEST(ThreadIdCache, EveryThreadGetsItsOwnKernelId) {
  constexpr int kThreads = 6;
  std::vector<long> seen(kThreads * 2), kernel(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      seen[2 * i] = syscall(SYS_gettid);
      seen[2 * i + 1] = syscall(SYS_gettid);  // from the copy
      kernel[i] = KernelThreadId();
    });
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < kThreads; ++i) {
    EXPECT_EQ(seen[2 * i], kernel[i]) << "thread " << i;
    EXPECT_EQ(seen[2 * i + 1], kernel[i]) << "thread " << i;
    EXPECT_NE(kernel[i], static_cast<long>(getpid()));
  }
  EXPECT_EQ(syscall(SYS_gettid), KernelThreadId());
  EXPECT_EQ(syscall(SYS_gettid), static_cast<long>(getpid()));  // gtest runs on the main thread
}

TEST(ThreadIdCache, ForkedChildGetsItsOwnId) {
  ASSERT_GT(syscall(SYS_gettid), 0);  // the parent's copy is filled before the fork
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(syscall(SYS_gettid) == static_cast<long>(getpid()) ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child answered with its parent's thread id";
}

TEST(ThreadIdCache, OtherCallsPassThrough) {
  EXPECT_EQ(syscall(SYS_getpid), static_cast<long>(getpid()));
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const char text[] = "abc";
  EXPECT_EQ(syscall(SYS_write, fds[1], text, 3), 3);
  char back[4] = {};
  EXPECT_EQ(read(fds[0], back, 3), 3);
  EXPECT_STREQ(back, "abc");
  EXPECT_EQ(syscall(SYS_close, fds[0]), 0);
  EXPECT_EQ(syscall(SYS_close, -1), -1);  // errors come back as -1 with errno, as before
  EXPECT_EQ(errno, EBADF);
  close(fds[1]);
}

}  // namespace
}  // namespace hpp
