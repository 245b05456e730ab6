#pragma once
// Continuous-time SISO transfer function G(s) = N(s) / D(s) with real polynomials in s.
//
// Only proper systems are represented: deg N <= deg D (the constructor throws otherwise), so
// every G here has a state-space realisation
//   dx/dt = A x + B u,   y = C x + D u,   G(s) = C (sI − A)^-1 B + D.
// ToStateSpace builds the controllable canonical form: with D(s) made monic,
//   D(s) = s^n + a_{n-1} s^{n-1} + ... + a_0,  N(s) = d·D(s) + (c_{n-1} s^{n-1} + ... + c_0),
//   A = [0 1 0 ..; 0 0 1 ..; ..; −a_0 −a_1 .. −a_{n-1}],  B = e_n,  C = [c_0 .. c_{n-1}],  D = d.
// Algebra: series G1·G2, parallel G1 + G2, Feedback(G, H) = G / (1 + G H) (negative
// feedback). No pole/zero cancellation is attempted (the order is the sum of the orders).
// Bode helpers: LogSpace grid and magnitude (dB) / unwrapped phase (deg) arrays.
// Inputs/outputs are whatever units the caller's signals have; frequencies are rad/s.

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "core/lti/polynomial.h"

namespace hpp {

// Continuous SISO state space; b is n×1, c is 1×n, d is 1×1 (n may be 0: a static gain).
struct StateSpace {
  Eigen::MatrixXd a;
  Eigen::MatrixXd b;
  Eigen::MatrixXd c;
  Eigen::MatrixXd d;
  int order() const { return static_cast<int>(a.rows()); }
  // Throws std::invalid_argument if the shapes do not describe a SISO system.
  void Validate() const;
  // C (sI − A)^-1 B + D.
  std::complex<double> Eval(std::complex<double> s) const;
};

class TransferFunction {
 public:
  // Throws std::invalid_argument if den is zero or deg num > deg den.
  TransferFunction(Polynomial num, Polynomial den);
  // A static gain k.
  static TransferFunction Gain(double k) { return TransferFunction(Polynomial::Constant(k), Polynomial::Constant(1.0)); }
  // k / (time_constant_s·s + 1); throws unless time_constant_s > 0.
  static TransferFunction FirstOrderLag(double time_constant_s, double k = 1.0);

  const Polynomial& num() const { return num_; }
  const Polynomial& den() const { return den_; }
  int order() const { return den_.degree(); }

  std::complex<double> Eval(std::complex<double> s) const { return num_.Eval(s) / den_.Eval(s); }
  // G(jω).
  std::complex<double> FreqResponse(double omega_rad_s) const { return Eval({0.0, omega_rad_s}); }
  // G(0). Throws std::domain_error if D(0) = 0 (pole at the origin: infinite DC gain).
  double DcGain() const;
  std::vector<std::complex<double>> Poles() const { return den_.Roots(); }
  // Roots of N (empty for a nonzero constant numerator). Throws for G = 0.
  std::vector<std::complex<double>> Zeros() const { return num_.Roots(); }

  friend TransferFunction operator*(const TransferFunction& a, const TransferFunction& b);
  friend TransferFunction operator+(const TransferFunction& a, const TransferFunction& b);
  friend TransferFunction operator-(const TransferFunction& a, const TransferFunction& b);
  friend TransferFunction operator*(double k, const TransferFunction& g);

 private:
  Polynomial num_;
  Polynomial den_;
};

// Closed loop with negative feedback: G / (1 + G·H). Throws if the result is improper or
// degenerate (1 + G H ≡ 0 at infinity, e.g. G = −1, H = 1).
TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h);
// Unity negative feedback: G / (1 + G).
TransferFunction Feedback(const TransferFunction& g);

// Controllable canonical realisation (see the header comment).
StateSpace ToStateSpace(const TransferFunction& g);

// n points log-spaced from w_min to w_max inclusive (0 < w_min < w_max, n >= 2).
std::vector<double> LogSpace(double w_min, double w_max, int n);

struct BodeData {
  std::vector<double> omega_rad_s;
  std::vector<double> mag_db;
  std::vector<double> phase_deg;  // unwrapped: consecutive points never jump by more than 180°
};
// Bode data of arbitrary complex frequency-response samples h[i] at omega[i].
BodeData MakeBode(const std::vector<double>& omega_rad_s, const std::vector<std::complex<double>>& h);
BodeData ComputeBode(const TransferFunction& g, const std::vector<double>& omega_rad_s);
// In-place unwrap of a phase sequence in degrees (adds multiples of 360° to remove jumps > 180°).
void UnwrapPhaseDeg(std::vector<double>& phase_deg);

}  // namespace hpp
