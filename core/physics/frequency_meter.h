#pragma once
// Local frequency measurement of an asset: a PLL modelled as a first-order lag, plus optional
// band-limited Gaussian noise.
//
//   Continuous:  T_pll·df_m/dt = f − f_m,    F_m(s)/F(s) = 1/(1 + T_pll·s),  T_pll = 20 ms
//   Discrete:    f_m[k+1] = f_m[k] + (1 − e^{−dt/T_pll})·(f[k] − f_m[k])   (exact for f held
//                over the step, FirstOrderLag)
//   Output:      f_meas = f_m + n,  n band-limited noise (σ noise_sigma_hz, default 0 = off)
//
// Inputs: true frequency at the asset f (Hz), step dt_s (s). Output: measured frequency (Hz).

#include <cstdint>

#include "core/control/first_order_lag.h"
#include "core/physics/band_limited_noise.h"

namespace hpp {

struct FrequencyMeterParams {
  double pll_time_constant_s = 0.02;  // T_pll > 0
  double noise_sigma_hz = 0.0;        // ≥ 0; 0 = noiseless
  double noise_bandwidth_hz = 25.0;   // > 0
  void Validate() const;
};

struct FrequencyMeterState {
  FirstOrderLagState pll;
  BandLimitedNoiseState noise;
};

class FrequencyMeter {
 public:
  explicit FrequencyMeter(const FrequencyMeterParams& params);

  // Settled on f0_hz (no start-up transient).
  FrequencyMeterState InitialState(double f0_hz, std::uint64_t seed = 0) const;

  double Step(FrequencyMeterState& state, double f_true_hz, double dt_s) const;

  const FrequencyMeterParams& params() const { return params_; }

 private:
  FrequencyMeterParams params_;
  FirstOrderLag pll_;
  BandLimitedNoise noise_;
};

}  // namespace hpp
