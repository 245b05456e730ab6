#include "core/time/sim_time.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace hpp {

SimTime SimTime::FromSeconds(double t_s) {
  if (!std::isfinite(t_s)) {
    throw std::invalid_argument("time in seconds must be finite, got " + std::to_string(t_s));
  }
  const double ns = std::round(t_s * 1e9);
  // 2^63 is exactly representable; anything at or beyond it does not fit.
  constexpr double kLimit = 9.223372036854775808e18;
  if (ns >= kLimit || ns < -kLimit) {
    throw std::invalid_argument("time in seconds out of range: " + std::to_string(t_s));
  }
  return SimTime(static_cast<std::int64_t>(ns));
}

std::string SimTime::ToString() const {
  const bool negative = ns_ < 0;
  // Work in unsigned to keep INT64_MIN well defined.
  const std::uint64_t mag = negative ? (~static_cast<std::uint64_t>(ns_) + 1U)
                                     : static_cast<std::uint64_t>(ns_);
  return fmt::format("{}{}.{:09} s", negative ? "-" : "", mag / 1'000'000'000ULL, mag % 1'000'000'000ULL);
}

}  // namespace hpp
