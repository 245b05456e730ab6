#pragma once
// Sampled-data analysis of a FROB-compensated loop as the nodes implement it (issue #13 item 3),
// beside the continuous analysis of loop_analysis.h.
//
// The controller runs at period T (plant controllers and HPPC: 0.1 s); at tick k it reads the
// sample y_m[k] and computes (plant_controller.h, hpp_controller.h)
//   ŷ[k] = Q_d(z) y_m[k] − (Q G_n)_d(z) v[k]        Q_d, (Q G_n)_d: Q and Q·G_n discretised at T
//                                                   (Tustin by default, frob.h)
//   v[k] = a u[k] + b u[k−1]                        held average a = b = 1/2 (plant default),
//                                                   previous command a = 0, b = 1 (HPPC)
//   e[k] = r[k] − (y_m[k] − ŷ[k]),  u[k] = k_p e[k] + I[k],  I[k+1] = I[k] + k_i T e[k]
//   (forward-Euler PI: C(z) = k_p + k_i T/(z − 1); with a > 0 the algebraic loop through the
//   feedthrough of (Q G_n)_d is solved as the controller does, u = (k_p e_0 + I)/(1 + k_p D a)).
// The command is held (ZOH) and reaches the continuous plant G(s) after a delay τ; the sample is
// y_m[k] = y(kT) (the meter's own age is part of τ: a delay before or after an LTI plant is the
// same). The discrete plant is then the ZOH discretisation of G(s)e^{−sτ} (modified z-transform):
// with τ = mT + f, 0 <= f < T, Φ = e^{AT}, and Γ(h) = ∫_0^h e^{Aσ}dσ B,
//   x[k+1] = Φ x[k] + Γ0 u[k−m] + Γ1 u[k−m−1],   Γ0 = Γ(T − f),  Γ1 = e^{A(T−f)} Γ(f)
//   y[k]   = C x[k] + D·(input held at kT)
// realised with the m (+1 if f > 0) previous commands as extra states. τ = 0 is the plain ZOH
// model (y[k] depends on u[k−1], u[k−2], …), τ = T adds exactly z^{−1}.
//
// Loop functions at z = e^{jωT} (P the discrete plant, V(z) = a + b z^{−1}; the analogues of
// loop_analysis.h, with the FROB loop closed inside the controller):
//   den   = 1 + C (Q G_n)_d V + C (1 − Q_d) P
//   G_yry = C P / den,   S_Pd = (1 + C (Q G_n)_d V)/den  (acceptance: sampled G_Pdy / G_pd),
//   G_ny  = −(1 − Q_d) C P / den,   L = C (1 − Q_d) P / (1 + C (Q G_n)_d V)
// Closed-loop poles: eigenvalues of the interconnected state-space (plant, Q_d, (Q G_n)_d,
// u[k−1], integrator); stable iff every |z| < 1. The closed loop from r to y_m is also returned
// as a DiscreteStateSpace: for the HPPC, whose "plant" is the plants' own discrete loops.
// Frequencies in rad/s; signals in the caller's units (MW).

#include <complex>
#include <string>
#include <vector>

#include "core/lti/discretize.h"
#include "core/lti/transfer_function.h"
#include "core/plant_control/plant_controller.h"

namespace hpp {

// ZOH discretisation of G(s)·e^{−s·delay_s} at period_s (header comment). Throws
// std::invalid_argument for period_s <= 0, delay_s < 0 or non-finite values.
DiscreteStateSpace ZohWithInputDelay(const TransferFunction& g, double period_s, double delay_s);

// State-space algebra on discrete SISO systems of one sample time (throw std::invalid_argument
// if the sample times differ).
DiscreteStateSpace DiscreteGain(double k, double dt_s);
DiscreteStateSpace DiscreteDelay(int samples, double dt_s);          // z^{−samples}, samples >= 0
DiscreteStateSpace Series(const DiscreteStateSpace& first, const DiscreteStateSpace& second);  // second ∘ first
DiscreteStateSpace Parallel(const DiscreteStateSpace& a, const DiscreteStateSpace& b);        // a + b
DiscreteStateSpace Scaled(const DiscreteStateSpace& a, double k);                              // k·a

// The sampled PI + FROB of the header comment. use_frob = false: Q = 0 (no FROB, strategy
// "none"): ŷ = 0, no u[k−1] state.
struct DiscreteController {
  double period_s = 0.1;
  double kp = 0.0;
  double ki = 0.0;
  bool use_frob = true;
  DiscreteStateSpace q;   // Q_d: y_m -> Q y_m
  DiscreteStateSpace qg;  // (Q G_n)_d: v -> (Q G_n) v (MISO: Σ_i d_i (Q G_n,i)_d)
  FrobInputTiming timing = FrobInputTiming::kHeldAverage;
  // a, b of v = a u[k] + b u[k−1].
  double a() const { return timing == FrobInputTiming::kHeldAverage ? 0.5 : 0.0; }
  double b() const { return timing == FrobInputTiming::kHeldAverage ? 0.5 : 1.0; }
};

// Controller of the given order (0 = no FROB) and ω_c, FROB models g_n[i] with weights
// weights[i] (one model for a plant controller; the HPPC's MISO models with the dispatch
// weights), discretised like frob.h does.
DiscreteController MakeDiscreteController(double kp, double ki, double period_s, int order, double omega_c_rad_s,
                                          const std::vector<TransferFunction>& g_n, const std::vector<double>& weights,
                                          DiscretizationMethod method, double prewarp_rad_s, FrobInputTiming timing);

struct DiscreteLoop {
  DiscreteStateSpace plant;  // u[k] -> y_m[k]; no direct feedthrough (Dd = 0)
  DiscreteController controller;
};

struct DiscreteLoopPoint {
  std::complex<double> gyry;
  std::complex<double> acceptance;  // S_Pd
  std::complex<double> gny;
  std::complex<double> l;
};
// At z = e^{jωT}.
DiscreteLoopPoint EvaluateDiscreteLoop(const DiscreteLoop& loop, double omega_rad_s);

// Closed loop r[k] -> y_m[k] (state space of the header comment); throws std::invalid_argument
// if the plant has a direct feedthrough or the algebraic loop is singular (1 + k_p D_qg a = 0).
DiscreteStateSpace DiscreteClosedLoop(const DiscreteLoop& loop);
std::vector<std::complex<double>> DiscreteClosedLoopPoles(const DiscreteLoop& loop);
struct DiscreteStability {
  bool stable = false;
  double max_abs_pole = 0.0;  // spectral radius of the closed loop
};
DiscreteStability CheckDiscreteStability(const DiscreteLoop& loop);

// The HPPC loop over all its plants (paper eq. 20, MISO). The HPPC's PI correction u_hpp reaches
// plant i as d_i·u_hpp (d = the dispatch weights: with the reserve dispatcher the correction ends
// on the ESS, d = (0, 0, 1)); plant i takes its reference at its first tick after the HPPC's
// (hop_samples HPPC periods later, 1 with equal periods and no link delay), its closed loop T_i
// (r_i -> y_m,i, DiscreteClosedLoop) carries it to the meters, and the HPP meter samples the same
// instants as the plant meters. So P(z) = Σ_i d_i z^{−hop} T_i(z). Zero weights are left out;
// throws std::invalid_argument if sizes differ, a weight is negative or all are zero.
DiscreteStateSpace HppcDiscretePlant(const std::vector<DiscreteStateSpace>& plant_loops,
                                     const std::vector<double>& weights, int hop_samples = 1);
// Continuous MISO model seen through the weights: Σ_i d_i G_i (zero weights left out; same checks).
TransferFunction WeightedSum(const std::vector<TransferFunction>& g, const std::vector<double>& weights);

// Classical margins of a loop gain sampled on an increasing grid: the first gain crossover
// (|L| falls through 1) with the phase margin 180° + arg L there and the delay margin PM/ω_gc;
// the phase crossovers (unwrapped arg L = −180° + k·360°) with the smallest gain margin
// −20 log10 |L|. Missing crossovers give NaN fields and the has_ flags false.
struct LoopMargins {
  bool has_gain_crossover = false;
  double crossover_rad_s = 0.0;
  double phase_margin_deg = 0.0;
  double delay_margin_s = 0.0;   // PM [rad] / ω_gc (negative when PM < 0)
  bool has_phase_crossover = false;
  double phase_crossover_rad_s = 0.0;
  double gain_margin_db = 0.0;
};
LoopMargins ComputeMargins(const std::vector<double>& omega_rad_s, const std::vector<std::complex<double>>& l);

// The plant controllers' loop delay τ in lockstep with no injected link delay: the command
// written at tick t is taken by the assets at their first tick >= t + Δ, the asset output
// sampled at an asset tick reaches the grid's meters at the grid's first tick >= that + Δ, and
// the meter sample reaches the controller the same way; grid and assets share one period.
// With Δ = 10 ms and 20 ms asset ticks: 3 × 20 = 60 ms.
double LockstepLoopDelay(double base_step_s, double asset_period_s);

}  // namespace hpp
