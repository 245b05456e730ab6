#include "core/lti/frob.h"

#include <stdexcept>
#include <string>

#include "core/lti/frob_filter.h"

namespace hpp {

void FrobParams::Validate() const {
  // Order and ω_c checks (messages name `order` / `omega_c_rad_s`).
  (void)MakeFrobFilter(order, omega_c_rad_s);
  if (!(period_s > 0.0)) throw std::invalid_argument("FrobParams: period_s must be > 0, got " + std::to_string(period_s));
  CheckFrobCutoff(omega_c_rad_s, period_s);
  if (prewarp_rad_s < 0.0) {
    throw std::invalid_argument("FrobParams: prewarp_rad_s must be >= 0, got " + std::to_string(prewarp_rad_s));
  }
  if (nominal_models.empty() || nominal_models.size() > static_cast<std::size_t>(kFrobMaxInputs)) {
    throw std::invalid_argument("FrobParams: nominal_models must hold 1.." + std::to_string(kFrobMaxInputs) +
                                " models, got " + std::to_string(nominal_models.size()));
  }
  for (std::size_t i = 0; i < nominal_models.size(); ++i) {
    const TransferFunction& g = nominal_models[i];
    const std::string name = "FrobParams: nominal_models[" + std::to_string(i) + "]";
    if (g.den().coeff(0) == 0.0) throw std::invalid_argument(name + " must have no pole at s = 0");
    if (g.order() + order > DiscreteSystem::kMaxOrder) {
      throw std::invalid_argument(name + " order " + std::to_string(g.order()) + " + filter order " +
                                  std::to_string(order) + " exceeds " + std::to_string(DiscreteSystem::kMaxOrder));
    }
  }
}

namespace {

DiscreteSystem Build(const TransferFunction& g, const FrobParams& p) {
  return DiscreteSystem(Discretize(g, p.period_s, p.method, p.prewarp_rad_s));
}

const FrobParams& Validated(const FrobParams& p) {
  p.Validate();
  return p;
}

}  // namespace

FrequencyResponseObserver::FrequencyResponseObserver(FrobParams params)
    : params_(Validated(params)),
      q_tf_(MakeFrobFilter(params_.order, params_.omega_c_rad_s)),
      q_(Build(q_tf_, params_)) {
  qg_.reserve(params_.nominal_models.size());
  for (const TransferFunction& g : params_.nominal_models) qg_.push_back(Build(q_tf_ * g, params_));
}

void FrequencyResponseObserver::CheckInputs(std::span<const double> u) const {
  if (u.size() != qg_.size()) {
    throw std::invalid_argument("FrequencyResponseObserver: u must have " + std::to_string(qg_.size()) +
                                " entries, got " + std::to_string(u.size()));
  }
}

double FrequencyResponseObserver::Step(FrobState& state, double y_m, std::span<const double> u) const {
  CheckInputs(u);
  double y_d = q_.Step(state.q, y_m);
  for (std::size_t i = 0; i < qg_.size(); ++i) y_d -= qg_[i].Step(state.qg[i], u[i]);
  return y_d;
}

void FrequencyResponseObserver::Reset(FrobState& state, double y_m, std::span<const double> u) const {
  CheckInputs(u);
  q_.ResetToSteadyState(state.q, y_m);
  for (std::size_t i = 0; i < qg_.size(); ++i) qg_[i].ResetToSteadyState(state.qg[i], u[i]);
}

}  // namespace hpp
