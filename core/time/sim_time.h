#pragma once
// Simulation time as an integer count of nanoseconds (SPEC R-T1).
//
// Time never accumulates in floating point: a run advances by adding integer steps, so the
// k-th tick of a 10 ms base step is exactly k * 10'000'000 ns however long the run is.
// Conversions to and from seconds exist for the math (dt of an integrator, plotting) and for
// human-written scenario files; FromSeconds rounds to the nearest nanosecond.

#include <cstdint>
#include <compare>
#include <string>

namespace hpp {

class SimTime {
 public:
  constexpr SimTime() = default;

  static constexpr SimTime FromNanoseconds(std::int64_t ns) { return SimTime(ns); }
  static constexpr SimTime FromMicroseconds(std::int64_t us) { return SimTime(us * 1'000); }
  static constexpr SimTime FromMilliseconds(std::int64_t ms) { return SimTime(ms * 1'000'000); }
  static constexpr SimTime FromWholeSeconds(std::int64_t s) { return SimTime(s * 1'000'000'000); }
  // Rounds to the nearest nanosecond; throws std::invalid_argument for NaN/Inf or values
  // outside the int64 range (about ±292 years).
  static SimTime FromSeconds(double t_s);

  constexpr std::int64_t ns() const { return ns_; }
  constexpr double seconds() const { return static_cast<double>(ns_) * 1e-9; }

  constexpr SimTime operator+(SimTime o) const { return SimTime(ns_ + o.ns_); }
  constexpr SimTime operator-(SimTime o) const { return SimTime(ns_ - o.ns_); }
  constexpr SimTime& operator+=(SimTime o) { ns_ += o.ns_; return *this; }
  constexpr SimTime& operator-=(SimTime o) { ns_ -= o.ns_; return *this; }
  constexpr SimTime operator*(std::int64_t k) const { return SimTime(ns_ * k); }
  constexpr auto operator<=>(const SimTime&) const = default;

  // Number of whole steps of `step` in this time (floor for non-negative times).
  constexpr std::int64_t DivFloor(SimTime step) const {
    std::int64_t q = ns_ / step.ns_;
    if ((ns_ % step.ns_ != 0) && ((ns_ < 0) != (step.ns_ < 0))) --q;
    return q;
  }
  constexpr bool IsMultipleOf(SimTime step) const { return step.ns_ != 0 && ns_ % step.ns_ == 0; }

  // "12.345000000 s" style, exact (no float formatting).
  std::string ToString() const;

 private:
  constexpr explicit SimTime(std::int64_t ns) : ns_(ns) {}
  std::int64_t ns_ = 0;
};

inline constexpr SimTime kZeroTime = SimTime::FromNanoseconds(0);
inline constexpr SimTime kOneMillisecond = SimTime::FromMilliseconds(1);
inline constexpr SimTime kOneSecond = SimTime::FromWholeSeconds(1);
// Default lockstep base step (SPEC R-T2).
// "Never" (end of an open window): far beyond any run, small enough that adding a period cannot
// overflow.
inline constexpr SimTime kMaxSimTime = SimTime::FromNanoseconds(std::int64_t{1} << 61);
inline constexpr SimTime kDefaultBaseStep = SimTime::FromMilliseconds(10);

}  // namespace hpp
