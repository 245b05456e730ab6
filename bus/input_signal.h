#pragma once
// Wake-up for a node thread that waits for inputs: every reader of a bus notifies it when a
// sample arrives (from a DDS listener thread or from an in-process writer).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace hpp {

class InputSignal {
 public:
  void Notify() {
    {
      std::lock_guard lock(mutex_);
      ++count_;
    }
    cv_.notify_all();
  }
  std::uint64_t count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  // Waits until count() != seen or the deadline passes; returns the new count.
  std::uint64_t WaitChange(std::uint64_t seen, std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    cv_.wait_until(lock, deadline, [&] { return count_ != seen; });
    return count_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t count_ = 0;
};

}  // namespace hpp
