#include "core/lti/frob_filter.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hpp {

std::vector<double> ButterworthCoefficients(int order) {
  if (order < kFrobMinOrder || order > kFrobMaxOrder) {
    throw std::invalid_argument("FrobFilter: order must be in [1, 5], got " + std::to_string(order));
  }
  const double gamma = std::numbers::pi / (2.0 * order);
  std::vector<double> b(static_cast<std::size_t>(order) + 1);
  b[0] = 1.0;
  for (int m = 1; m <= order; ++m) {
    b[static_cast<std::size_t>(m)] = b[static_cast<std::size_t>(m - 1)] * std::cos((m - 1) * gamma) / std::sin(m * gamma);
  }
  b.back() = 1.0;  // exact by symmetry; removes rounding of the recurrence
  return b;
}

TransferFunction MakeFrobFilter(int order, double omega_c_rad_s) {
  const std::vector<double> b = ButterworthCoefficients(order);
  if (!(omega_c_rad_s > 0.0) || !std::isfinite(omega_c_rad_s)) {
    throw std::invalid_argument("FrobFilter: omega_c_rad_s must be > 0, got " + std::to_string(omega_c_rad_s));
  }
  std::vector<double> den(b.size());
  double scale = 1.0;
  for (std::size_t m = 0; m < b.size(); ++m) {
    den[m] = b[m] * scale;
    scale /= omega_c_rad_s;
  }
  std::vector<double> num(den.begin(), den.end() - 1);
  return TransferFunction(Polynomial(std::move(num)), Polynomial(std::move(den)));
}

void CheckFrobCutoff(double omega_c_rad_s, double period_s) {
  if (!(period_s > 0.0)) throw std::invalid_argument("FrobFilter: period_s must be > 0, got " + std::to_string(period_s));
  const double limit = std::numbers::pi / period_s;
  if (!(omega_c_rad_s > 0.0 && omega_c_rad_s < limit)) {
    throw std::invalid_argument("FrobFilter: omega_c_rad_s must be in (0, pi/period_s) = (0, " + std::to_string(limit) +
                                ") for period_s = " + std::to_string(period_s) + ", got " +
                                std::to_string(omega_c_rad_s));
  }
}

}  // namespace hpp
