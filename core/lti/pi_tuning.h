#pragma once
// PI tuning on a nominal plant G(s) for a target closed-loop bandwidth and phase margin
// (SPEC §6: 0.25 Hz and 150° on the nominal model G_n = D·C_A1·C_A2·G_A).
//
// Controller C(s) = Kp + Ki/s = Kp (1 + 1/(Ti s)), Ti = Kp/Ki; loop L = C G; closed loop
// T = L/(1 + L). Method (loop shaping at the gain crossover ω_gc):
//   1. phase condition  arg C(jω_gc) + arg G(jω_gc) = −180° + PM. A PI contributes
//      φ_C = −atan(1/(ω_gc Ti)) ∈ (−90°, 0), so ω_gc is admissible only where the needed φ_C
//      lies in that interval; then Ki/Kp = ω_gc·tan(−φ_C);
//   2. gain condition  |C G|(jω_gc) = 1  ⇒  Kp = cos(φ_C) / |G(jω_gc)|;
//   3. 1-D search on ω_gc (log grid then bisection) so that the −3 dB bandwidth of T (first
//      frequency where |T| falls below |T(0)|/√2) equals the target.
// If no admissible ω_gc meets the bandwidth, the phase margin is kept and the admissible ω_gc
// whose bandwidth is nearest (in log ratio) is returned with feasible = false and a message;
// if no ω_gc admits the phase margin at all, kp = ki = 0 and feasible = false.
// The reported bandwidth and phase margin are re-evaluated from the final loop, and the
// closed loop's poles are checked (an unstable result is flagged infeasible).

#include <string>

#include "core/lti/transfer_function.h"

namespace hpp {

// What "bandwidth" means in the targets.
//   kClosedLoop3Db  the −3 dB frequency of T = C G/(1 + C G) (the method above).
//   kCrossover      the gain-crossover frequency of L = C G (MATLAB pidtune's "wc"). Then the
//                   two conditions fix Kp and Ki in closed form at ω_gc = 2π·bandwidth_hz.
// The paper's pair (0.25 Hz, 150°) is reachable only in the crossover sense: a 150° margin leaves
// a PI about 30° of lag, which caps the −3 dB bandwidth of T well below the crossover.
enum class BandwidthDefinition { kClosedLoop3Db, kCrossover };

struct PiTuningTargets {
  double bandwidth_hz = 0.25;
  double phase_margin_deg = 150.0;
  BandwidthDefinition definition = BandwidthDefinition::kClosedLoop3Db;
  // bandwidth_hz > 0; phase_margin_deg in (0, 180). Throws std::invalid_argument.
  void Validate() const;
};

struct PiTuningResult {
  double kp = 0.0;
  double ki = 0.0;
  double crossover_rad_s = 0.0;        // gain crossover of C G
  double bandwidth_hz = 0.0;           // achieved −3 dB bandwidth of C G/(1 + C G)
  double phase_margin_deg = 0.0;       // achieved
  bool feasible = false;
  std::string message;
};

PiTuningResult TunePi(const TransferFunction& plant, const PiTuningTargets& targets = {});

// (kp s + ki)/s.
TransferFunction MakePi(double kp, double ki);
// −3 dB bandwidth (Hz) of T = L/(1 + L) relative to |T| at very low frequency; +inf if |T| never
// drops below that level up to 1e6 rad/s.
double ClosedLoopBandwidthHz(const TransferFunction& loop);
// 180° + arg L(jω) at the first frequency where |L| crosses 1 from above (scan 1e-6..1e6
// rad/s); NaN if |L| never crosses 1.
double PhaseMarginDeg(const TransferFunction& loop, double* crossover_rad_s = nullptr);

}  // namespace hpp
