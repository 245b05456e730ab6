#pragma once
// Parameter checks shared by the wind-turbine blocks (core/physics/wind only). Each throws
// std::invalid_argument with "<Block>: <name> must be <rule>, got <value>".

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hpp::wind_check {

[[noreturn]] inline void Fail(std::string_view block, std::string_view name,
                              std::string_view rule, double value) {
  std::ostringstream os;
  os.precision(10);
  os << block << ": " << name << " must be " << rule << ", got " << value;
  throw std::invalid_argument(os.str());
}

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
