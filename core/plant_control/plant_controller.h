#pragma once
// Plant controller of the paper's Fig. 9 / Fig. 11 (SPEC §6), DDS-free core, one call per
// controller period T_s (default 0.1 s).
//
//   r[k]    = P*_plant[k] + P_offset[k]                 reference (offset: centralized FC, MW)
//   ŷ_F[k]  = FROB: Q(y_m − G_n u) evaluated as Q·y_m[k] − (Q·G_n)·u[k−1]     (frob.h)
//   fb[k]   = y_m[k] − ŷ_d[k]        ŷ_d = ŷ_F (kFrob), ŷ_d,model (kModelBased), 0 (kNone)
//   e[k]    = r[k] − fb[k]
//   u[k]    = clamp(k_p e[k] + I[k], u_min[k], u_max[k]),  I[k+1] = I[k] + k_i e[k] T_s unless
//             the clamp is active and e pushes further into it (PiController::StepWithLimits,
//             forward-Euler integrator, clamping anti-windup)
//   kOpenLoop (strategy #1): u[k] = clamp(r[k], u_min, u_max), no feedback at all.
// Q is the n-th order FROB filter (Algorithm 1, Butterworth, default n = 3, ω_c = 20 rad/s);
// Q·y_m and Q·G_n are discretised at T_s (Tustin by default, frob.h).
//
// One-period causality. The meter sample y_m[k] was produced while the previous command
// u[k−1] was applied (u[k] is computed FROM y_m[k] and acts only after it). Two choices of the
// FROB's input v[k] are offered (FrobInputTiming):
//   kPreviousCommand  v[k] = u[k−1]. No algebraic loop. The observer's model is then G_n(s)
//                     plus one full period of delay, so a plant simulated exactly as that
//                     (Tustin-discretised G_n fed with u[k−1]) gives ŷ_F ≡ 0 for d = 0 and
//                     kFrob then tracks exactly like kNone. Against a continuous plant under
//                     ZOH (≈ half a period of delay) the model lags by T_s/2.
//   kHeldAverage      v[k] = (u[k−1] + u[k])/2 (default): the trapezoidal sample of the held
//                     command, delay ≈ T_s/2, i.e. the continuous ZOH plant's. The discretised
//                     Q·G_n has a direct feedthrough D, so ŷ_F[k] = ŷ_0 − (D/2)·u[k] depends on
//                     u[k]; the loop u = clamp(k_p(e_0 − (D/2)u) + I) is solved in closed form
//                     (u = (k_p e_0 + I)/(1 + k_p D/2), then clamped; needs 1 + k_p D/2 > 0,
//                     checked at construction), ŷ_0 from a copy of the FROB state. Measured on
//                     a 5 MW step of u into 1/(0.2 s + 1) at T_s = 0.1 s, ω_c = 20 rad/s: peak
//                     spurious |ŷ_F| 0.42 MW instead of 0.95 MW with kPreviousCommand.
// Both make the steady state exact: with u held, ŷ_F → y_m − G_n(0)·u = y_m − u (G_n(0) = 1),
// i.e. ŷ_F → 0 when the plant delivers its command and there is no FC response.
// The FROB estimate is computed in every strategy (diagnostics: frob_estimate_mw); only kFrob
// uses it.
//
// Nominal model: use ReducedPlantModel(kind) (nominal_models.h); the exact order-6 wind model
// cannot be discretised by core/lti (see there).
// Gains: params.kp/ki, or (auto_tune) TunePi(G_n, 0.25 Hz crossover, 150°) via
// TunedPlantGains (nominal_models.h); tuning() reports the result.
// Inputs (PlantControllerInput, MW): P*_plant, offset, y_m (PoC meter), ŷ_d,model, output range
// [u_min, u_max] (sum of the assets' minimum / available power; if u_min > u_max, u_max wins).
// Output (PlantControllerOutput, MW): command u, estimate used, FROB estimate, feedback, error,
// saturated flag. Step does not allocate.

#include <string>

#include "core/control/pi_controller.h"
#include "core/lti/frob.h"
#include "core/lti/pi_tuning.h"
#include "core/lti/transfer_function.h"
#include "core/plant_control/nominal_models.h"

namespace hpp {

// Compensation strategies of the paper's §IV-C (SPEC §6).
enum class CompensationStrategy {
  kFrob,        // #3: feedback y_m − ŷ_d from the FROB (default)
  kOpenLoop,    // #1: u = reference, no feedback (ideal reference)
  kModelBased,  // #2: feedback y_m − ŷ_d,model (model-based estimate from the FC settings)
  kNone,        // feedback y_m: the PI counteracts the FC response
};

// "frob", "open_loop", "model_based", "none".
const char* ToString(CompensationStrategy s);
// Inverse of ToString; throws std::invalid_argument naming the text.
CompensationStrategy ParseCompensationStrategy(const std::string& text);

// Which command the FROB sees at step k (see the header comment).
enum class FrobInputTiming { kPreviousCommand, kHeldAverage };

struct PlantControllerParams {
  double period_s = 0.1;  // T_s > 0
  CompensationStrategy strategy = CompensationStrategy::kFrob;
  // Nominal plant model G_n (proper, DC gain 1 expected, no pole at 0); default: ESS plant.
  TransferFunction nominal_model = NominalPlantModel(AssetKind::kEs);
  bool auto_tune = true;  // true: gains from TunedPlantGains(nominal_model); false: kp, ki
  double kp = 0.0;        // ≥ 0, used when !auto_tune
  double ki = 0.0;        // ≥ 0 [1/s], used when !auto_tune
  AntiWindup anti_windup = AntiWindup::kClamping;
  int frob_order = 3;                  // 1..5
  double frob_omega_c_rad_s = 20.0;    // < π/period_s
  DiscretizationMethod frob_method = DiscretizationMethod::kTustin;
  double frob_prewarp_rad_s = 0.0;     // Tustin only; 0 = none
  FrobInputTiming frob_input_timing = FrobInputTiming::kHeldAverage;
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct PlantControllerState {
  PiControllerState pi;
  FrobState frob;
  double u_prev_mw = 0.0;  // command of the previous period (the FROB's input)
};

struct PlantControllerInput {
  double p_ref_mw = 0.0;      // P*_plant from the HPPC
  double p_offset_mw = 0.0;   // centralized FC offset, added to the reference
  double y_m_mw = 0.0;        // PoC meter
  double y_d_model_mw = 0.0;  // model-based estimate (kModelBased only)
  double u_min_mw = 0.0;      // sum of the assets' minimum power
  double u_max_mw = 0.0;      // sum of the assets' available power
};

struct PlantControllerOutput {
  double u_mw = 0.0;              // plant command (after limits), to the dispatch D
  double reference_mw = 0.0;      // r = P* + offset
  double y_d_hat_mw = 0.0;        // estimate used in the feedback (0 for kNone / kOpenLoop)
  double frob_estimate_mw = 0.0;  // FROB estimate, every strategy
  double feedback_mw = 0.0;       // y_m − ŷ_d
  double error_mw = 0.0;          // r − feedback
  bool saturated = false;         // the output range was active
};

class PlantController {
 public:
  // Throws std::invalid_argument for bad params or when auto_tune finds no feasible gains.
  explicit PlantController(PlantControllerParams params);

  PlantControllerOutput Step(PlantControllerState& state, const PlantControllerInput& in) const;

  // Bumpless start: FROB in steady state for (y_m, u_now), u_prev = u_now, and the PI integrator
  // such that the first Step with reference = y_m (and ŷ_d,model = y_d_model_mw) returns u_now
  // (unless the output range clips it).
  void Reset(PlantControllerState& state, double y_m_mw, double u_now_mw,
             double y_d_model_mw = 0.0) const;
  // The same for a controller restarted while the plant runs (issue #7): the first Step with
  // reference = reference_mw (whatever it is) returns u_now. kOpenLoop has no state: it returns
  // the reference at once.
  void ResetAtReference(PlantControllerState& state, double y_m_mw, double u_now_mw, double reference_mw,
                        double y_d_model_mw = 0.0) const;

  const PlantControllerParams& params() const { return params_; }
  double kp() const { return pi_.params().kp; }
  double ki() const { return pi_.params().ki; }
  // The tuner's report when auto_tune (feasible = false and empty otherwise).
  const PiTuningResult& tuning() const { return tuning_; }
  const FrequencyResponseObserver& frob() const { return frob_; }

 private:
  PlantControllerParams params_;
  PiTuningResult tuning_;
  PiController pi_;
  FrequencyResponseObserver frob_;
  double FrobInput(double u_prev, double u) const;
  double dc_gain_ = 1.0;       // G_n(0)
  double feedthrough_ = 0.0;   // ∂ŷ_F/∂u[k]: −D/2 for kHeldAverage, 0 for kPreviousCommand
};

}  // namespace hpp
