#include "core/lti/discrete_system.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hpp {

DiscreteSystem::DiscreteSystem(const DiscreteStateSpace& sys) {
  const auto n = sys.ad.rows();
  if (sys.ad.cols() != n || sys.bd.rows() != n || sys.bd.cols() != 1 || sys.cd.rows() != 1 || sys.cd.cols() != n ||
      sys.dd.rows() != 1 || sys.dd.cols() != 1) {
    throw std::invalid_argument("DiscreteSystem: shapes must be Ad n×n, Bd n×1, Cd 1×n, Dd 1×1 (got Ad " +
                                std::to_string(sys.ad.rows()) + "×" + std::to_string(sys.ad.cols()) + ")");
  }
  if (n > kMaxOrder) {
    throw std::invalid_argument("DiscreteSystem: order must be <= " + std::to_string(kMaxOrder) + ", got " +
                                std::to_string(n));
  }
  if (!(sys.dt_s > 0.0)) throw std::invalid_argument("DiscreteSystem: dt_s must be > 0, got " + std::to_string(sys.dt_s));
  if (!sys.ad.allFinite() || !sys.bd.allFinite() || !sys.cd.allFinite() || !sys.dd.allFinite()) {
    throw std::invalid_argument("DiscreteSystem: matrices must be finite");
  }
  order_ = static_cast<int>(n);
  dt_s_ = sys.dt_s;
  for (int i = 0; i < order_; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    for (int j = 0; j < order_; ++j) ad_[ui * kN + static_cast<std::size_t>(j)] = sys.ad(i, j);
    bd_[ui] = sys.bd(i, 0);
    cd_[ui] = sys.cd(0, i);
  }
  dd_ = sys.dd(0, 0);
  if (order_ == 0) {
    has_steady_state_ = true;
    dc_gain_ = dd_;
    return;
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(n, n) - sys.ad);
  if (lu.isInvertible()) {
    has_steady_state_ = true;
    const Eigen::VectorXd xs = lu.solve(sys.bd);
    for (int i = 0; i < order_; ++i) x_ss_per_u_[static_cast<std::size_t>(i)] = xs(i);
    dc_gain_ = (sys.cd * xs)(0, 0) + dd_;
  }
}

double DiscreteSystem::Output(const DiscreteSystemState& state, double u) const {
  double y = dd_ * u;
  for (std::size_t i = 0; i < static_cast<std::size_t>(order_); ++i) y += cd_[i] * state.x[i];
  return y;
}

double DiscreteSystem::Step(DiscreteSystemState& state, double u) const {
  const double y = Output(state, u);
  const auto n = static_cast<std::size_t>(order_);
  std::array<double, kN> next{};
  for (std::size_t i = 0; i < n; ++i) {
    double acc = bd_[i] * u;
    const double* row = &ad_[i * kN];
    for (std::size_t j = 0; j < n; ++j) acc += row[j] * state.x[j];
    next[i] = acc;
  }
  for (std::size_t i = 0; i < n; ++i) state.x[i] = next[i];
  return y;
}

void DiscreteSystem::Reset(DiscreteSystemState& state) const { state.x.fill(0.0); }

void DiscreteSystem::ResetToSteadyState(DiscreteSystemState& state, double u) const {
  if (!has_steady_state_) {
    throw std::domain_error("DiscreteSystem::ResetToSteadyState: pole at z = 1, no steady state for a constant input");
  }
  state.x.fill(0.0);
  for (std::size_t i = 0; i < static_cast<std::size_t>(order_); ++i) state.x[i] = x_ss_per_u_[i] * u;
}

double DiscreteSystem::DcGain() const {
  if (!has_steady_state_) throw std::domain_error("DiscreteSystem::DcGain: pole at z = 1, DC gain is infinite");
  return dc_gain_;
}

}  // namespace hpp
