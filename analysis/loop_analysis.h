#pragma once
// Frequency-domain analysis of one FROB-compensated control loop (paper §III, SPEC §7).
//
// Loop (paper Figs. 11/12): plant G = D·C_A1·C_A2·G_A, nominal model G_n inside the FROB, PI
// C = C_p(s) = (k_p s + k_i)/s, FROB filter Q = Q_n(s) (frob_filter.h; n = 0 means no FROB,
// Q = 0). The FC command P_d of the asset controllers reaches the output through G_pd = C_A2·G_A.
// With the measured output y_m = y + noise, the plant controller computes
//   ŷ_d = Q (y_m − G_n u),   u = C (y_r − (y_m − ŷ_d)),   y = G u + G_pd P_d,
// which gives the paper's eqs. 10-12 and 20 (den = 1 + Q C G_n − Q C G + C G):
//   G_yry = C G / den
//   G_Pdy = G_pd (1 + Q C G_n) / den
//   G_ny  = −(1 − Q) C G / den
//   L     = (1 − Q) C G / (1 + Q C G_n)        (loop broken at u; no FROB: L = C G)
// With Q → 1: G_Pdy → G_pd (frequency response accepted), G_ny → 0 (eqs. 13-15).
// All responses are evaluated pointwise at s = jω (continuous time, exact complex arithmetic;
// nothing is realised or discretised, so high-order plants such as the full WT converter are fine).
//
// Closed-loop stability: with G = g_n/g_d, G_n = h_n/h_d, C = c_n/c_d, Q = q_n/q_d the
// characteristic polynomial of the loop is
//   χ(s) = g_d (q_d c_d h_d + q_n c_n h_n) + (q_d − q_n) c_n g_n h_d.
// Its expanded coefficients span many decades for the full WT model with Q_5 (degree 15, roots
// from 0.1 to 1e3 rad/s), where companion-matrix roots are wrong by O(1), so the poles are
// computed instead as the eigenvalues of the interconnected state-space realisation (states of
// G, G_n, Q, C; G, G_n and Q strictly proper), balanced (Parlett-Reinsch) before the QR
// iteration. Stable iff every pole has Re < 0.
//
// Robust stability (multiplicative perturbation G' = G (1 + M), M stable, nominal loop stable):
// the perturbed loop is L (1 + M); it stays stable if |M(jω)| < |1 + 1/L(jω)| for all ω.
//   M1 (parameter uncertainty): W1(ω) = max over the sampled parameter sets k of
//       |G_k(jω)/G(jω) − 1|. For the WT the sets are the paper's δ1..δ6 (§IV-C-1) on a grid of
//       `levels` values per δ between the lower and upper bound (levels = 2: the 64 corners;
//       the time constants δ1, δ4 log-spaced, the gains linearly, so levels = 3 hits the
//       nominal gains and ≈ the nominal 0.01 s time constants).
//       NOTE: with δ4 = T_cc,GSC at its upper bound 0.1 exactly the converter's DC-voltage loop
//       is on its stability boundary (δ4 = δ5/δ6 = 0.1 rings forever), so the upper bound of δ4
//       is taken just inside (default 0.099). Mixed sets with δ4 >= δ5/δ6 (e.g. δ5 low, δ6
//       high) make the converter itself unstable; M would not be stable, so such sets are
//       excluded from W1 and counted (WtDeltaSets::unstable_excluded).
//       For PV and ES the uncertain parameters are the asset time constants, each in
//       [τ (1 − spread), τ (1 + spread)].
//   M2 (delay T in [T1, T2] between plant and asset controllers):
//       W2(ω) = max_T |e^{−jωT} − 1| = max_T 2|sin(ωT/2)|, exactly: 2 if the interval
//       [ωT1/2, ωT2/2] contains an odd multiple of π/2, else the larger endpoint value.
//   margin(ω) = |1 + 1/L(jω)| / |W(jω)|; the worst-case margin is its minimum over the grid
//   (> 1, i.e. > 0 dB, passes). Frequencies where W = 0 are skipped (no uncertainty there).
//
// Algorithm 1 (paper §III-C), made quantitative (see Algorithm1Options):
//   acceptance band of n = the highest grid ω such that |20 log10 |G_Pdy/G_pd|| <= accept_tol_db
//     at every grid frequency up to it (the frequency response is accepted unchanged);
//   noise band of n = the highest grid ω such that 20 log10 |G_ny| <= noise_max_db at every grid
//     frequency up to it (measurement noise attenuated).
//   Step 2: ω_c = the given value, raised to noise_rad_s if below it.
//   Step 3 (only if tune_omega_c): with n = 1, raise ω_c by 25 % steps until the acceptance band
//     reaches fr_band_rad_s or ω_c would exceed omega_c_max_rad_s.
//   Steps 4-8: go from n to n + 1 while n + 1 is a Pareto improvement: neither band shrinks by
//     more than 1 % and at least one widens by more than 1 %; stop at max_order.
// Frequencies in rad/s; gains are whatever units the loop's signals have (MW/MW here).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/lti/transfer_function.h"
#include "core/physics/wind/wt_converter.h"

namespace hpp {

// Magnitude in decibels, 20·log10(magnitude), floored at kDbFloor so that a zero magnitude gives
// a finite number in tables and JSON (+∞ stays +∞).
inline constexpr double kDbFloor = -400.0;
double Db(double magnitude);

// Parlett-Reinsch balancing by powers of 2: a <- D^-1 a D (same eigenvalues, rows and columns of
// comparable norm, so the matrix exponential and the QR iteration lose fewer digits on badly
// scaled companion realisations); returns the diagonal of D.
Eigen::VectorXd Balance(Eigen::MatrixXd& a);

struct PlantLoop {
  TransferFunction g = TransferFunction::Gain(1.0);     // G  (the plant used for eqs. 10-12, 20)
  TransferFunction g_n = TransferFunction::Gain(1.0);   // G_n (FROB nominal model)
  TransferFunction c = TransferFunction::Gain(1.0);     // C_p
  TransferFunction g_pd = TransferFunction::Gain(1.0);  // C_A2·G_A (P_d → y)
};

// Q_n(s) for order 1..5, the zero transfer function for order 0 (no FROB). Throws
// std::invalid_argument naming `order` / `omega_c_rad_s`.
TransferFunction FrobFilterOrNone(int order, double omega_c_rad_s);

struct LoopPoint {
  std::complex<double> gyry;
  std::complex<double> gpdy;
  std::complex<double> gny;
  std::complex<double> l;
  std::complex<double> gpd;  // G_pd(jω), the acceptance reference
};
LoopPoint EvaluateLoop(const PlantLoop& loop, const TransferFunction& q, double omega_rad_s);

struct LoopResponse {
  std::vector<double> omega_rad_s;
  std::vector<LoopPoint> points;
};
LoopResponse EvaluateLoop(const PlantLoop& loop, const TransferFunction& q, const std::vector<double>& omega_rad_s);

// χ(s) of the header comment and its stability.
Polynomial ClosedLoopCharacteristic(const PlantLoop& loop, const TransferFunction& q);
// Eigenvalues of the interconnection (reference and inputs zero). Throws std::invalid_argument
// if G, G_n or Q is not strictly proper.
std::vector<std::complex<double>> ClosedLoopPoles(const PlantLoop& loop, const TransferFunction& q);
struct StabilityResult {
  bool stable = false;
  double max_real_part = 0.0;  // of the closed-loop poles (1/s)
};
StabilityResult CheckClosedLoopStability(const PlantLoop& loop, const TransferFunction& q);

// ---- Algorithm 1 ----
struct FrobMerit {
  int order = 0;
  double acceptance_band_rad_s = 0.0;  // 0 if already violated at the lowest grid frequency
  double noise_band_rad_s = 0.0;
  double gny_peak_db = 0.0;
  double gny_peak_rad_s = 0.0;
};
// Merit of one response (see the header comment).
FrobMerit MeasureMerit(const LoopResponse& r, int order, double accept_tol_db, double noise_max_db);

struct Algorithm1Options {
  double omega_c_rad_s = 20.0;       // starting (or fixed) cut-off, > 0
  bool tune_omega_c = false;         // step 3
  double omega_c_max_rad_s = 28.0;   // upper limit of step 3 (e.g. 0.9 π/T_s)
  double fr_band_rad_s = 1.0;        // frequency range of the frequency response, > 0
  double noise_rad_s = 0.0;          // frequency of measurement noise (0: no constraint)
  double accept_tol_db = 1.0;        // > 0
  double noise_max_db = -20.0;
  int max_order = 5;                 // 1..5
  std::vector<double> omega_rad_s;   // analysis grid (>= 2 points, increasing)
  // Throws std::invalid_argument naming the bad field and its value.
  void Validate() const;
};

struct Algorithm1Result {
  int order = 1;
  double omega_c_rad_s = 0.0;
  std::vector<FrobMerit> merits;     // n = 1 .. last order examined, at the final ω_c
  std::vector<std::string> steps;    // human-readable trace: what each step decided and why
  std::string reason;                // why the final n was chosen (one line, with the numbers)
};
Algorithm1Result RunAlgorithm1(const PlantLoop& loop, const Algorithm1Options& options);

// ---- Robust stability ----
// max_T∈[t1, t2] |e^{−jωT} − 1| (closed form above). Requires 0 <= t1_s <= t2_s.
double DelayBound(double omega_rad_s, double t1_s, double t2_s);
// W1(ω_i) = max_k |perturbed[k](jω_i)/nominal(jω_i) − 1|; 0 for an empty set.
std::vector<double> MultiplicativeBound(const std::vector<TransferFunction>& perturbed,
                                        const TransferFunction& nominal, const std::vector<double>& omega_rad_s);
// Same from frequency-response samples (perturbed[k][i] and nominal[i] at the grid point i);
// every perturbed[k] must have nominal's size (else std::invalid_argument).
std::vector<double> MultiplicativeBound(const std::vector<std::vector<std::complex<double>>>& perturbed,
                                        const std::vector<std::complex<double>>& nominal);

struct RobustCheck {
  std::vector<double> omega_rad_s;
  std::vector<double> w_abs;          // |W(jω)|
  std::vector<double> bound_abs;      // |1 + 1/L(jω)|
  double min_margin = 0.0;            // min over ω with W > 0 of bound/W (+inf if W ≡ 0)
  double min_margin_db = 0.0;
  double omega_at_min_rad_s = 0.0;
  bool pass = false;                  // min_margin > 1
};
// w_abs and l sampled on the same grid (sizes must match, else std::invalid_argument).
RobustCheck CheckRobustStability(const std::vector<double>& omega_rad_s, const std::vector<double>& w_abs,
                                 const std::vector<std::complex<double>>& l);

// Parameter sets of the WT converter for M1.
struct WtDeltaOptions {
  int levels = 3;                 // values per δ, 2..5 (2 = the 64 lower/upper corners)
  double delta4_max_s = 0.099;    // upper bound used for δ4 (paper: 0.1, see the header)
  bool bounds_only = false;       // true: just the paper's two systems, all-lower and all-upper δ
  // Throws std::invalid_argument naming the field.
  void Validate() const;
};
struct WtDeltaSets {
  std::vector<WtConverterParams> sets;  // stable ones only
  std::vector<std::string> labels;      // "d1=0.001 d2=0.05 ..." per set
  int total = 0;
  int unstable_excluded = 0;            // δ4 >= δ5/δ6
};
WtDeltaSets MakeWtDeltaSets(const WtDeltaOptions& options);

// `levels` values from lo to hi inclusive (levels >= 2), evenly spaced / log-spaced (lo > 0).
std::vector<double> LinearLevels(double lo, double hi, int levels);
std::vector<double> LogLevels(double lo, double hi, int levels);

}  // namespace hpp
