#include "core/lti/discretize.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/lti/balance.h"

namespace hpp {

const char* ToString(DiscretizationMethod m) {
  switch (m) {
    case DiscretizationMethod::kZoh:
      return "zoh";
    case DiscretizationMethod::kTustin:
      return "tustin";
  }
  return "unknown";
}

DiscretizationMethod ParseDiscretizationMethod(const std::string& text) {
  if (text == "zoh") return DiscretizationMethod::kZoh;
  if (text == "tustin") return DiscretizationMethod::kTustin;
  throw std::invalid_argument("discretization method must be \"zoh\" or \"tustin\", got \"" + text + "\"");
}

std::complex<double> DiscreteStateSpace::Eval(std::complex<double> z) const {
  std::complex<double> y = dd(0, 0);
  const int n = order();
  if (n == 0) return y;
  const Eigen::MatrixXcd m = z * Eigen::MatrixXcd::Identity(n, n) - ad.cast<std::complex<double>>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(bd.cast<std::complex<double>>());
  return y + (cd.cast<std::complex<double>>() * x)(0, 0);
}

std::complex<double> DiscreteStateSpace::FreqResponse(double omega_rad_s) const {
  return Eval(std::polar(1.0, omega_rad_s * dt_s));
}

DiscreteStateSpace Discretize(const StateSpace& ss, double dt_s, DiscretizationMethod method, double prewarp_rad_s) {
  ss.Validate();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("Discretize: dt_s must be > 0, got " + std::to_string(dt_s));
  }
  double k = 2.0 / dt_s;
  if (method == DiscretizationMethod::kTustin && prewarp_rad_s != 0.0) {
    const double nyquist_rad_s = std::numbers::pi / dt_s;
    if (!(prewarp_rad_s > 0.0 && prewarp_rad_s < nyquist_rad_s)) {
      throw std::invalid_argument("Discretize: prewarp_rad_s must be in (0, pi/dt_s = " + std::to_string(nyquist_rad_s) +
                                  "), got " + std::to_string(prewarp_rad_s));
    }
    k = prewarp_rad_s / std::tan(prewarp_rad_s * dt_s / 2.0);
  }
  const int n = ss.order();
  DiscreteStateSpace out;
  out.dt_s = dt_s;
  out.cd = ss.c;
  out.dd = ss.d;
  if (n == 0) {
    out.ad = ss.a;
    out.bd = ss.b;
    return out;
  }
  // Work in balanced coordinates x = D x̃ (balance.h: D = diag(d), powers of 2) and map the
  // result back exactly at the end, so the caller's state coordinates are kept. In balanced
  // coordinates the LU solves of Tustin and the norm that drives the squarings of the ZOH
  // exponential no longer carry the companion form's scaling (1e16 -> ~20 in condition number
  // of k·I − A for Q_5·G_n,WT).
  const Eigen::VectorXd d = BalancingScale(ss);
  const StateSpace bal = ScaleStates(ss, d);
  Eigen::MatrixXd ad;
  Eigen::MatrixXd bd;
  if (method == DiscretizationMethod::kZoh) {
    Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + 1, n + 1);
    aug.topLeftCorner(n, n) = bal.a * dt_s;
    aug.topRightCorner(n, 1) = bal.b * dt_s;
    const Eigen::MatrixXd e = aug.exp();
    ad = e.topLeftCorner(n, n);
    bd = e.topRightCorner(n, 1);
  } else {
    const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd m = k * eye - bal.a;
    // Tustin needs k·I − A invertible, i.e. no eigenvalue of A at s = k. The test is the
    // numerical-rank criterion on the singular values (as MATLAB's rank and numpy's matrix_rank):
    // refused when σ_min <= n·ε·σ_max, i.e. k·I − A is singular to working precision. It is
    // scale-aware, unlike a pivot threshold relative to the largest pivot (what
    // FullPivLU::isInvertible tests), which refused the badly scaled companion forms even where
    // the matrix was far from singular. n <= 12 here, so the SVD costs nothing.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
    const Eigen::VectorXd sv = svd.singularValues();
    const double ratio = sv(n - 1) / sv(0);
    if (!(ratio > n * std::numeric_limits<double>::epsilon())) {
      throw std::invalid_argument(
          fmt::format("Discretize: Tustin undefined, A has an eigenvalue at k = {} (k·I − A is singular to working "
                      "precision: sigma_min/sigma_max = {:.3g} after balancing)",
                      std::to_string(k), ratio));
    }
    // Partial pivoting (LAPACK's gesv): no rank decision of its own, the SVD test made it.
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(m);
    const Eigen::MatrixXd pb = lu.solve(bal.b);
    ad = lu.solve(k * eye + bal.a);
    bd = 2.0 * k * lu.solve(pb);
    out.dd = ss.d + bal.c * pb;
  }
  // Back to x = D x̃: Ad = D Ãd D^-1, Bd = D B̃d, Cd = C̃ D^-1 = C (exact, powers of 2).
  out.ad = d.asDiagonal() * ad * d.cwiseInverse().asDiagonal();
  out.bd = d.asDiagonal() * bd;
  return out;
}

DiscreteStateSpace Discretize(const TransferFunction& g, double dt_s, DiscretizationMethod method,
                              double prewarp_rad_s) {
  // A transfer function has no state coordinates of its own: use the balanced realisation of
  // the companion form, so callers (DiscreteSystem, the analysis' loop matrices) also get a
  // well-scaled Ad. Discretize(StateSpace) then finds it balanced already (d = 1).
  return Discretize(Balance(ToStateSpace(g)), dt_s, method, prewarp_rad_s);
}

}  // namespace hpp
