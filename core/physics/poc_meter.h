#pragma once
// Point-of-connection (PoC) active power meter of a plant or of the whole HPP.
//
//   P_meas(t) = Σ_i P_i(t) + n(t)
//
// where P_i are the asset outputs at the sample instant (MW) and n is band-limited Gaussian
// noise (see band_limited_noise.h): white noise through 1/(1 + s/ω_c), f_c = 25 Hz by
// default, sampled exactly, with stationary σ = noise_sigma_fraction · rating_mw
// (default 0.2 % of the meter's rating). Seeded: the same seed gives the same noise stream
// bit for bit on every platform. No dynamics other than the noise (an ideal transducer).
//
// Inputs: the asset powers (MW) or their sum, the time since the last sample dt_s (s).
// Output: measured power (MW).

#include <cstdint>
#include <span>

#include "core/physics/band_limited_noise.h"

namespace hpp {

struct PocMeterParams {
  double rating_mw = 100.0;              // meter (plant) rating, > 0
  double noise_sigma_fraction = 0.002;   // σ of the noise as a fraction of rating_mw, ≥ 0
  double noise_bandwidth_hz = 25.0;      // noise band limit f_c, > 0
  void Validate() const;
};

struct PocMeterState {
  BandLimitedNoiseState noise;
};

class PocMeter {
 public:
  explicit PocMeter(const PocMeterParams& params);

  PocMeterState InitialState(std::uint64_t seed) const;

  // Measured power for a true PoC power p_true_mw, dt_s after the previous sample.
  double Step(PocMeterState& state, double p_true_mw, double dt_s) const;
  // Same with the true power given as the outputs of the assets behind the meter.
  double Step(PocMeterState& state, std::span<const double> asset_p_mw, double dt_s) const;

  double noise_sigma_mw() const { return noise_.params().sigma; }
  const PocMeterParams& params() const { return params_; }

 private:
  PocMeterParams params_;
  BandLimitedNoise noise_;
};

}  // namespace hpp
