#pragma once
// Runtime of a discrete SISO state-space system with fixed storage:
//   y[k] = Cd x[k] + Dd u[k],   x[k+1] = Ad x[k] + Bd u[k].
// Design (Discretize) is separate from this runtime: the block copies (Ad, Bd, Cd, Dd) into
// std::array storage of kMaxOrder, so Step is a few loops over the actual order and never
// allocates (no heap containers are touched). The state lives in DiscreteSystemState, owned by
// the caller.
// Steady state for a constant input u: x* = (I − Ad)^-1 Bd u, output y* = Hdc·u with
// Hdc = Cd (I − Ad)^-1 Bd + Dd. The vector (I − Ad)^-1 Bd is computed once at construction so
// ResetToSteadyState does not allocate either; it exists only if I − Ad is invertible (no pole
// at z = 1).
// Input u and output y carry the units of the system that was discretised.

#include <array>

#include "core/lti/discretize.h"

namespace hpp {

inline constexpr int kDiscreteSystemMaxOrder = 12;

struct DiscreteSystemState {
  std::array<double, kDiscreteSystemMaxOrder> x{};
};

class DiscreteSystem {
 public:
  static constexpr int kMaxOrder = kDiscreteSystemMaxOrder;

  // Throws std::invalid_argument for bad shapes, non-finite entries or order > kMaxOrder.
  explicit DiscreteSystem(const DiscreteStateSpace& sys);

  int order() const { return order_; }
  double dt_s() const { return dt_s_; }
  bool has_steady_state() const { return has_steady_state_; }

  // Returns y[k] for input u[k] and advances the state to x[k+1]. No allocation.
  double Step(DiscreteSystemState& state, double u) const;
  // y[k] for input u without advancing the state.
  double Output(const DiscreteSystemState& state, double u) const;
  // x = 0.
  void Reset(DiscreteSystemState& state) const;
  // x = (I − Ad)^-1 Bd u: the output then stays at DcGain()·u while u is held. Throws
  // std::domain_error when the system has a pole at z = 1.
  void ResetToSteadyState(DiscreteSystemState& state, double u) const;
  // Cd (I − Ad)^-1 Bd + Dd; throws std::domain_error when there is a pole at z = 1.
  double DcGain() const;

 private:
  static constexpr std::size_t kN = static_cast<std::size_t>(kMaxOrder);
  int order_ = 0;
  double dt_s_ = 0.0;
  std::array<double, kN * kN> ad_{};  // row-major, leading order_×order_ block used
  std::array<double, kN> bd_{};
  std::array<double, kN> cd_{};
  double dd_ = 0.0;
  bool has_steady_state_ = false;
  std::array<double, kN> x_ss_per_u_{};  // (I − Ad)^-1 Bd
  double dc_gain_ = 0.0;
};

}  // namespace hpp
