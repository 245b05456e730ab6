#include "core/lti/transfer_function.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hpp {

void StateSpace::Validate() const {
  const auto n = a.rows();
  if (a.cols() != n || b.rows() != n || b.cols() != 1 || c.rows() != 1 || c.cols() != n ||
      d.rows() != 1 || d.cols() != 1) {
    throw std::invalid_argument("StateSpace: shapes must be A n×n, B n×1, C 1×n, D 1×1, got A " +
                                std::to_string(a.rows()) + "×" + std::to_string(a.cols()) + ", B " +
                                std::to_string(b.rows()) + "×" + std::to_string(b.cols()) + ", C " +
                                std::to_string(c.rows()) + "×" + std::to_string(c.cols()) + ", D " +
                                std::to_string(d.rows()) + "×" + std::to_string(d.cols()));
  }
}

std::complex<double> StateSpace::Eval(std::complex<double> s) const {
  Validate();
  std::complex<double> y = d(0, 0);
  if (order() == 0) return y;
  const Eigen::MatrixXcd m = s * Eigen::MatrixXcd::Identity(order(), order()) - a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(b.cast<std::complex<double>>());
  return y + (c.cast<std::complex<double>>() * x)(0, 0);
}

TransferFunction::TransferFunction(Polynomial num, Polynomial den) : num_(std::move(num)), den_(std::move(den)) {
  if (den_.IsZero()) throw std::invalid_argument("TransferFunction: den must not be the zero polynomial");
  if (num_.degree() > den_.degree()) {
    throw std::invalid_argument("TransferFunction: must be proper, deg num <= deg den, got deg num " +
                                std::to_string(num_.degree()) + " > deg den " + std::to_string(den_.degree()));
  }
}

TransferFunction TransferFunction::FirstOrderLag(double time_constant_s, double k) {
  if (!(time_constant_s > 0.0)) {
    throw std::invalid_argument("TransferFunction::FirstOrderLag: time_constant_s must be > 0, got " +
                                std::to_string(time_constant_s));
  }
  return TransferFunction(Polynomial::Constant(k), Polynomial({1.0, time_constant_s}));
}

double TransferFunction::DcGain() const {
  const double d0 = den_.coeff(0);
  if (d0 == 0.0) throw std::domain_error("TransferFunction::DcGain: pole at s = 0, DC gain is infinite");
  return num_.coeff(0) / d0;
}

TransferFunction operator*(const TransferFunction& a, const TransferFunction& b) {
  return TransferFunction(a.num_ * b.num_, a.den_ * b.den_);
}

TransferFunction operator+(const TransferFunction& a, const TransferFunction& b) {
  return TransferFunction(a.num_ * b.den_ + b.num_ * a.den_, a.den_ * b.den_);
}

TransferFunction operator-(const TransferFunction& a, const TransferFunction& b) {
  return TransferFunction(a.num_ * b.den_ - b.num_ * a.den_, a.den_ * b.den_);
}

TransferFunction operator*(double k, const TransferFunction& g) { return TransferFunction(k * g.num_, g.den_); }

TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h) {
  // G/(1+GH) = Ng Dh / (Dg Dh + Ng Nh).
  Polynomial num = g.num() * h.den();
  Polynomial den = g.den() * h.den() + g.num() * h.num();
  if (den.IsZero() || num.degree() > den.degree()) {
    throw std::invalid_argument("Feedback: 1 + G·H vanishes at high frequency, the closed loop is improper");
  }
  return TransferFunction(std::move(num), std::move(den));
}

TransferFunction Feedback(const TransferFunction& g) { return Feedback(g, TransferFunction::Gain(1.0)); }

StateSpace ToStateSpace(const TransferFunction& g) {
  const int n = g.order();
  const double lead = g.den().leading();
  StateSpace ss;
  ss.a = Eigen::MatrixXd::Zero(n, n);
  ss.b = Eigen::MatrixXd::Zero(n, 1);
  ss.c = Eigen::MatrixXd::Zero(1, n);
  ss.d = Eigen::MatrixXd::Zero(1, 1);
  // Direct feedthrough: coefficient of s^n of N divided by that of D.
  const double dd = g.num().coeff(static_cast<std::size_t>(n)) / lead;
  ss.d(0, 0) = dd;
  if (n == 0) return ss;
  for (int i = 0; i + 1 < n; ++i) ss.a(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double ai = g.den().coeff(ui) / lead;
    ss.a(n - 1, i) = -ai;
    // Strictly proper remainder N/lead − d·D_monic.
    ss.c(0, i) = g.num().coeff(ui) / lead - dd * ai;
  }
  ss.b(n - 1, 0) = 1.0;
  return ss;
}

std::vector<double> LogSpace(double w_min, double w_max, int n) {
  if (!(w_min > 0.0)) throw std::invalid_argument("LogSpace: w_min must be > 0, got " + std::to_string(w_min));
  if (!(w_max > w_min)) {
    throw std::invalid_argument("LogSpace: w_max must be > w_min, got " + std::to_string(w_max) + " <= " +
                                std::to_string(w_min));
  }
  if (n < 2) throw std::invalid_argument("LogSpace: n must be >= 2, got " + std::to_string(n));
  std::vector<double> w(static_cast<std::size_t>(n));
  const double l0 = std::log10(w_min);
  const double step = (std::log10(w_max) - l0) / (n - 1);
  for (int i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = std::pow(10.0, l0 + step * i);
  w.front() = w_min;
  w.back() = w_max;
  return w;
}

void UnwrapPhaseDeg(std::vector<double>& phase_deg) {
  for (std::size_t i = 1; i < phase_deg.size(); ++i) {
    double diff = phase_deg[i] - phase_deg[i - 1];
    const double turns = std::round(diff / 360.0);
    phase_deg[i] -= 360.0 * turns;
  }
}

BodeData MakeBode(const std::vector<double>& omega_rad_s, const std::vector<std::complex<double>>& h) {
  if (omega_rad_s.size() != h.size()) {
    throw std::invalid_argument("MakeBode: omega_rad_s and h sizes differ: " + std::to_string(omega_rad_s.size()) +
                                " vs " + std::to_string(h.size()));
  }
  BodeData out;
  out.omega_rad_s = omega_rad_s;
  out.mag_db.reserve(h.size());
  out.phase_deg.reserve(h.size());
  for (const auto& v : h) {
    out.mag_db.push_back(20.0 * std::log10(std::abs(v)));
    out.phase_deg.push_back(std::arg(v) * 180.0 / std::numbers::pi);
  }
  UnwrapPhaseDeg(out.phase_deg);
  return out;
}

BodeData ComputeBode(const TransferFunction& g, const std::vector<double>& omega_rad_s) {
  std::vector<std::complex<double>> h;
  h.reserve(omega_rad_s.size());
  for (double w : omega_rad_s) h.push_back(g.FreqResponse(w));
  return MakeBode(omega_rad_s, h);
}

}  // namespace hpp
