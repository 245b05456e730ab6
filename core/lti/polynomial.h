#pragma once
// Real-coefficient polynomial p(x) = c_0 + c_1 x + ... + c_n x^n, stored in ascending powers.
//
// Used as numerator and denominator of continuous transfer functions (x = s). The constructor
// drops exactly-zero leading coefficients, so degree() is the true degree; Trimmed(tol) also
// drops leading coefficients with |c| <= tol (cancellation noise after + or −). The zero
// polynomial has no coefficients and degree −1.
//
// Evaluation uses Horner's rule (real or complex point). Roots are the eigenvalues of the
// companion matrix of the monic polynomial (Eigen::EigenSolver), accurate to roughly
// machine-epsilon times the conditioning of the roots (clustered roots lose digits).

#include <complex>
#include <cstddef>
#include <initializer_list>
#include <vector>

namespace hpp {

class Polynomial {
 public:
  // The zero polynomial.
  Polynomial() = default;
  // Coefficients in ascending powers: {c0, c1, c2} is c0 + c1 x + c2 x^2. Throws
  // std::invalid_argument for NaN/Inf coefficients.
  explicit Polynomial(std::vector<double> coeffs_ascending);
  Polynomial(std::initializer_list<double> coeffs_ascending);

  static Polynomial Constant(double c) { return Polynomial({c}); }
  // The monomial x^power (power >= 0).
  static Polynomial Monomial(int power, double c = 1.0);

  const std::vector<double>& coeffs() const { return coeffs_; }
  // Degree; −1 for the zero polynomial.
  int degree() const { return static_cast<int>(coeffs_.size()) - 1; }
  bool IsZero() const { return coeffs_.empty(); }
  // Coefficient of x^i (0 beyond the degree).
  double coeff(std::size_t i) const { return i < coeffs_.size() ? coeffs_[i] : 0.0; }
  double leading() const { return coeffs_.empty() ? 0.0 : coeffs_.back(); }

  double Eval(double x) const;
  std::complex<double> Eval(std::complex<double> x) const;

  // Copy with leading coefficients of magnitude <= tol removed.
  Polynomial Trimmed(double tol) const;
  // All n roots (complex, with multiplicity). Empty for degree <= 0. Throws
  // std::invalid_argument for the zero polynomial (every x is a root).
  std::vector<std::complex<double>> Roots() const;

  Polynomial& operator+=(const Polynomial& o);
  Polynomial& operator-=(const Polynomial& o);
  Polynomial& operator*=(double k);

  friend Polynomial operator+(Polynomial a, const Polynomial& b) { return a += b; }
  friend Polynomial operator-(Polynomial a, const Polynomial& b) { return a -= b; }
  friend Polynomial operator*(const Polynomial& a, const Polynomial& b);
  friend Polynomial operator*(Polynomial a, double k) { return a *= k; }
  friend Polynomial operator*(double k, Polynomial a) { return a *= k; }
  friend Polynomial operator-(Polynomial a) { return a *= -1.0; }
  friend bool operator==(const Polynomial& a, const Polynomial& b) { return a.coeffs_ == b.coeffs_; }

 private:
  void DropLeadingZeros(double tol);
  std::vector<double> coeffs_;
};

}  // namespace hpp
