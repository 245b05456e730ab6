#pragma once
// Internal helpers for the Validate() methods of the physics blocks. Each throws
// std::invalid_argument with "<Block>: <name> must be <rule>, got <value>".
// Used only by core/physics sources; not part of any block's public API.

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hpp::physics_check {

inline std::string Format(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

[[noreturn]] inline void Fail(std::string_view block, std::string_view name,
                              std::string_view rule, double value) {
  std::string msg;
  msg.append(block).append(": ").append(name).append(" must be ").append(rule);
  msg.append(", got ").append(Format(value));
  throw std::invalid_argument(msg);
}

// Finite and > 0.
inline void Positive(std::string_view block, std::string_view name, double v) {
  if (!(v > 0.0) || !(v - v == 0.0)) Fail(block, name, "finite and > 0", v);
}

// > 0; +inf allowed (used for "no limit").
inline void PositiveOrInf(std::string_view block, std::string_view name, double v) {
  if (!(v > 0.0)) Fail(block, name, "> 0", v);
}

// Finite and >= 0.
inline void NonNegative(std::string_view block, std::string_view name, double v) {
  if (!(v >= 0.0) || !(v - v == 0.0)) Fail(block, name, "finite and >= 0", v);
}

// Finite.
inline void Finite(std::string_view block, std::string_view name, double v) {
  if (!(v - v == 0.0)) Fail(block, name, "finite", v);
}

// lo <= v <= hi (closed interval), finite.
inline void InRange(std::string_view block, std::string_view name, double v, double lo,
                    double hi) {
  if (!(v >= lo && v <= hi)) {
    Fail(block, name, "in [" + Format(lo) + ", " + Format(hi) + "]", v);
  }
}

// lo < v <= hi.
inline void InHalfOpenRange(std::string_view block, std::string_view name, double v, double lo,
                            double hi) {
  if (!(v > lo && v <= hi)) {
    Fail(block, name, "in (" + Format(lo) + ", " + Format(hi) + "]", v);
  }
}

}  // namespace hpp::physics_check
