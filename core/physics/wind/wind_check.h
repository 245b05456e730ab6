#pragma once
// Parameter checks shared by the wind-turbine blocks (core/physics/wind only). Each throws
// std::invalid_argument with "<Block>: <name> must be <rule>, got <value>".

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/control/param_check.h"

namespace hpp::wind_check {

// Message format and throwing are shared with the control blocks (core/control/param_check.h).
using param_check::Fail;

// Finite and > 0 (NaN and inf fail).
inline void PositiveFinite(std::string_view block, std::string_view name, double value) {
  if (!(value > 0.0) || value - value != 0.0) Fail(block, name, "> 0 and finite", value);
}

// Finite and >= 0.
inline void NonNegativeFinite(std::string_view block, std::string_view name, double value) {
  if (!(value >= 0.0) || value - value != 0.0) Fail(block, name, ">= 0 and finite", value);
}

// lo <= value <= hi (NaN fails).
inline void InRange(std::string_view block, std::string_view name, double value, double lo,
                    double hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream rule;
    rule << "in [" << lo << ", " << hi << "]";
    Fail(block, name, rule.str(), value);
  }
}

}  // namespace hpp::wind_check
