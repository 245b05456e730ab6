#include "core/time/sim_time.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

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
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%llu.%09llu s", negative ? "-" : "",
                static_cast<unsigned long long>(mag / 1'000'000'000ULL),
                static_cast<unsigned long long>(mag % 1'000'000'000ULL));
  return buf;
}

}  // namespace hpp
