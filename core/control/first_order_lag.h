#pragma once
// First-order lag (low-pass) block.
//
//   Continuous:  T·dy/dt = u − y,            G(s) = 1 / (1 + T·s)
//   Discrete:    y[k+1] = y[k] + (1 − e^{−dt/T})·(u[k] − y[k])
//
// The discrete form is the exact solution for an input held constant over the step
// (zero-order-hold equivalent), so it is unconditionally stable and exact at the sample
// instants for any dt, including dt ≫ T (then y simply jumps to u). After the update the
// output is clamped to [y_min, y_max] (optional; ±inf by default). The clamped value is
// what is stored, so the lag never winds up beyond its limits.
//
// Input u and output y are in any unit (the same one); time constant and dt in seconds.
// A dt ≤ 0 leaves the state unchanged (apart from the clamp).

#include <limits>

namespace hpp {

struct FirstOrderLagParams {
  double time_constant_s = 0.1;                                // T > 0
  double y_min = -std::numeric_limits<double>::infinity();     // output lower limit
  double y_max = std::numeric_limits<double>::infinity();      // output upper limit, ≥ y_min
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct FirstOrderLagState {
  double y = 0.0;  // current output
};

class FirstOrderLag {
 public:
  explicit FirstOrderLag(const FirstOrderLagParams& params);

  // Advances the state by dt_s with the input u held constant, returns the new output.
  double Step(FirstOrderLagState& state, double u, double dt_s) const;

  // Gain 1 − e^{−dt/T} applied to (u − y) for a step of dt_s (0 for dt_s ≤ 0).
  double Alpha(double dt_s) const;

  const FirstOrderLagParams& params() const { return params_; }

 private:
  FirstOrderLagParams params_;
  // The gain of the last dt asked for: the device physics steps every lag at one fixed
  // sub-step, and expm1 was about 1 % of an asset process's CPU. Same value as computed anew.
  // (A lag object is used by one thread only.)
  mutable double cached_dt_s_ = 0.0;
  mutable double cached_alpha_ = 0.0;
};

}  // namespace hpp
