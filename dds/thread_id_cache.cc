#include "dds/thread_id_cache.h"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdarg>

namespace {

using SyscallFn = long (*)(long, ...);

thread_local long cached_tid = 0;

SyscallFn NextSyscall() {
  static const SyscallFn next = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
  return next;
}

// The child of a fork runs the forking thread under a new id.
[[maybe_unused]] const int kAtFork = pthread_atfork(nullptr, nullptr, [] { cached_tid = 0; });

}  // namespace

extern "C" long syscall(long number, ...) {
  if (number == SYS_gettid) {
    if (cached_tid == 0) cached_tid = NextSyscall()(SYS_gettid);
    return cached_tid;
  }
  // x86-64 and aarch64 pass up to six integer arguments in registers; reading six longs and
  // handing them on is what the C library's own wrapper does with its variadic arguments.
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& v : a) v = va_arg(args, long);
  va_end(args);
  return NextSyscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

namespace hpp {

bool ThreadIdCacheActive() {
  using Own = long (*)(long, ...);
  return reinterpret_cast<Own>(dlsym(RTLD_DEFAULT, "syscall")) == static_cast<Own>(&::syscall);
}

}  // namespace hpp
