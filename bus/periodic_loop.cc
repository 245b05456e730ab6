#include "bus/periodic_loop.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hpp {

void PeriodicLoopParams::Validate() const {
  if (period <= kZeroTime) {
    throw std::invalid_argument("PeriodicLoopParams: period must be > 0, got " + period.ToString());
  }
  if (!(std::isfinite(speed_factor) && speed_factor > 0.0)) {
    std::ostringstream os;
    os << "PeriodicLoopParams: speed_factor must be finite and > 0, got " << speed_factor;
    throw std::invalid_argument(os.str());
  }
}

PeriodicLoop::PeriodicLoop(PeriodicLoopParams params) : params_(params) { params_.Validate(); }

PeriodicLoopStats PeriodicLoop::Run(SimTime end, const std::function<bool(SimTime)>& tick) const {
  return Run(kZeroTime, end, std::chrono::steady_clock::now(), tick);
}

PeriodicLoopStats PeriodicLoop::Run(SimTime from, SimTime end, std::chrono::steady_clock::time_point origin,
                                    const std::function<bool(SimTime)>& tick) const {
  using Clock = std::chrono::steady_clock;
  PeriodicLoopStats stats;
  const auto start = origin;
  auto slot = [&](std::int64_t k) {
    const double wall_ns = static_cast<double>(params_.period.ns()) * static_cast<double>(k) / params_.speed_factor;
    return start + std::chrono::nanoseconds(static_cast<std::int64_t>(wall_ns));
  };
  auto last_log = Clock::now() - std::chrono::seconds(1);
  std::int64_t unlogged = 0;
  const std::int64_t first = std::max<std::int64_t>(0, (from.ns() + params_.period.ns() - 1) / params_.period.ns());
  for (std::int64_t k = first; params_.period * k < end; ++k) {
    const auto w = slot(k);
    std::this_thread::sleep_until(w);
    const auto late = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - w).count();
    if (late > stats.max_start_late_ns) stats.max_start_late_ns = late;
    ++stats.ticks;
    if (!tick(params_.period * k)) break;
    if (Clock::now() > slot(k + 1)) {
      ++stats.overruns;
      ++unlogged;
      if (Clock::now() - last_log >= std::chrono::seconds(1)) {
        spdlog::warn("periodic loop: {} overrun(s), latest at tick {}", unlogged, (params_.period * k).ToString());
        last_log = Clock::now();
        unlogged = 0;
      }
    }
  }
  return stats;
}

}  // namespace hpp
