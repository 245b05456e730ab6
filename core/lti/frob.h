#pragma once
// Frequency response observer (FROB), paper §III-B, eq. (9), SPEC §6:
//   ŷ_d = Q (y_m − Σ_i G_n,i u_i)
// y_m: measured output (e.g. PoC power, MW); u_i: the controller's inputs to the plant (MW
// setpoints), one per nominal model G_n,i (one for a plant controller, several for the HPPC's
// MISO model); ŷ_d: estimate of the frequency response y_d carried by y_m (MW).
// G_n,i is proper and Q has relative degree 1, so every Q·G_n,i is strictly proper and the
// observer is realised without any model inverse as
//   ŷ_d = Q·y_m − Σ_i (Q·G_n,i)·u_i,
// each term a DiscreteSystem obtained by discretising the continuous product at period_s with
// the chosen method (Tustin by default, optional prewarp; or ZOH). Discretisation keeps DC
// gains, so in steady state ŷ_d = y_m − Σ G_n,i(0) u_i exactly (Q(0) = 1).
// Reset(state, y_m, u) starts every sub-system in its steady state for the given constant
// inputs (bumpless start/restart). Step does not allocate.

#include <array>
#include <span>
#include <vector>

#include "core/lti/discrete_system.h"
#include "core/lti/discretize.h"
#include "core/lti/transfer_function.h"

namespace hpp {

inline constexpr int kFrobMaxInputs = 8;

struct FrobParams {
  int order = 3;                 // filter degree n, 1..5
  double omega_c_rad_s = 20.0;   // cut-off of Q, must be < π/period_s
  double period_s = 0.1;         // controller period
  DiscretizationMethod method = DiscretizationMethod::kTustin;
  double prewarp_rad_s = 0.0;    // Tustin only; 0 = no prewarp
  // One nominal model per input, proper, no pole at s = 0; order(G_n,i) + order <= 12.
  std::vector<TransferFunction> nominal_models;

  // Throws std::invalid_argument naming the offending parameter and its value.
  void Validate() const;
};

struct FrobState {
  DiscreteSystemState q;                                   // Q·y_m
  std::array<DiscreteSystemState, kFrobMaxInputs> qg{};    // (Q·G_n,i)·u_i
};

class FrequencyResponseObserver {
 public:
  explicit FrequencyResponseObserver(FrobParams params);

  const FrobParams& params() const { return params_; }
  int num_inputs() const { return static_cast<int>(qg_.size()); }
  // The continuous filter Q_n(s).
  const TransferFunction& filter() const { return q_tf_; }

  // One controller period: returns ŷ_d[k] from y_m[k] and u[k] (u.size() == num_inputs(),
  // else std::invalid_argument). No allocation on the normal path.
  double Step(FrobState& state, double y_m, std::span<const double> u) const;
  // Steady state for constant y_m, u: the next Step with the same inputs returns
  // y_m − Σ G_n,i(0) u_i.
  void Reset(FrobState& state, double y_m, std::span<const double> u) const;

 private:
  void CheckInputs(std::span<const double> u) const;
  FrobParams params_;
  TransferFunction q_tf_;
  DiscreteSystem q_;
  std::vector<DiscreteSystem> qg_;  // filled at construction only
};

}  // namespace hpp
