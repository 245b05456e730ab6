#include "core/plant_control/plant_controller.h"

#include <algorithm>
#include <span>
#include <string>
#include <stdexcept>
#include <utility>

#include "core/control/param_check.h"
#include "core/plant_control/controller_params.h"

namespace hpp {
namespace {

constexpr const char* kBlock = "PlantControllerParams";

PiTuningResult TuneIfAsked(const PlantControllerParams& p) {
  return controller_params::TuneIfAsked(p, "PlantController",
                                        [](const PlantControllerParams& q) { return TunedPlantGains(q.nominal_model); });
}

PiControllerParams MakePiParams(const PlantControllerParams& p, const PiTuningResult& t) {
  return controller_params::MakePi(p, t);
}

FrobParams MakeFrobParams(const PlantControllerParams& p) {
  return controller_params::MakeFrob(p, std::vector<TransferFunction>{p.nominal_model});
}

}  // namespace

const char* ToString(CompensationStrategy s) {
  switch (s) {
    case CompensationStrategy::kFrob: return "frob";
    case CompensationStrategy::kOpenLoop: return "open_loop";
    case CompensationStrategy::kModelBased: return "model_based";
    case CompensationStrategy::kNone: return "none";
  }
  return "?";
}

CompensationStrategy ParseCompensationStrategy(const std::string& text) {
  if (text == "frob") return CompensationStrategy::kFrob;
  if (text == "open_loop") return CompensationStrategy::kOpenLoop;
  if (text == "model_based") return CompensationStrategy::kModelBased;
  if (text == "none") return CompensationStrategy::kNone;
  throw std::invalid_argument("ParseCompensationStrategy: unknown strategy '" + text +
                              "' (expected frob, open_loop, model_based or none)");
}

void PlantControllerParams::Validate() const {
  controller_params::ValidatePeriodAndGains(kBlock, *this);
  if (nominal_model.den().coeff(0) == 0.0) {
    throw std::invalid_argument("PlantControllerParams: nominal_model must have no pole at s = 0");
  }
  // The FROB checks order, cut-off against π/period_s and prewarp with its own messages.
  MakeFrobParams(*this).Validate();
}

PlantController::PlantController(PlantControllerParams params)
    : params_(controller_params::Validated(params)),
      tuning_(TuneIfAsked(params_)),
      pi_(MakePiParams(params_, tuning_)),
      frob_(MakeFrobParams(params_)),
      dc_gain_(params_.nominal_model.DcGain()) {
  if (params_.frob_input_timing == FrobInputTiming::kHeldAverage) {
    // From rest with y_m = 0 the FROB returns −D·v: its direct feedthrough from v.
    const double zero = 0.0, one = 1.0;
    FrobState rest;
    frob_.Reset(rest, 0.0, std::span<const double>(&zero, 1));
    feedthrough_ = 0.5 * frob_.Step(rest, 0.0, std::span<const double>(&one, 1));
    if (params_.strategy == CompensationStrategy::kFrob && !(1.0 - pi_.params().kp * feedthrough_ > 0.0)) {
      throw std::invalid_argument(
          "PlantControllerParams: frob_input_timing held_average needs 1 + kp·D/2 > 0, got " +
          std::to_string(1.0 - pi_.params().kp * feedthrough_));
    }
  }
}

double PlantController::FrobInput(double u_prev, double u) const {
  return params_.frob_input_timing == FrobInputTiming::kHeldAverage ? 0.5 * (u_prev + u) : u_prev;
}

PlantControllerOutput PlantController::Step(PlantControllerState& state,
                                            const PlantControllerInput& in) const {
  PlantControllerOutput out;
  out.reference_mw = in.p_ref_mw + in.p_offset_mw;
  const double u_prev = state.u_prev_mw;
  const double lo = std::min(in.u_min_mw, in.u_max_mw);

  switch (params_.strategy) {
    case CompensationStrategy::kOpenLoop: {
      out.u_mw = std::clamp(out.reference_mw, lo, in.u_max_mw);
      out.saturated = out.u_mw != out.reference_mw;
      break;
    }
    case CompensationStrategy::kNone:
    case CompensationStrategy::kModelBased: {
      const double y_d = params_.strategy == CompensationStrategy::kNone ? 0.0 : in.y_d_model_mw;
      const double e = out.reference_mw - (in.y_m_mw - y_d);
      const PiControllerOutput pi = pi_.StepWithLimits(state.pi, e, params_.period_s, in.u_min_mw, in.u_max_mw);
      out.u_mw = pi.u;
      out.saturated = pi.saturated;
      break;
    }
    case CompensationStrategy::kFrob: {
      // ŷ_F(u) = ŷ_0 + f·u with f = feedthrough_ (0 for kPreviousCommand); ŷ_0 from a copy of
      // the FROB state (fixed-size arrays: no allocation). e(u) = e_0 + f·u.
      FrobState probe = state.frob;
      const double v0 = FrobInput(u_prev, 0.0);
      const double y_hat0 = frob_.Step(probe, in.y_m_mw, std::span<const double>(&v0, 1));
      const double e0 = out.reference_mw - (in.y_m_mw - y_hat0);
      const double kp = pi_.params().kp;
      const double u_solved = (kp * e0 + state.pi.integral) / (1.0 - kp * feedthrough_);
      const double u_clamped = std::clamp(u_solved, lo, in.u_max_mw);
      const PiControllerOutput pi = pi_.StepWithLimits(state.pi, e0 + feedthrough_ * u_clamped,
                                                       params_.period_s, in.u_min_mw, in.u_max_mw);
      out.u_mw = pi.u;
      out.saturated = pi.saturated;
      break;
    }
  }
  // The FROB state advances with the command actually sent (after limits), every strategy.
  const double v = FrobInput(u_prev, out.u_mw);
  out.frob_estimate_mw = frob_.Step(state.frob, in.y_m_mw, std::span<const double>(&v, 1));
  switch (params_.strategy) {
    case CompensationStrategy::kFrob: out.y_d_hat_mw = out.frob_estimate_mw; break;
    case CompensationStrategy::kModelBased: out.y_d_hat_mw = in.y_d_model_mw; break;
    case CompensationStrategy::kNone:
    case CompensationStrategy::kOpenLoop: out.y_d_hat_mw = 0.0; break;
  }
  out.feedback_mw = in.y_m_mw - out.y_d_hat_mw;
  out.error_mw = out.reference_mw - out.feedback_mw;
  state.u_prev_mw = out.u_mw;
  return out;
}

void PlantController::Reset(PlantControllerState& state, double y_m_mw, double u_now_mw,
                            double y_d_model_mw) const {
  frob_.Reset(state.frob, y_m_mw, std::span<const double>(&u_now_mw, 1));
  state.u_prev_mw = u_now_mw;
  // Error the first Step will see when the reference equals y_m: e = y_m − (y_m − ŷ_d) = ŷ_d.
  double e_now = 0.0;
  switch (params_.strategy) {
    case CompensationStrategy::kFrob: e_now = y_m_mw - dc_gain_ * u_now_mw; break;
    case CompensationStrategy::kModelBased: e_now = y_d_model_mw; break;
    case CompensationStrategy::kNone:
    case CompensationStrategy::kOpenLoop: e_now = 0.0; break;
  }
  pi_.Reset(state.pi, u_now_mw, e_now);
}

void PlantController::ResetAtReference(PlantControllerState& state, double y_m_mw, double u_now_mw,
                                       double reference_mw, double y_d_model_mw) const {
  Reset(state, y_m_mw, u_now_mw, y_d_model_mw);
  // Feedback the first Step computes: y_m − ŷ_d, with ŷ_d = y_m − G_n(0) u_now for the FROB in
  // steady state.
  double feedback = y_m_mw;
  switch (params_.strategy) {
    case CompensationStrategy::kFrob: feedback = dc_gain_ * u_now_mw; break;
    case CompensationStrategy::kModelBased: feedback = y_m_mw - y_d_model_mw; break;
    case CompensationStrategy::kNone:
    case CompensationStrategy::kOpenLoop: break;
  }
  pi_.Reset(state.pi, u_now_mw, reference_mw - feedback);
}

}  // namespace hpp
