#pragma once
// FROB filter Q_n(s) of the paper's Algorithm 1 (SPEC §6):
//   Q_n(s) = (1 + Σ_{m=1}^{n-1} f_m s^m) / (1 + Σ_{m=1}^{n} f_m s^m),   f_m = b_m / ω_c^m,
// where B_n(x) = Σ_{m=0}^{n} b_m x^m is the normalised Butterworth polynomial of order n in
// x = s/ω_c (n = 3: 1 + 2x + 2x² + x³). Then
//   1 − Q_n(s) = f_n s^n / B_n(s/ω_c)
// is the n-th order Butterworth high-pass: |1 − Q_n(jω)|² = (ω/ω_c)^{2n} / (1 + (ω/ω_c)^{2n}),
// so Q_n(0) = 1, |1 − Q_n(jω_c)| = 1/√2, the estimation error falls like (ω/ω_c)^n below ω_c,
// and for n >= 2 |Q_n(jω)| ≈ b_{n-1} ω_c / ω far above ω_c (first-order roll-off, relative
// degree 1). Butterworth coefficients: b_0 = 1, b_m = b_{m-1} cos((m−1)γ)/sin(mγ), γ = π/(2n).
// Q is continuous; frob.h discretises it at the controller period (which needs ω_c < π/T_s).

#include <vector>

#include "core/lti/transfer_function.h"

namespace hpp {

inline constexpr int kFrobMinOrder = 1;
inline constexpr int kFrobMaxOrder = 5;

// b_0..b_n of the normalised Butterworth polynomial; order in 1..5 else std::invalid_argument
// naming `order`.
std::vector<double> ButterworthCoefficients(int order);
// Q_n(s) above. Throws std::invalid_argument naming `order` (outside 1..5) or `omega_c_rad_s`
// (not > 0 / not finite).
TransferFunction MakeFrobFilter(int order, double omega_c_rad_s);
// Throws std::invalid_argument unless 0 < omega_c_rad_s < π/period_s; the message prints both.
void CheckFrobCutoff(double omega_c_rad_s, double period_s);

}  // namespace hpp
