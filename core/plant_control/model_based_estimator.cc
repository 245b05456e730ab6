#include "core/plant_control/model_based_estimator.h"

#include <stdexcept>
#include <string>

#include "core/control/param_check.h"

namespace hpp {
namespace {

const ModelBasedEstimatorParams& Validated(const ModelBasedEstimatorParams& p) {
  p.Validate();
  return p;
}

std::vector<AssetFc> MakeFcs(const ModelBasedEstimatorParams& p) {
  std::vector<AssetFc> out;
  out.reserve(p.asset_fc.size());
  for (AssetFcSettings s : p.asset_fc) {
    s.malfunction = false;  // unknown to the estimator by construction
    out.emplace_back(s);
  }
  return out;
}

}  // namespace

void ModelBasedEstimatorParams::Validate() const {
  constexpr const char* kBlock = "ModelBasedEstimatorParams";
  param_check::Positive(kBlock, "period_s", period_s);
  param_check::Finite(kBlock, "period_s", period_s);
  if (asset_fc.empty()) {
    throw std::invalid_argument("ModelBasedEstimatorParams: asset_fc must hold at least one asset, got 0");
  }
  for (const AssetFcSettings& s : asset_fc) s.Validate();
  if (asset_model.den().coeff(0) == 0.0) {
    throw std::invalid_argument("ModelBasedEstimatorParams: asset_model must have no pole at s = 0");
  }
  if (asset_model.order() > DiscreteSystem::kMaxOrder) {
    throw std::invalid_argument("ModelBasedEstimatorParams: asset_model order must be <= " +
                                std::to_string(DiscreteSystem::kMaxOrder) + ", got " +
                                std::to_string(asset_model.order()));
  }
}

ModelBasedEstimator::ModelBasedEstimator(const ModelBasedEstimatorParams& params)
    : params_(Validated(params)),
      fc_(MakeFcs(params_)),
      dynamics_(Discretize(params_.asset_model, params_.period_s, params_.method)) {}

void ModelBasedEstimator::Reset(ModelBasedEstimatorState& state) const {
  state.fc.assign(fc_.size(), AssetFcState{});
  dynamics_.Reset(state.dynamics);
}

ModelBasedEstimate ModelBasedEstimator::Step(ModelBasedEstimatorState& state, double f_poc_hz,
                                             double dt_s) const {
  if (state.fc.size() != fc_.size()) {
    throw std::invalid_argument("ModelBasedEstimator: state holds " + std::to_string(state.fc.size()) +
                                " assets, expected " + std::to_string(fc_.size()) + " (call Reset)");
  }
  ModelBasedEstimate out;
  for (std::size_t i = 0; i < fc_.size(); ++i) {
    out.p_d_sum_mw += fc_[i].Step(state.fc[i], f_poc_hz, dt_s).p_d_mw;
  }
  out.y_d_model_mw = dynamics_.Step(state.dynamics, out.p_d_sum_mw);
  return out;
}

}  // namespace hpp
