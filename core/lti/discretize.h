#pragma once
// Continuous → discrete SISO state space at sample time T = dt_s.
//
// Continuous: dx/dt = A x + B u, y = C x + D u.  Discrete: x[k+1] = Ad x[k] + Bd u[k],
// y[k] = Cd x[k] + Dd u[k].
//
// kZoh (zero-order hold, exact for piecewise-constant inputs):
//   exp([[A B];[0 0]]·T) = [[Ad Bd];[0 I]],  Cd = C, Dd = D.
//   The matrix exponential is Eigen's scaling-and-squaring Padé (unsupported/MatrixFunctions).
//   Step responses match the continuous ones exactly at the sample instants.
// kTustin (bilinear, trapezoidal rule): s = k·(z − 1)/(z + 1) with k = 2/T, or with prewarp
//   at ω_p: k = ω_p / tan(ω_p·T/2), so that H(e^{jω_p T}) = G(jω_p) exactly. With
//   P = (kI − A)^-1:  Ad = P (kI + A),  Bd = 2k·P² B,  Cd = C,  Dd = D + C P B.
//   This is exact substitution: Cd (zI − Ad)^-1 Bd + Dd = G(k (z−1)/(z+1)). DC gain is kept
//   (z = 1 ↔ s = 0), stable ↔ stable. Prewarp needs 0 < ω_p < π/T.
// Both methods keep the order and the DC gain.
// Numerics: both methods work on the balanced realisation (balance.h: x = D x̃ with D diagonal,
//   powers of 2) and map Ad, Bd back exactly, so Discretize(StateSpace) returns the caller's
//   coordinates; Discretize(TransferFunction) realises g as Balance(ToStateSpace(g)) and returns
//   those coordinates. Tustin is refused when k·I − A is singular to working precision
//   (σ_min <= n·ε·σ_max, singular values after balancing), i.e. when A has an eigenvalue at s = k.

#include <complex>
#include <string>

#include <Eigen/Dense>

#include "core/lti/transfer_function.h"

namespace hpp {

enum class DiscretizationMethod { kZoh, kTustin };

// "zoh" / "tustin".
const char* ToString(DiscretizationMethod m);
// Accepts "zoh" and "tustin" (lower case); throws std::invalid_argument naming the text.
DiscretizationMethod ParseDiscretizationMethod(const std::string& text);

// Discrete SISO state space; same shapes as StateSpace, plus its sample time.
struct DiscreteStateSpace {
  Eigen::MatrixXd ad;
  Eigen::MatrixXd bd;
  Eigen::MatrixXd cd;
  Eigen::MatrixXd dd;
  double dt_s = 0.0;
  int order() const { return static_cast<int>(ad.rows()); }
  // Cd (zI − Ad)^-1 Bd + Dd.
  std::complex<double> Eval(std::complex<double> z) const;
  // H(e^{jωT}).
  std::complex<double> FreqResponse(double omega_rad_s) const;
};

// prewarp_rad_s = 0 means no prewarp (k = 2/T); ignored by kZoh. Throws std::invalid_argument
// for dt_s <= 0, a bad prewarp frequency, a malformed or non-finite StateSpace, or (Tustin) an
// eigenvalue of A at s = k ("Tustin undefined, A has an eigenvalue at k = ...").
DiscreteStateSpace Discretize(const StateSpace& ss, double dt_s, DiscretizationMethod method,
                              double prewarp_rad_s = 0.0);
DiscreteStateSpace Discretize(const TransferFunction& g, double dt_s, DiscretizationMethod method,
                              double prewarp_rad_s = 0.0);

}  // namespace hpp
