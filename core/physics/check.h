#pragma once
// Internal helpers for the Validate() methods of the physics blocks. Each throws
// std::invalid_argument with "<Block>: <name> must be <rule>, got <value>".
// Used only by core/physics sources; not part of any block's public API.

#include <stdexcept>
#include <string>
#include <string_view>

#include "core/control/param_check.h"

namespace hpp::physics_check {

// Message format and throwing are shared with the control blocks (core/control/param_check.h).
using param_check::Fail;
inline std::string Format(double v) { return param_check::FormatValue(v); }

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
