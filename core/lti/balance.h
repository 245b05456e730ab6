#pragma once
// Balancing of a SISO state-space realisation by a diagonal similarity with powers of 2.
//
// With x = D x̃, D = diag(d), the realisation (A, B, C, D0) becomes
//   Ã = D^-1 A D,   B̃ = D^-1 B,   C̃ = C D,   D̃0 = D0,
// the same transfer function. BalancingScale chooses d so that every row and the matching column
// of the system matrix S = [[A, B], [C, 0]] have 2-norms within a factor of about 2 of each other
// (Parlett-Reinsch iteration as in LAPACK's dgebal, scaling part only, on S as MATLAB's ssbal
// does; the index of the [C 0] row is scaled as well and d is then divided by its factor, so it
// stays a pure state scaling). Every d_i is a power of 2, so applying or undoing the scaling is
// exact in floating point (no rounding, barring overflow/underflow) and the eigenvalues are
// unchanged.
//
// Why (issue #13 leftover): ToStateSpace gives the controllable canonical (companion) form, whose
// last row holds the monic denominator coefficients a_i = den_i/den_n beside the ones of the
// superdiagonal. For Q_5·G_n,WT (ω_c = 20 rad/s) they reach 3.2e10, and k·I − A (k = 2/T = 20)
// has a 2-norm condition number of 1.2e16 although every eigenvalue of A lies in the left half
// plane, at least 20 away from k: the ill-conditioning is pure scaling. After balancing the same matrix has a condition number of about 20. A diagonal
// scaling is the remedy that needs no new information: frequency scaling s = ω0·s' is the
// one-parameter special case d_i = ω0^i of it, and a better-conditioned realisation built from
// the poles (modal or cascade form) would need the roots of the product polynomial, itself an
// ill-conditioned computation, and would change ToStateSpace's documented form that other code
// relies on.

#include <Eigen/Dense>

#include "core/lti/transfer_function.h"

namespace hpp {

// d (order() entries, powers of 2) for the realisation above. Throws std::invalid_argument for
// a malformed StateSpace or a non-finite entry.
Eigen::VectorXd BalancingScale(const StateSpace& ss);
// The realisation in the coordinates x = diag(d)·x̃ (d.size() == ss.order(), else
// std::invalid_argument).
StateSpace ScaleStates(const StateSpace& ss, const Eigen::VectorXd& d);
// ScaleStates(ss, BalancingScale(ss)).
StateSpace Balance(const StateSpace& ss);

}  // namespace hpp
