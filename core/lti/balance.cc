#include "core/lti/balance.h"

#include <stdexcept>
#include <string>

namespace hpp {

Eigen::VectorXd BalancingScale(const StateSpace& ss) {
  ss.Validate();
  if (!ss.a.allFinite() || !ss.b.allFinite() || !ss.c.allFinite() || !ss.d.allFinite()) {
    throw std::invalid_argument("BalancingScale: the state-space matrices must be finite");
  }
  const Eigen::Index n = ss.order();
  if (n == 0) return Eigen::VectorXd(0);
  // S = [[A, B], [C, 0]]; index n is the input/output row and column.
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n + 1, n + 1);
  s.topLeftCorner(n, n) = ss.a;
  s.topRightCorner(n, 1) = ss.b;
  s.bottomLeftCorner(1, n) = ss.c;
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n + 1);
  constexpr double kRadix = 2.0;
  // dgebal's acceptance factor: a scaling is kept only if it cuts the row + column norm by 5 %.
  constexpr double kGain = 0.95;
  bool changed = true;
  // Converges in a few sweeps in practice; the cap only guards against cycling.
  for (int sweep = 0; changed && sweep < 100; ++sweep) {
    changed = false;
    for (Eigen::Index i = 0; i <= n; ++i) {
      double c = s.col(i).norm();
      double r = s.row(i).norm();
      if (c == 0.0 || r == 0.0) continue;  // nothing to balance against
      const double before = c + r;
      // Scaling index i by f multiplies column i by f and divides row i by f (the diagonal
      // entry is unchanged, so the norms move by f apart from it, which the loops ignore as
      // dgebal does). Finite c, r > 0: both loops end.
      double f = 1.0;
      while (c < r / kRadix) {
        c *= kRadix;
        r /= kRadix;
        f *= kRadix;
      }
      while (c / kRadix >= r) {
        c /= kRadix;
        r *= kRadix;
        f /= kRadix;
      }
      if (c + r >= kGain * before) continue;
      changed = true;
      d(i) *= f;
      s.row(i) /= f;
      s.col(i) *= f;
    }
  }
  // A common factor of all d_i is no change of S; divide it out so the input/output index keeps
  // factor 1 and d is a state scaling only (still powers of 2).
  return d.head(n) / d(n);
}

StateSpace ScaleStates(const StateSpace& ss, const Eigen::VectorXd& d) {
  ss.Validate();
  if (d.size() != ss.order()) {
    throw std::invalid_argument("ScaleStates: " + std::to_string(d.size()) + " scale factors for order " +
                                std::to_string(ss.order()));
  }
  StateSpace out = ss;
  if (ss.order() == 0) return out;
  const Eigen::VectorXd inv = d.cwiseInverse();
  out.a = inv.asDiagonal() * ss.a * d.asDiagonal();
  out.b = inv.asDiagonal() * ss.b;
  out.c = ss.c * d.asDiagonal();
  return out;
}

StateSpace Balance(const StateSpace& ss) { return ScaleStates(ss, BalancingScale(ss)); }

}  // namespace hpp
