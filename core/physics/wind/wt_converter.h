#pragma once
// Active-power chain of the Type 4 wind-turbine converter (machine-side converter MSC →
// DC link → grid-side converter GSC), with the paper's six uncertain parameters δ1…δ6.
// All powers in pu of the turbine rating, v_dc in pu of its reference (1.0).
//
//   MSC power PI:       i_msc* = K_p,pc·(P_order − P_msc) + K_i,pc·∫(P_order − P_msc) dt
//   MSC current loop:   T_cc,MSC·dP_msc/dt = i_msc* − P_msc
//   DC link:            2H_dc·dv_dc/dt = P_msc − P_gsc      (linearised at v_dc = 1)
//   GSC DC-voltage PI:  i_gsc* = K_p,vc·(v_dc − 1) + K_i,vc·∫(v_dc − 1) dt
//   GSC current loop:   T_cc,GSC·dP_gsc/dt = i_gsc* − P_gsc,    P_out = P_gsc
//
// Transfer functions (δ1 = T_cc,MSC, δ2 = K_p,pc, δ3 = K_i,pc, δ4 = T_cc,GSC, δ5 = K_p,vc,
// δ6 = K_i,vc, 2H_dc = 10 ms):
//   P_msc/P_order = (δ2·s + δ3) / (δ1·s² + (1 + δ2)·s + δ3)
//   P_out/P_msc   = (δ5·s + δ6) / (2H_dc·δ4·s³ + 2H_dc·s² + δ5·s + δ6)
//   P_out/P_order = product of the two (TransferFunction()).
// Nominal (0.01, 0.1, 10, 0.01, 15, 150): the MSC poles are −10 and −100 and the PI zero is
// −100, so P_msc/P_order = 10/(s + 10) exactly; the DC loop has a real pole at ≈ −10.07
// (nearly cancelled by its zero at −10) and a pair ω_n ≈ 387 rad/s, ζ ≈ 0.13. The order
// response is therefore dominated by τ = 1/10 s (63 % at ≈ 0.10 s).
// Stability of the DC loop (Routh on the cubic): δ4 < δ5/δ6. All paper ranges have
// δ5/δ6 = 0.1, so the all-upper-bound set (δ4 = 0.1) sits exactly on the stability
// boundary (an undamped mode at sqrt(δ5/(2H_dc·δ4)) = 150 rad/s); see DcLoopStable().
//
// Discrete form: internal sub-steps h ≤ max_substep_s (default 0.1 ms), blocks updated in
// signal order: PI integrators by forward Euler, current loops by the exact exponential
// update (FirstOrderLag, unconditionally stable, so T_cc = 1 ms is no problem), DC link by
// forward Euler with the new P_msc. The sequential update is first-order accurate: at
// h = 0.1 ms the unit-step response deviates from the exact linear one by about 0.2 % of
// the step (measured in wt_converter_test). A caller step of 1 ms gives 10 sub-steps. P_msc and P_gsc are limited to [0, p_max_pu] (no motoring, current limit) and
// the PI integrators to the same range (anti-windup; large steps at the upper-bound δ set
// do reach the integrator limit, so their response is not linear). P_order is clamped to
// [0, p_max_pu].

#include <vector>

#include "core/control/first_order_lag.h"

namespace hpp {

struct WtConverterParams {
  double t_cc_msc_s = 0.01;   // δ1, MSC current-control time constant
  double kp_pc_msc = 0.1;     // δ2, MSC power-control proportional gain [pu/pu]
  double ki_pc_msc = 10.0;    // δ3, MSC power-control integral gain [pu/(pu·s)]
  double t_cc_gsc_s = 0.01;   // δ4, GSC current-control time constant
  double kp_vc_gsc = 15.0;    // δ5, GSC DC-voltage proportional gain [pu/pu]
  double ki_vc_gsc = 150.0;   // δ6, GSC DC-voltage integral gain [pu/(pu·s)]
  double two_h_dc_s = 0.01;   // 2·H_dc of the DC-link capacitor
  double p_max_pu = 1.1;      // converter power (current) limit
  double max_substep_s = 0.1e-3;
  void Validate() const;

  // The paper's §IV-C-1 ranges: all six δ at their lower / upper bounds (other fields
  // default). Nominal() is the default-constructed set.
  static WtConverterParams Nominal();
  static WtConverterParams LowerBound();
  static WtConverterParams UpperBound();
};

struct WtConverterState {
  double msc_integral_pu = 0.0;  // MSC power PI integrator
  FirstOrderLagState p_msc;      // P_msc [pu]
  double v_dc_pu = 1.0;          // DC-link voltage
  double gsc_integral_pu = 0.0;  // GSC DC-voltage PI integrator
  FirstOrderLagState p_gsc;      // P_gsc = P_out [pu]
};

// Rational transfer function, coefficients in ascending powers of s:
// G(s) = (num[0] + num[1]·s + ...) / (den[0] + den[1]·s + ...).
struct WtConverterTf {
  std::vector<double> num;
  std::vector<double> den;
};

class WtConverter {
 public:
  explicit WtConverter(const WtConverterParams& params);

  // Advances by dt_s with P_order held; returns P_out [pu]. Does not allocate.
  double Step(WtConverterState& state, double p_order_pu, double dt_s) const;

  // Equilibrium delivering p_pu (v_dc = 1, integrators = p_pu).
  WtConverterState SteadyState(double p_pu) const;

  // Linear P_out/P_order of these parameters (limits ignored).
  WtConverterTf TransferFunction() const { return TransferFunction(params_); }
  static WtConverterTf TransferFunction(const WtConverterParams& params);
  // Nominal model G_A for plant controllers: TransferFunction(WtConverterParams::Nominal()).
  static WtConverterTf NominalTransferFunction();
  // Slowest (dominant) pole of the MSC power loop [1/s], real part if complex:
  // s = (−(1 + δ2) + sqrt((1 + δ2)² − 4·δ1·δ3)) / (2·δ1).
  static double MscDominantPole(const WtConverterParams& params);
  // Routh–Hurwitz for the DC-voltage loop cubic: true iff 2H_dc·δ5 > 2H_dc·δ4·δ6, i.e. δ4 < δ5/δ6.
  static bool DcLoopStable(const WtConverterParams& params);

  const WtConverterParams& params() const { return params_; }

 private:
  WtConverterParams params_;
  FirstOrderLag msc_lag_;
  FirstOrderLag gsc_lag_;
};

}  // namespace hpp
