#pragma once
// Model-based estimate of a plant's frequency-control response (strategy #2, paper §IV-C;
// SPEC §6), used by the plant controller as ŷ_d,model.
//
//   P_d,i[k] = G_d,i(f_PoC[k])       one AssetFc per asset with the FC settings the plant SENT
//                                    to that asset (eqs. 4–6), fed with the PoC frequency
//   ŷ_d,model = (C_A2·G_A)(z) · Σ_i P_d,i        C_A2 = 1 in the linear model, so the nominal
//                                    asset dynamics G_A (nominal_models.h) discretised at T_s
//                                    (Tustin by default, or ZOH; DC gain kept exactly)
// Blind to malfunctions by construction: the estimator only knows the settings, so its copies
// always run with malfunction = false; an asset whose FC silently fails is still counted.
// Differences to the real P_d: the PoC frequency is used instead of each asset's local
// measurement, and the dynamics are the nominal ones.
// Settings changed at run time: construct a new estimator from the new settings and keep
// stepping the same state (same asset count); a running FFR shot continues (asset_fc.h).
// Input: f_PoC [Hz], dt [s] (the dynamics assume dt = period_s). Output: MW.
// Step does not allocate; Reset sizes the state (allocates once).

#include <vector>

#include "core/control/asset_fc.h"
#include "core/lti/discrete_system.h"
#include "core/lti/discretize.h"
#include "core/lti/transfer_function.h"
#include "core/plant_control/nominal_models.h"

namespace hpp {

struct ModelBasedEstimatorParams {
  double period_s = 0.1;                  // T_s > 0
  std::vector<AssetFcSettings> asset_fc;  // one per asset (at least one)
  // C_A2·G_A of the plant's asset kind; proper, DC gain 1 expected.
  TransferFunction asset_model = NominalAssetModel(AssetKind::kEs);
  DiscretizationMethod method = DiscretizationMethod::kTustin;
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct ModelBasedEstimatorState {
  std::vector<AssetFcState> fc;   // one FFR state per asset
  DiscreteSystemState dynamics;   // (C_A2·G_A)(z)
};

struct ModelBasedEstimate {
  double y_d_model_mw = 0.0;  // after the nominal dynamics
  double p_d_sum_mw = 0.0;    // Σ P_d,i before them
};

class ModelBasedEstimator {
 public:
  explicit ModelBasedEstimator(const ModelBasedEstimatorParams& params);

  // FFR shots armed, dynamics at rest (no FC response). Sizes state.fc.
  void Reset(ModelBasedEstimatorState& state) const;
  // One period. Throws std::invalid_argument if state.fc.size() != number of assets (not Reset).
  ModelBasedEstimate Step(ModelBasedEstimatorState& state, double f_poc_hz, double dt_s) const;

  int num_assets() const { return static_cast<int>(fc_.size()); }
  const ModelBasedEstimatorParams& params() const { return params_; }

 private:
  ModelBasedEstimatorParams params_;
  std::vector<AssetFc> fc_;
  DiscreteSystem dynamics_;
};

}  // namespace hpp
