#include "core/physics/poc_meter.h"

#include "core/physics/check.h"

namespace hpp {

void PocMeterParams::Validate() const {
  physics_check::Positive("PocMeter", "rating_mw", rating_mw);
  physics_check::NonNegative("PocMeter", "noise_sigma_fraction", noise_sigma_fraction);
  physics_check::Positive("PocMeter", "noise_bandwidth_hz", noise_bandwidth_hz);
}

namespace {
BandLimitedNoiseParams NoiseParams(const PocMeterParams& p) {
  p.Validate();  // before the noise block checks its own (derived) parameters
  return BandLimitedNoiseParams{p.noise_sigma_fraction * p.rating_mw, p.noise_bandwidth_hz};
}
}  // namespace

PocMeter::PocMeter(const PocMeterParams& params)
    : params_(params), noise_(NoiseParams(params)) {}

PocMeterState PocMeter::InitialState(std::uint64_t seed) const {
  return PocMeterState{noise_.InitialState(seed)};
}

double PocMeter::Step(PocMeterState& state, double p_true_mw, double dt_s) const {
  return p_true_mw + noise_.Step(state.noise, dt_s);
}

double PocMeter::Step(PocMeterState& state, std::span<const double> asset_p_mw,
                      double dt_s) const {
  double sum = 0.0;
  for (const double p : asset_p_mw) sum += p;
  return Step(state, sum, dt_s);
}

}  // namespace hpp
