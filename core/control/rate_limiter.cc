#include "core/control/rate_limiter.h"

#include <cmath>

#include "core/control/param_check.h"

namespace hpp {

void RateLimiterParams::Validate() const {
  constexpr const char* kBlock = "RateLimiter";
  param_check::Positive(kBlock, "rise_per_s", rise_per_s);
  param_check::Positive(kBlock, "fall_per_s", fall_per_s);
}

RateLimiter::RateLimiter(const RateLimiterParams& params) : params_(params) {
  params_.Validate();
}

namespace {
// Largest allowed change for a rate over dt; inf·0 would be NaN, so infinity is kept.
double MaxChange(double rate_per_s, double dt_s) {
  if (std::isinf(rate_per_s)) return rate_per_s;
  return dt_s > 0.0 ? rate_per_s * dt_s : 0.0;
}
}  // namespace

double RateLimiter::Step(RateLimiterState& state, double u, double dt_s) const {
  const double max_up = MaxChange(params_.rise_per_s, dt_s);
  const double max_down = MaxChange(params_.fall_per_s, dt_s);
  const double change = u - state.y;
  if (change > max_up) {
    state.y += max_up;
  } else if (change < -max_down) {
    state.y -= max_down;
  } else {
    state.y = u;  // within reach: land exactly on the input (no rounding residue)
  }
  return state.y;
}

}  // namespace hpp
