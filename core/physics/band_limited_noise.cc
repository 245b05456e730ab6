#include "core/physics/band_limited_noise.h"

#include <cmath>
#include <numbers>

#include "core/physics/check.h"

namespace hpp {

void BandLimitedNoiseParams::Validate() const {
  physics_check::NonNegative("BandLimitedNoise", "sigma", sigma);
  physics_check::Positive("BandLimitedNoise", "bandwidth_hz", bandwidth_hz);
}

BandLimitedNoise::BandLimitedNoise(const BandLimitedNoiseParams& params) : params_(params) {
  params_.Validate();
}

BandLimitedNoiseState BandLimitedNoise::InitialState(std::uint64_t seed) const {
  BandLimitedNoiseState s{RandomGenerator(seed), 0.0};
  if (params_.sigma > 0.0) s.n = params_.sigma * s.rng.NextGaussian();
  return s;
}

double BandLimitedNoise::Step(BandLimitedNoiseState& state, double dt_s) const {
  if (!(params_.sigma > 0.0) || !(dt_s > 0.0)) return state.n;
  const double a = PortableExp(-2.0 * std::numbers::pi * params_.bandwidth_hz * dt_s);
  const double gain = params_.sigma * std::sqrt(1.0 - a * a);
  state.n = a * state.n + gain * state.rng.NextGaussian();
  return state.n;
}

}  // namespace hpp
