#pragma once
// What the bus needs of a message type: the four header fields every IDL struct carries
// (idl/hpp_msgs.idl): @key id, stamp_ns, seq, wall_send_ns, with fastddsgen's accessors.

#include <chrono>
#include <concepts>
#include <cstdint>

namespace hpp {

template <class T>
concept BusMessage = std::copyable<T> && requires(T m, const T c) {
  { c.id() } -> std::convertible_to<std::uint32_t>;
  { c.stamp_ns() } -> std::convertible_to<std::int64_t>;
  { c.seq() } -> std::convertible_to<std::uint64_t>;
  { c.wall_send_ns() } -> std::convertible_to<std::int64_t>;
  m.stamp_ns(std::int64_t{});
  m.seq(std::uint64_t{});
  m.wall_send_ns(std::int64_t{});
};

// Wall clock for wall_ stamps: system clock (comparable between processes and, with NTP,
// between hosts), ns since the Unix epoch.
inline std::int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Monotonic clock for holds and pacing (system-wide CLOCK_MONOTONIC on Linux), ns.
inline std::int64_t SteadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace hpp
