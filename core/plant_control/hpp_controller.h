#pragma once
// HPP power controller (HPPC) of the paper's Fig. 10 / Fig. 13 (SPEC §6), DDS-free core, one
// call per period T_s (default 0.1 s).
//
//   FRR        P_FRR[k] = P_FRR[k−1] + clamp(target − P_FRR[k−1], −ρ T_s, +ρ T_s)
//              target = clamp(P_FRR_set, −R−_FRR, +R+_FRR) while the AGC flag is on, else 0;
//              R±_FRR = the FRR reserve the dispatcher allocated in the previous period (the
//              request before the first one), ρ = max(R+_FRR, R−_FRR) / t_full (default
//              t_full = 300 s: the full FRR reserve is activated in 5 min).
//   reference  r = P*_HPP + P_FRR
//   FROB       ŷ_F[k] = Q(y_m − Σ_i G_yry,i u_i) with u_i[k−1] = the plant references sent in
//              the previous period (MISO, frob.h; G_yry,i = C_p,i G_n,i/(1 + C_p,i G_n,i), the
//              closed-loop plant models of eq. 10 with G_n = G). The previous period's values
//              are used because the dispatch between u_hpp and u_i is not linear, so the
//              one-period loop cannot be solved in closed form (plant_controller.h explains the
//              causality); steady state is exact: ŷ_F → y_m − Σ G_yry,i(0) u_i = y_m − Σ u_i.
//   feedback   fb = y_m − ŷ_d, ŷ_d = ŷ_F (kFrob), y_d,model input (kModelBased), 0 (kNone)
//   PI         u_hpp = clamp(k_p e + I, lo, hi), e = r − fb, forward Euler, clamping
//              anti-windup. [lo, hi] = [−charge_ESS, Σ available], narrowed to what the
//              dispatcher can actually place: the unsaturated value is dispatched first, and if
//              the dispatcher reports a shortfall (or excess) the achieved sum becomes the limit,
//              so the integrator never winds up against reserve-derated plants.
//   kOpenLoop  u_hpp = r (no PI).
//   dispatch   ReserveDispatcher::Dispatch(u_hpp, reserve requests, capabilities, max(P_FRR, 0))
//              → per plant P*_i and reserve vectors; renewables sit at P_avail − reserve (+ FRR
//              share), the ESS balances, so the PI correction u_hpp − r ends on the ESS.
//              (The dispatcher serves upward FRR activation only; a negative P_FRR lands on the
//              ESS through the balance.)
// Centralized mode (paper §IV-B, Fig. 15): one AssetFc "as if the HPP were one big asset"
// (params.centralized_fc: HPP rating and HPP-level FFR/FCR reserves) is fed with the HPP PoC
// frequency; its P_FFR and P_FCR are sent down as per-plant setpoint offsets, split in
// proportion to each plant's dispatched FFR (resp. FCR) reserve, up reserves for a positive
// part and down reserves for a negative one (all on the ESS if no plant holds that reserve).
// The FROB input u_i EXCLUDES the offsets: the plants' response to the offsets then appears in
// y_m − Σ G_yry,i u_i, so ŷ_d estimates it like any FC response and the PI does not counteract
// it. In this mode the plants must not run their own FFR/FCR (the plant node sends zero FFR/FCR
// settings to the assets); the dispatched reserve vectors are still reported (they shape the
// derating and the offset split).
// Inputs (HppControllerInput): MW, Hz. Outputs (HppControllerOutput): MW.
// Step does not allocate (tested with a counting operator new, centralized mode included).

#include <array>
#include <string>

#include "core/control/asset_fc.h"
#include "core/control/pi_controller.h"
#include "core/lti/frob.h"
#include "core/lti/pi_tuning.h"
#include "core/plant_control/nominal_models.h"
#include "core/plant_control/plant_controller.h"
#include "core/plant_control/reserve_dispatch.h"

namespace hpp {

// G_yry of the WPP (WT), SPP (PV) and ESS (ES) plants from the reduced plant models
// (ReducedPlantModel, nominal_models.h) with the gains TunedPlantGains gives on them (index
// PlantId). Orders 5, 3, 4.
std::array<TransferFunction, kPlantCount> DefaultPlantClosedLoopModels();

// HPPC tuning targets: crossover 0.05 Hz, 150°, crossover definition.
PiTuningTargets HppPiTargets();
// TunePi(g_yry_ess, targets).
PiTuningResult TunedHppGains(const TransferFunction& g_yry_ess, const PiTuningTargets& targets = HppPiTargets());

struct HppControllerParams {
  double period_s = 0.1;  // T_s > 0
  CompensationStrategy strategy = CompensationStrategy::kFrob;
  std::array<TransferFunction, kPlantCount> plant_models = DefaultPlantClosedLoopModels();
  bool auto_tune = true;  // gains = TunedHppGains(plant_models[ESS], tuning_targets)
  PiTuningTargets tuning_targets = HppPiTargets();
  double kp = 0.0;  // ≥ 0, when !auto_tune
  double ki = 0.0;  // ≥ 0 [1/s], when !auto_tune
  AntiWindup anti_windup = AntiWindup::kClamping;
  int frob_order = 3;
  double frob_omega_c_rad_s = 20.0;
  DiscretizationMethod frob_method = DiscretizationMethod::kTustin;
  double frob_prewarp_rad_s = 0.0;
  ReserveDispatchParams dispatch;
  double frr_full_activation_s = 300.0;  // > 0
  bool centralized = false;
  AssetFcSettings centralized_fc;  // used when centralized: HPP-level FC settings
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct HppControllerState {
  PiControllerState pi;
  FrobState frob;
  std::array<double, kPlantCount> u_prev_mw{};  // plant references of the previous period
  double p_frr_mw = 0.0;                        // P_FRR(t)
  double frr_up_allocated_mw = -1.0;            // < 0: unknown yet (use the request)
  double frr_down_allocated_mw = -1.0;
  AssetFcState central_fc;                      // centralized mode FFR shot
};

struct HppControllerInput {
  double p_hpp_ref_mw = 0.0;    // EMS reference P*_HPP
  Reserve request_up;           // requested reserves at the HPP PoC
  Reserve request_down;
  double p_frr_set_mw = 0.0;    // operator's FRR activation request
  bool agc_active = false;      // FRR follows P_FRR_set only while set; else ramps to 0
  double y_m_mw = 0.0;          // HPP PoC meter
  double f_hz = 50.0;           // HPP PoC frequency (centralized mode)
  PlantCapabilities capability{};  // nullopt: plant not in the scenario
  double y_d_model_mw = 0.0;    // kModelBased: sum of the plants' model-based estimates
};

struct HppPlantCommand {
  double p_ref_mw = 0.0;     // P*_i (what the FROB sees as u_i)
  Reserve up;                // reserve vectors for the plant
  Reserve down;
  double p_offset_mw = 0.0;  // centralized FC offset (0 otherwise)
};

struct HppControllerOutput {
  std::array<HppPlantCommand, kPlantCount> plant{};
  double r_mw = 0.0;               // P*_HPP + P_FRR
  double u_hpp_mw = 0.0;           // PI output (= r for kOpenLoop)
  double y_d_hat_mw = 0.0;         // estimate used (0 for kNone / kOpenLoop)
  double frob_estimate_mw = 0.0;   // FROB estimate, every strategy
  double feedback_mw = 0.0;
  double error_mw = 0.0;
  double p_frr_mw = 0.0;           // P_FRR(t)
  double p_ffr_central_mw = 0.0;   // centralized mode: HPP-level P_FFR
  double p_fcr_central_mw = 0.0;   // and P_FCR
  bool saturated = false;          // the PI output was limited
  double shortfall_mw = 0.0;       // from the dispatcher
  Reserve unallocated_up;
  Reserve unallocated_down;
  HppPlantCommand& operator[](PlantId id) { return plant[static_cast<std::size_t>(id)]; }
  const HppPlantCommand& operator[](PlantId id) const { return plant[static_cast<std::size_t>(id)]; }
};

class HppController {
 public:
  explicit HppController(HppControllerParams params);

  HppControllerOutput Step(HppControllerState& state, const HppControllerInput& in) const;

  // Bumpless start from measurements: plant references p_ref_now_mw are taken as the ones in
  // force, the FROB starts in steady state for (y_m, p_ref_now), P_FRR = p_frr_now_mw, and the
  // PI integrator is set so that the first Step with r = y_m returns u_hpp = Σ p_ref_now.
  void Reset(HppControllerState& state, double y_m_mw,
             const std::array<double, kPlantCount>& p_ref_now_mw, double p_frr_now_mw = 0.0) const;
  // The same for an HPPC restarted while the plants run (issue #7): the first Step returns
  // Σ p_ref_now when its reference r = P*_HPP + P_FRR equals reference_mw.
  void ResetAtReference(HppControllerState& state, double y_m_mw, const std::array<double, kPlantCount>& p_ref_now_mw,
                        double p_frr_now_mw, double reference_mw) const;

  const HppControllerParams& params() const { return params_; }
  double kp() const { return pi_.params().kp; }
  double ki() const { return pi_.params().ki; }
  const PiTuningResult& tuning() const { return tuning_; }

 private:
  // The parts of Step, in its order: the FRR ramp (sets out.p_frr_mw and out.r_mw), the
  // disturbance estimate and error, the PI with the dispatch, the centralized FC offsets.
  void RampFrr(HppControllerState& state, const HppControllerInput& in, HppControllerOutput& out) const;
  void Compensate(HppControllerState& state, const HppControllerInput& in, HppControllerOutput& out) const;
  HppDispatch Regulate(HppControllerState& state, const HppControllerInput& in, double frr_activated_mw,
                       HppControllerOutput& out) const;
  std::array<double, kPlantCount> CentralizedOffsets(HppControllerState& state, const HppControllerInput& in,
                                                     const HppDispatch& dispatch, HppControllerOutput& out) const;

  HppControllerParams params_;
  PiTuningResult tuning_;
  PiController pi_;
  FrequencyResponseObserver frob_;
  ReserveDispatcher dispatcher_;
  AssetFc central_fc_;
  std::array<double, kPlantCount> dc_gain_{};
};

}  // namespace hpp
