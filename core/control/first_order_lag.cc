#include "core/control/first_order_lag.h"

#include <algorithm>
#include <cmath>

#include "core/control/param_check.h"

namespace hpp {

void FirstOrderLagParams::Validate() const {
  constexpr const char* kBlock = "FirstOrderLag";
  param_check::Positive(kBlock, "time_constant_s", time_constant_s);
  param_check::NotNan(kBlock, "y_min", y_min);
  param_check::NotNan(kBlock, "y_max", y_max);
  param_check::Ordered(kBlock, "y_min", y_min, "y_max", y_max);
}

FirstOrderLag::FirstOrderLag(const FirstOrderLagParams& params) : params_(params) {
  params_.Validate();
}

double FirstOrderLag::Alpha(double dt_s) const {
  if (!(dt_s > 0.0)) return 0.0;
  if (dt_s != cached_dt_s_) {
    // 1 − e^{−x} computed as −expm1(−x): accurate for small dt/T, exactly 1 for huge ones.
    cached_alpha_ = -std::expm1(-dt_s / params_.time_constant_s);
    cached_dt_s_ = dt_s;
  }
  return cached_alpha_;
}

double FirstOrderLag::Step(FirstOrderLagState& state, double u, double dt_s) const {
  const double y = state.y + Alpha(dt_s) * (u - state.y);
  state.y = std::clamp(y, params_.y_min, params_.y_max);
  return state.y;
}

}  // namespace hpp
