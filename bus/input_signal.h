#pragma once
// Wake-up for a node thread that waits for inputs: every reader of a bus notifies it when a
// sample arrives (from a DDS listener thread or from an in-process writer).
//
// Every Notify counts; a waiter says which count it needs (WaitUntilCount) and is woken only
// when that count is reached (or at its deadline), not at every arrival. A lockstep node that
// waits for 34 asset samples is then woken once, not 34 times: on a 2-core machine, thread
// wake-ups, not the physics, are what the distributed run spends its time on.
// Lost wake-ups cannot happen: the waiter publishes its target before it tests the count, a
// notifier bumps the count before it tests the target (both sequentially consistent), and the
// notifier takes the mutex before it notifies.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <shared_mutex>

namespace hpp {

class InputSignal {
 public:
  // Arrival-driven lockstep (RunLockstepOnArrival, bus/lockstep_runner.h): while a driver is
  // attached, the Notify that reaches the count the driver armed calls OnArrivals() on the
  // notifying thread (a DDS listener), so the node ticks there instead of waking its own thread:
  // one thread wake-up per tick instead of two. OnArrivals must not block.
  class Driver {
   public:
    virtual ~Driver() = default;
    virtual void OnArrivals() = 0;
  };
  void AttachDriver(Driver* driver) {
    std::unique_lock lock(driver_mutex_);
    drive_at_.store(kNobody);
    driver_.store(driver);
  }
  // After Detach returns, no call of the driver is in flight and none follows.
  void DetachDriver() {
    std::unique_lock lock(driver_mutex_);
    driver_.store(nullptr);
    drive_at_.store(kNobody);
  }
  // The driver is called at the first Notify that brings count() to >= target.
  void ArmDriver(std::uint64_t target) { drive_at_.store(target); }

  void Notify() {
    const std::uint64_t now = count_.fetch_add(1) + 1;
    if (now >= drive_at_.load() && driver_.load() != nullptr) {
      std::shared_lock lock(driver_mutex_);
      if (Driver* d = driver_.load()) d->OnArrivals();
    }
    if (now < wake_at_.load()) return;  // nobody waits for this count
    {
      std::lock_guard lock(mutex_);
    }
    cv_.notify_all();
  }
  std::uint64_t count() const { return count_.load(); }

  // Waits until count() >= target or the deadline passes; returns the count then.
  std::uint64_t WaitUntilCount(std::uint64_t target, std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    ++waiters_;
    // One waiter: wake at its target. Several (rare): wake at every arrival.
    wake_at_.store(waiters_ == 1 ? target : 0);
    cv_.wait_until(lock, deadline, [&] { return count_.load() >= target; });
    --waiters_;
    wake_at_.store(waiters_ == 0 ? kNobody : 0);
    return count_.load();
  }
  // Waits until count() != seen or the deadline passes; returns the new count.
  std::uint64_t WaitChange(std::uint64_t seen, std::chrono::steady_clock::time_point deadline) {
    return WaitUntilCount(seen + 1, deadline);
  }

 private:
  static constexpr std::uint64_t kNobody = std::numeric_limits<std::uint64_t>::max();
  std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> wake_at_{kNobody};
  int waiters_ = 0;  // guarded by mutex_
  std::shared_mutex driver_mutex_;  // shared: a call of the driver in flight
  std::atomic<Driver*> driver_{nullptr};
  std::atomic<std::uint64_t> drive_at_{kNobody};
};

}  // namespace hpp
