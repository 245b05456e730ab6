#pragma once
// Small helpers for the Validate() methods of the control blocks: each throws
// std::invalid_argument with "<Block>: <name> must be <rule>, got <value>".
// Not part of the public API of any block; used by the core/control and core/physics sources.

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hpp::param_check {

inline std::string FormatValue(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

[[noreturn]] inline void Fail(std::string_view block, std::string_view name,
                              std::string_view rule, double value) {
  std::string msg;
  msg.append(block).append(": ").append(name).append(" must be ").append(rule);
  msg.append(", got ").append(FormatValue(value));
  throw std::invalid_argument(msg);
}

// value > 0 (NaN fails). Infinity passes.
inline void Positive(std::string_view block, std::string_view name, double value) {
  if (!(value > 0.0)) Fail(block, name, "> 0", value);
}

// value >= 0 (NaN fails). Infinity passes.
inline void NonNegative(std::string_view block, std::string_view name, double value) {
  if (!(value >= 0.0)) Fail(block, name, ">= 0", value);
}

// Finite (not NaN, not +-inf).
inline void Finite(std::string_view block, std::string_view name, double value) {
  if (!(value - value == 0.0)) Fail(block, name, "finite", value);
}

// Not NaN (infinite bounds allowed).
inline void NotNan(std::string_view block, std::string_view name, double value) {
  if (value != value) Fail(block, name, "a number", value);
}

// lo <= hi, message names both.
inline void Ordered(std::string_view block, std::string_view lo_name, double lo,
                    std::string_view hi_name, double hi) {
  if (!(lo <= hi)) {
    std::string msg;
    msg.append(block).append(": ").append(lo_name).append(" must be <= ").append(hi_name);
    msg.append(", got ").append(lo_name).append(" = ").append(FormatValue(lo));
    msg.append(" > ").append(hi_name).append(" = ").append(FormatValue(hi));
    throw std::invalid_argument(msg);
  }
}

}  // namespace hpp::param_check
