#include "core/lti/discretize.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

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
  if (method == DiscretizationMethod::kZoh) {
    Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + 1, n + 1);
    aug.topLeftCorner(n, n) = ss.a * dt_s;
    aug.topRightCorner(n, 1) = ss.b * dt_s;
    const Eigen::MatrixXd e = aug.exp();
    out.ad = e.topLeftCorner(n, n);
    out.bd = e.topRightCorner(n, 1);
    return out;
  }
  double k = 2.0 / dt_s;
  if (prewarp_rad_s != 0.0) {
    const double nyquist_rad_s = std::numbers::pi / dt_s;
    if (!(prewarp_rad_s > 0.0 && prewarp_rad_s < nyquist_rad_s)) {
      throw std::invalid_argument("Discretize: prewarp_rad_s must be in (0, pi/dt_s = " + std::to_string(nyquist_rad_s) +
                                  "), got " + std::to_string(prewarp_rad_s));
    }
    k = prewarp_rad_s / std::tan(prewarp_rad_s * dt_s / 2.0);
  }
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(k * eye - ss.a);
  if (!lu.isInvertible()) {
    throw std::invalid_argument("Discretize: Tustin undefined, A has an eigenvalue at k = " + std::to_string(k));
  }
  const Eigen::MatrixXd pb = lu.solve(ss.b);
  out.ad = lu.solve(k * eye + ss.a);
  out.bd = 2.0 * k * lu.solve(pb);
  out.dd = ss.d + ss.c * pb;
  return out;
}

DiscreteStateSpace Discretize(const TransferFunction& g, double dt_s, DiscretizationMethod method,
                              double prewarp_rad_s) {
  return Discretize(ToStateSpace(g), dt_s, method, prewarp_rad_s);
}

}  // namespace hpp
