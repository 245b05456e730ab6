#include "core/physics/frequency_meter.h"

#include "core/physics/check.h"

namespace hpp {

void FrequencyMeterParams::Validate() const {
  physics_check::Positive("FrequencyMeter", "pll_time_constant_s", pll_time_constant_s);
  physics_check::NonNegative("FrequencyMeter", "noise_sigma_hz", noise_sigma_hz);
  physics_check::Positive("FrequencyMeter", "noise_bandwidth_hz", noise_bandwidth_hz);
}

namespace {
const FrequencyMeterParams& Checked(const FrequencyMeterParams& p) {
  p.Validate();
  return p;
}
}  // namespace

FrequencyMeter::FrequencyMeter(const FrequencyMeterParams& params)
    : params_(Checked(params)),
      pll_(FirstOrderLagParams{.time_constant_s = params.pll_time_constant_s}),
      noise_(BandLimitedNoiseParams{params.noise_sigma_hz, params.noise_bandwidth_hz}) {}

FrequencyMeterState FrequencyMeter::InitialState(double f0_hz, std::uint64_t seed) const {
  physics_check::Finite("FrequencyMeter", "f0_hz", f0_hz);
  return FrequencyMeterState{FirstOrderLagState{f0_hz}, noise_.InitialState(seed)};
}

double FrequencyMeter::Step(FrequencyMeterState& state, double f_true_hz, double dt_s) const {
  const double f_pll = pll_.Step(state.pll, f_true_hz, dt_s);
  return f_pll + noise_.Step(state.noise, dt_s);
}

}  // namespace hpp
