#pragma once
// Band-limited Gaussian measurement noise: white noise through a first-order low-pass.
//
//   Continuous:  dn/dt = −ω_c·n + ω_c·w(t),   ω_c = 2π·f_c,   stationary σ_n = σ
//                (an Ornstein–Uhlenbeck process; spectrum flat up to f_c, −20 dB/dec above,
//                autocorrelation σ²·e^{−ω_c·|τ|}).
//   Discrete:    n[k+1] = a·n[k] + σ·√(1 − a²)·ξ[k],   a = e^{−ω_c·dt},  ξ[k] ~ N(0, 1)
//
// The discrete form is the exact sampling of the continuous process (not an approximation),
// so the output variance is σ² and the correlation between samples is e^{−ω_c·dt} for ANY
// step dt, including steps that change from call to call. The scaling √(1 − a²) is what keeps
// the output σ at the requested value whatever the bandwidth and step. The first sample is
// drawn from the stationary distribution (n[0] = σ·ξ), so statistics hold from the start.
// a is computed with PortableExp and ξ from RandomGenerator, so a seeded stream is identical
// bit for bit on every platform (this file is also compiled with -ffp-contract=off).
//
// Input: dt_s (s). Output: the noise sample n (unit of σ: MW, Hz, ...). σ = 0 gives 0 and
// consumes no random draws.

#include <cstdint>

#include "core/physics/random.h"

namespace hpp {

struct BandLimitedNoiseParams {
  double sigma = 0.0;           // stationary standard deviation, ≥ 0 (unit of the signal)
  double bandwidth_hz = 25.0;   // corner frequency f_c, > 0
  void Validate() const;
};

struct BandLimitedNoiseState {
  RandomGenerator rng;
  double n = 0.0;               // current sample
};

class BandLimitedNoise {
 public:
  explicit BandLimitedNoise(const BandLimitedNoiseParams& params);

  // State seeded with `seed`, first sample drawn from the stationary distribution.
  BandLimitedNoiseState InitialState(std::uint64_t seed) const;

  // Advances the process by dt_s (≤ 0: unchanged) and returns the new sample.
  double Step(BandLimitedNoiseState& state, double dt_s) const;

  const BandLimitedNoiseParams& params() const { return params_; }

 private:
  BandLimitedNoiseParams params_;
};

}  // namespace hpp
