#pragma once
// Continuous nominal models of the plant controller and the HPPC (paper §II-B, eq. 10; SPEC §6).
//
// Per asset kind A (WT, PV, ES), from the NOMINAL device parameters (never the real ones):
//   G_A,WT(s) = P_out/P_order of the Type 4 converter at its nominal δ1..δ6
//               (WtConverter::NominalTransferFunction(), order 5)
//   G_A,PV(s) = 1/(T_i s + 1)                       current lag (the MPPT lag only shapes the
//                                                    available power, not the order path)
//   G_A,ES(s) = 1/(T_ord s + 1) · 1/(T_i s + 1)     power-order lag × current lag
//   C_A1(s)   = 1/(T_sp s + 1)                      asset controller setpoint lag
//                                                    (AssetControllerParams::setpoint_lag_s)
//   C_A2(s)   = 1                                   limits and ramps are not in the linear model
// Plant model G_n = D·C_A1·C_A2·G_A. The dispatch D splits the plant command u into
// u_i = w_i·u with Σ w_i = 1 (proportional_dispatch.h), so for N identical assets
// Σ_i C_A1 C_A2 G_A u_i = C_A1 C_A2 G_A Σ_i w_i u = C_A1 G_A u: D sums back to 1 and
//   G_n(s) = C_A1(s)·G_A(s)    of the plant's asset kind (DC gain 1).
// Reduced models for the controllers (what the plant controller and the HPPC should use):
//   G_A,WT,red(s) = P_msc/P_order = (δ2 s + δ3)/(δ1 s² + (1 + δ2) s + δ3)   (MSC power loop only;
//                   nominal: exactly 10/(s + 10) since the PI zero cancels the −100 pole)
//   The dropped DC-voltage loop has DC gain 1, a real pole at ≈ −10.07 almost cancelled by its
//   zero at −10 and a pair at ≈ 387 rad/s, far above the Nyquist frequency π/T_s = 31.4 rad/s of
//   a 0.1 s controller. Measured |G_n − G_n,red| <= 0.0025 for ω <= 31.4 rad/s (nominal δ).
//   Why: with the exact order-6 G_n,WT, Q·G_n (order 9) and Q·G_yry (order 10) have companion
//   matrices with ‖A‖ ≈ 1e14, which core/lti's Discretize refused ("Tustin undefined", LU
//   rank test) until it balanced the realisation first (core/lti/balance.h). It now
//   discretises Q_n·G_n with the full model too (n = 1..6, tests/lti/discretize_test.cc); the
//   controllers keep this one, whose dropped modes lie far above π/T_s.
//   PV and ES reduced models are the exact ones (orders 2 and 3 are well conditioned).
// Closed-loop plant model seen by the HPPC (eq. 10 with G_n = G, i.e. FROB ideal):
//   G_yry(s) = C_p G_n / (1 + C_p G_n),  C_p(s) = (k_p s + k_i)/s,   G_yry(0) = 1 for k_i > 0.
// All models are MW/MW (or pu/pu); frequencies in rad/s.

#include <string>

#include "core/lti/pi_tuning.h"
#include "core/lti/transfer_function.h"
#include "core/physics/wind/wt_converter.h"

namespace hpp {

enum class AssetKind { kWt, kPv, kEs };

// "wt" / "pv" / "es".
const char* ToString(AssetKind kind);
// Accepts "wt", "pv", "es"; throws std::invalid_argument naming the text.
AssetKind ParseAssetKind(const std::string& text);

struct NominalAssetParams {
  double setpoint_lag_s = 0.1;                 // C_A1 (AssetControllerParams default)
  double pv_current_time_constant_s = 0.02;    // PvBlockParams default T_i
  double es_order_time_constant_s = 0.01;      // BatteryParams default T_ord
  double es_current_time_constant_s = 0.02;    // BatteryParams default T_i
  WtConverterParams wt_converter = WtConverterParams::Nominal();
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

// WtConverterTf (ascending coefficients) → TransferFunction.
TransferFunction ToTransferFunction(const WtConverterTf& tf);

// G_A of the asset kind.
TransferFunction NominalAssetModel(AssetKind kind, const NominalAssetParams& params = {});
// C_A1.
TransferFunction NominalSetpointLag(const NominalAssetParams& params = {});
// G_n = C_A1·G_A (D = 1, C_A2 = 1, see the header comment).
TransferFunction NominalPlantModel(AssetKind kind, const NominalAssetParams& params = {});
// G_A,red and G_n,red = C_A1·G_A,red (see the header comment).
TransferFunction ReducedAssetModel(AssetKind kind, const NominalAssetParams& params = {});
TransferFunction ReducedPlantModel(AssetKind kind, const NominalAssetParams& params = {});
// G_yry = C_p G_n/(1 + C_p G_n). Throws std::invalid_argument unless kp, ki >= 0 and not both 0.
TransferFunction ClosedLoopPlantModel(const TransferFunction& g_n, double kp, double ki);

// Plant-controller PI tuning targets of SPEC §6: 0.25 Hz crossover, 150° phase margin.
PiTuningTargets PlantPiTargets();
// TunePi(g_n, PlantPiTargets()).
PiTuningResult TunedPlantGains(const TransferFunction& g_n);

}  // namespace hpp
