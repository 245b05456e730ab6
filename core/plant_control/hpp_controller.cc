#include "core/plant_control/hpp_controller.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

#include "core/control/param_check.h"
#include "core/plant_control/controller_params.h"

namespace hpp {
namespace {

constexpr const char* kBlock = "HppControllerParams";
constexpr std::size_t kEss = static_cast<std::size_t>(PlantId::kEss);

PiTuningResult TuneIfAsked(const HppControllerParams& p) {
  return controller_params::TuneIfAsked(p, "HppController", [](const HppControllerParams& q) {
    return TunedHppGains(q.plant_models[kEss], q.tuning_targets);
  });
}

PiControllerParams MakePiParams(const HppControllerParams& p, const PiTuningResult& t) {
  return controller_params::MakePi(p, t);
}

FrobParams MakeFrobParams(const HppControllerParams& p) {
  return controller_params::MakeFrob(p, std::vector<TransferFunction>{p.plant_models.begin(), p.plant_models.end()});
}

// Splits `total` over the plants in proportion to `weight[i]`; everything on the ESS when no
// plant has a weight.
std::array<double, kPlantCount> SplitByReserve(double total, const std::array<double, kPlantCount>& weight) {
  std::array<double, kPlantCount> out{};
  double sum = 0.0;
  for (double w : weight) sum += w;
  if (!(sum > 0.0)) {
    out[kEss] = total;
    return out;
  }
  for (std::size_t i = 0; i < kPlantCount; ++i) out[i] = total * weight[i] / sum;
  return out;
}

}  // namespace

std::array<TransferFunction, kPlantCount> DefaultPlantClosedLoopModels() {
  auto closed = [](AssetKind kind) {
    const TransferFunction g = ReducedPlantModel(kind);
    const PiTuningResult r = TunedPlantGains(g);
    return ClosedLoopPlantModel(g, r.kp, r.ki);
  };
  // Index order of PlantId: WPP, SPP, ESS.
  return {closed(AssetKind::kWt), closed(AssetKind::kPv), closed(AssetKind::kEs)};
}

PiTuningTargets HppPiTargets() {
  PiTuningTargets t;
  t.bandwidth_hz = 0.05;
  t.phase_margin_deg = 150.0;
  t.definition = BandwidthDefinition::kCrossover;
  return t;
}

PiTuningResult TunedHppGains(const TransferFunction& g_yry_ess, const PiTuningTargets& targets) {
  return TunePi(g_yry_ess, targets);
}

void HppControllerParams::Validate() const {
  controller_params::ValidatePeriodAndGains(kBlock, *this);
  if (auto_tune) tuning_targets.Validate();
  param_check::Positive(kBlock, "frr_full_activation_s", frr_full_activation_s);
  param_check::Finite(kBlock, "frr_full_activation_s", frr_full_activation_s);
  dispatch.Validate();
  if (centralized) centralized_fc.Validate();
  MakeFrobParams(*this).Validate();
}

HppController::HppController(HppControllerParams params)
    : params_(controller_params::Validated(params)),
      tuning_(TuneIfAsked(params_)),
      pi_(MakePiParams(params_, tuning_)),
      frob_(MakeFrobParams(params_)),
      dispatcher_(params_.dispatch),
      central_fc_(params_.centralized ? params_.centralized_fc : AssetFcSettings{}) {
  for (std::size_t i = 0; i < kPlantCount; ++i) dc_gain_[i] = params_.plant_models[i].DcGain();
}

// FRR ramp towards the operator request, clamped to the FRR reserve held.
void HppController::RampFrr(HppControllerState& state, const HppControllerInput& in, HppControllerOutput& out) const {
  const double dt = params_.period_s;
  const double frr_up = state.frr_up_allocated_mw >= 0.0 ? state.frr_up_allocated_mw : in.request_up.frr_mw;
  const double frr_down =
      state.frr_down_allocated_mw >= 0.0 ? state.frr_down_allocated_mw : in.request_down.frr_mw;
  const double target = in.agc_active ? std::clamp(in.p_frr_set_mw, -frr_down, frr_up) : 0.0;
  const double max_step = std::max(frr_up, frr_down) / params_.frr_full_activation_s * dt;
  if (max_step > 0.0) {
    state.p_frr_mw += std::clamp(target - state.p_frr_mw, -max_step, max_step);
  } else {
    state.p_frr_mw = target;  // no FRR reserve at all: nothing to ramp
  }
  out.p_frr_mw = state.p_frr_mw;
  out.r_mw = in.p_hpp_ref_mw + state.p_frr_mw;
}

// FROB on (y_m[k], u_i[k−1]); the strategy picks the estimate of y_d that the feedback removes.
void HppController::Compensate(HppControllerState& state, const HppControllerInput& in,
                               HppControllerOutput& out) const {
  out.frob_estimate_mw = frob_.Step(state.frob, in.y_m_mw, std::span<const double>(state.u_prev_mw));
  switch (params_.strategy) {
    case CompensationStrategy::kFrob: out.y_d_hat_mw = out.frob_estimate_mw; break;
    case CompensationStrategy::kModelBased: out.y_d_hat_mw = in.y_d_model_mw; break;
    case CompensationStrategy::kNone:
    case CompensationStrategy::kOpenLoop: out.y_d_hat_mw = 0.0; break;
  }
  out.feedback_mw = in.y_m_mw - out.y_d_hat_mw;
  out.error_mw = out.r_mw - out.feedback_mw;
}

// The PI output, limited to what the plants can reach and the dispatcher can place (anti-windup
// on those limits), and its dispatch; open loop dispatches the reference itself.
HppDispatch HppController::Regulate(HppControllerState& state, const HppControllerInput& in, double frr_activated_mw,
                                    HppControllerOutput& out) const {
  if (params_.strategy == CompensationStrategy::kOpenLoop) {
    out.u_hpp_mw = out.r_mw;
    return dispatcher_.Dispatch(out.u_hpp_mw, in.request_up, in.request_down, in.capability, frr_activated_mw);
  }
  // Physical range of the plants, then what the dispatcher can actually place.
  double hi = 0.0, lo = 0.0;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    if (!in.capability[i]) continue;
    hi += in.capability[i]->p_available_mw;
    if (i == kEss) lo -= in.capability[i]->p_charge_max_mw;
  }
  lo = std::min(lo, hi);
  const double u_try = std::clamp(pi_.params().kp * out.error_mw + state.pi.integral, lo, hi);
  HppDispatch dispatch = dispatcher_.Dispatch(u_try, in.request_up, in.request_down, in.capability, frr_activated_mw);
  if (dispatch.shortfall_mw > 0.0) hi = std::max(lo, u_try - dispatch.shortfall_mw);
  if (dispatch.shortfall_mw < 0.0) lo = std::min(hi, u_try - dispatch.shortfall_mw);
  const PiControllerOutput pi = pi_.StepWithLimits(state.pi, out.error_mw, params_.period_s, lo, hi);
  out.u_hpp_mw = pi.u;
  out.saturated = pi.saturated;
  if (pi.u != u_try) {
    dispatch = dispatcher_.Dispatch(pi.u, in.request_up, in.request_down, in.capability, frr_activated_mw);
  }
  return dispatch;
}

// Centralized FFR + FCR offsets per plant (not part of u_i), split by the reserve each holds;
// zero in the distributed architecture.
std::array<double, kPlantCount> HppController::CentralizedOffsets(HppControllerState& state,
                                                                  const HppControllerInput& in,
                                                                  const HppDispatch& dispatch,
                                                                  HppControllerOutput& out) const {
  std::array<double, kPlantCount> offset{};
  if (!params_.centralized) return offset;
  const AssetFcOutput fc = central_fc_.Step(state.central_fc, in.f_hz, params_.period_s);
  out.p_ffr_central_mw = fc.p_ffr_mw;
  out.p_fcr_central_mw = fc.p_fcr_mw;
  std::array<double, kPlantCount> w_ffr{}, w_fcr{};
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    w_ffr[i] = fc.p_ffr_mw >= 0.0 ? dispatch.plant[i].up.ffr_mw : dispatch.plant[i].down.ffr_mw;
    w_fcr[i] = fc.p_fcr_mw >= 0.0 ? dispatch.plant[i].up.fcr_mw : dispatch.plant[i].down.fcr_mw;
  }
  const auto s_ffr = SplitByReserve(fc.p_ffr_mw, w_ffr);
  const auto s_fcr = SplitByReserve(fc.p_fcr_mw, w_fcr);
  for (std::size_t i = 0; i < kPlantCount; ++i) offset[i] = s_ffr[i] + s_fcr[i];
  return offset;
}

HppControllerOutput HppController::Step(HppControllerState& state, const HppControllerInput& in) const {
  HppControllerOutput out;
  RampFrr(state, in, out);
  Compensate(state, in, out);
  const double frr_activated = std::max(state.p_frr_mw, 0.0);
  const HppDispatch dispatch = Regulate(state, in, frr_activated, out);
  out.shortfall_mw = dispatch.shortfall_mw;
  out.unallocated_up = dispatch.unallocated_up;
  out.unallocated_down = dispatch.unallocated_down;
  const std::array<double, kPlantCount> offset = CentralizedOffsets(state, in, dispatch, out);

  double frr_held_up = frr_activated, frr_held_down = 0.0;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    HppPlantCommand& c = out.plant[i];
    c.p_ref_mw = dispatch.plant[i].p_ref_mw;
    c.up = dispatch.plant[i].up;
    c.down = dispatch.plant[i].down;
    c.p_offset_mw = offset[i];
    state.u_prev_mw[i] = c.p_ref_mw;  // FROB input: references without the offsets
    frr_held_up += c.up.frr_mw;
    frr_held_down += c.down.frr_mw;
  }
  state.frr_up_allocated_mw = frr_held_up;
  state.frr_down_allocated_mw = frr_held_down;
  return out;
}

void HppController::Reset(HppControllerState& state, double y_m_mw,
                          const std::array<double, kPlantCount>& p_ref_now_mw,
                          double p_frr_now_mw) const {
  state = HppControllerState{};
  state.u_prev_mw = p_ref_now_mw;
  frob_.Reset(state.frob, y_m_mw, std::span<const double>(state.u_prev_mw));
  state.p_frr_mw = p_frr_now_mw;
  double u_now = 0.0, model_now = 0.0;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    u_now += p_ref_now_mw[i];
    model_now += dc_gain_[i] * p_ref_now_mw[i];
  }
  // Error the first Step sees when r = y_m: e = ŷ_d.
  const double e_now = params_.strategy == CompensationStrategy::kFrob ? y_m_mw - model_now : 0.0;
  pi_.Reset(state.pi, u_now, e_now);
}

void HppController::ResetAtReference(HppControllerState& state, double y_m_mw,
                                     const std::array<double, kPlantCount>& p_ref_now_mw, double p_frr_now_mw,
                                     double reference_mw) const {
  Reset(state, y_m_mw, p_ref_now_mw, p_frr_now_mw);
  double u_now = 0.0, model_now = 0.0;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    u_now += p_ref_now_mw[i];
    model_now += dc_gain_[i] * p_ref_now_mw[i];
  }
  // Feedback of the first Step: y_m − ŷ_F = Σ G_yry,i(0) u_i for the FROB in steady state.
  const double feedback = params_.strategy == CompensationStrategy::kFrob ? model_now : y_m_mw;
  pi_.Reset(state.pi, u_now, reference_mw - feedback);
}

}  // namespace hpp
