#include "core/control/saturation.h"

#include <algorithm>

#include "core/control/param_check.h"

namespace hpp {

void SaturationParams::Validate() const {
  constexpr const char* kBlock = "Saturation";
  param_check::NotNan(kBlock, "min", min);
  param_check::NotNan(kBlock, "max", max);
  param_check::Ordered(kBlock, "min", min, "max", max);
}

Saturation::Saturation(const SaturationParams& params) : params_(params) { params_.Validate(); }

double Saturation::Apply(double u) const { return std::clamp(u, params_.min, params_.max); }

}  // namespace hpp
