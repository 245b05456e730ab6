#include "core/lti/polynomial.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace hpp {

Polynomial::Polynomial(std::vector<double> coeffs_ascending) : coeffs_(std::move(coeffs_ascending)) {
  for (std::size_t i = 0; i < coeffs_.size(); ++i) {
    if (!std::isfinite(coeffs_[i])) {
      throw std::invalid_argument("Polynomial: coefficient " + std::to_string(i) +
                                  " must be finite, got " + std::to_string(coeffs_[i]));
    }
  }
  DropLeadingZeros(0.0);
}

Polynomial::Polynomial(std::initializer_list<double> coeffs_ascending)
    : Polynomial(std::vector<double>(coeffs_ascending)) {}

Polynomial Polynomial::Monomial(int power, double c) {
  if (power < 0) {
    throw std::invalid_argument("Polynomial::Monomial: power must be >= 0, got " + std::to_string(power));
  }
  std::vector<double> v(static_cast<std::size_t>(power) + 1, 0.0);
  v.back() = c;
  return Polynomial(std::move(v));
}

void Polynomial::DropLeadingZeros(double tol) {
  while (!coeffs_.empty() && std::abs(coeffs_.back()) <= tol) coeffs_.pop_back();
}

double Polynomial::Eval(double x) const {
  double acc = 0.0;
  for (auto it = coeffs_.rbegin(); it != coeffs_.rend(); ++it) acc = acc * x + *it;
  return acc;
}

std::complex<double> Polynomial::Eval(std::complex<double> x) const {
  std::complex<double> acc = 0.0;
  for (auto it = coeffs_.rbegin(); it != coeffs_.rend(); ++it) acc = acc * x + *it;
  return acc;
}

Polynomial Polynomial::Trimmed(double tol) const {
  Polynomial p = *this;
  p.DropLeadingZeros(tol);
  return p;
}

std::vector<std::complex<double>> Polynomial::Roots() const {
  if (IsZero()) throw std::invalid_argument("Polynomial::Roots: the zero polynomial has no finite root set");
  const int n = degree();
  std::vector<std::complex<double>> roots;
  if (n <= 0) return roots;
  // Companion matrix of the monic polynomial x^n + a_{n-1} x^{n-1} + ... + a_0: ones on the
  // sub-diagonal, −a_i in the last column. Its characteristic polynomial is p / leading.
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) companion(i, n - 1) = -coeffs_[static_cast<std::size_t>(i)] / leading();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) throw std::runtime_error("Polynomial::Roots: eigenvalue solver failed");
  roots.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) roots.push_back(solver.eigenvalues()(i));
  return roots;
}

Polynomial& Polynomial::operator+=(const Polynomial& o) {
  if (o.coeffs_.size() > coeffs_.size()) coeffs_.resize(o.coeffs_.size(), 0.0);
  for (std::size_t i = 0; i < o.coeffs_.size(); ++i) coeffs_[i] += o.coeffs_[i];
  DropLeadingZeros(0.0);
  return *this;
}

Polynomial& Polynomial::operator-=(const Polynomial& o) {
  if (o.coeffs_.size() > coeffs_.size()) coeffs_.resize(o.coeffs_.size(), 0.0);
  for (std::size_t i = 0; i < o.coeffs_.size(); ++i) coeffs_[i] -= o.coeffs_[i];
  DropLeadingZeros(0.0);
  return *this;
}

Polynomial& Polynomial::operator*=(double k) {
  for (double& c : coeffs_) c *= k;
  DropLeadingZeros(0.0);
  return *this;
}

Polynomial operator*(const Polynomial& a, const Polynomial& b) {
  if (a.IsZero() || b.IsZero()) return Polynomial();
  std::vector<double> out(a.coeffs_.size() + b.coeffs_.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.coeffs_.size(); ++i) {
    for (std::size_t j = 0; j < b.coeffs_.size(); ++j) out[i + j] += a.coeffs_[i] * b.coeffs_[j];
  }
  return Polynomial(std::move(out));
}

}  // namespace hpp
