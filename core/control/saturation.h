#pragma once
// Saturation (clamp) block.
//
//   y = min(max(u, min), max)
//
// Memoryless, so there is no state and no discretisation. min and max are in the unit of
// the signal; ±inf disables a side. Validation requires min ≤ max (the message names both).

#include <limits>

namespace hpp {

struct SaturationParams {
  double min = -std::numeric_limits<double>::infinity();  // lower limit
  double max = std::numeric_limits<double>::infinity();   // upper limit, ≥ min
  // Throws std::invalid_argument naming the bad parameter(s) and value(s).
  void Validate() const;
};

class Saturation {
 public:
  explicit Saturation(const SaturationParams& params);

  // Clamped input.
  double Apply(double u) const;
  // True when Apply(u) != u (u strictly outside [min, max]).
  bool IsSaturated(double u) const { return u < params_.min || u > params_.max; }

  const SaturationParams& params() const { return params_; }

 private:
  SaturationParams params_;
};

}  // namespace hpp
