#include "launch/two_workers.h"

#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace hpp {

void RunOnTwoWorkers(std::size_t n, const std::function<void(std::size_t i, int worker)>& job) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const auto work = [&](int worker) {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        job(i, worker);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::thread helper(work, 1);
  work(0);
  helper.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace hpp
