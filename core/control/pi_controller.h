#pragma once
// PI controller with output limits and selectable anti-windup.
//
//   Continuous:  u(t) = Kp·e(t) + Ki·∫e dt,     C(s) = Kp + Ki/s
//
//   Discrete (forward Euler on the integrator, sample period dt):
//     v[k]   = Kp·e[k] + I[k]                  unsaturated output
//     u[k]   = clamp(v[k], u_min, u_max)       output
//     I[k+1] = I[k] + Ki·e[k]·dt (+ anti-windup term, below)
//   The state I is the integral *term* (in output units), not ∫e, so a bumpless Reset is a
//   single subtraction and changing Ki never makes the output jump.
//
//   Tustin note: the bilinear PI Kp + Ki·(dt/2)·(z+1)/(z−1) is exactly this structure with
//   the direct gain Kp replaced by Kp + Ki·dt/2; a caller wanting Tustin passes that gain.
//
// Anti-windup (AntiWindup):
//   kNone              integrate always (for comparison runs).
//   kClamping          conditional integration: the Ki·e·dt increment is skipped while the
//                      output is saturated AND the increment would push further into that
//                      limit (sign(Ki·e) = side of the active limit). Integration resumes the
//                      moment the error turns the output back into the range.
//   kBackCalculation   the saturation excess is fed back to the integrator with tracking gain
//                      Kt [1/s]:  dI/dt = Ki·e + Kt·(u − v).  The tracking part is integrated
//                      exactly over the step, I += Ki·e·dt + (1 − e^{−Kt·dt})·(u − v), so it
//                      is stable for any Kt·dt (never bleeds past the limit in one step).
//                      Default Kt = Ki/Kp = 1/Ti (the usual Tt = Ti choice for a PI); set
//                      tracking_gain_per_s > 0 to override (required when Kp = 0).
//
// Inputs: error e (any unit), dt in seconds. Output u in the actuator unit; Kp in
// output/error, Ki in output/(error·s).

#include <limits>

namespace hpp {

enum class AntiWindup { kNone, kClamping, kBackCalculation };

struct PiControllerParams {
  double kp = 1.0;                                             // proportional gain, ≥ 0
  double ki = 0.0;                                             // integral gain [1/s], ≥ 0
  double u_min = -std::numeric_limits<double>::infinity();     // output lower limit
  double u_max = std::numeric_limits<double>::infinity();      // output upper limit, ≥ u_min
  AntiWindup anti_windup = AntiWindup::kClamping;
  double tracking_gain_per_s = 0.0;  // Kt for kBackCalculation; 0 = default Ki/Kp
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct PiControllerState {
  double integral = 0.0;  // integral term I (output units)
};

// Diagnostics of one step.
struct PiControllerOutput {
  double u = 0.0;              // saturated output
  double u_unsaturated = 0.0;  // Kp·e + I before the clamp
  bool saturated = false;      // u != u_unsaturated
};

class PiController {
 public:
  explicit PiController(const PiControllerParams& params);

  // Computes the output for error e and advances the integrator by dt_s. Returns u.
  double Step(PiControllerState& state, double e, double dt_s) const;
  // Same, with diagnostics.
  PiControllerOutput StepWithDiagnostics(PiControllerState& state, double e, double dt_s) const;
  // Same, with output limits given for this step instead of the params' (a plant controller's
  // range follows the weather). If u_min > u_max, u_max wins.
  PiControllerOutput StepWithLimits(PiControllerState& state, double e, double dt_s, double u_min,
                                    double u_max) const;

  // Bumpless initialisation: sets I so that the next Step with error e_now outputs u_now
  // (u_now is clamped to the output limits first).
  void Reset(PiControllerState& state, double u_now, double e_now) const;

  // Tracking gain in use for back-calculation (Ki/Kp by default).
  double tracking_gain_per_s() const { return kt_per_s_; }
  const PiControllerParams& params() const { return params_; }

 private:
  PiControllerParams params_;
  double kt_per_s_ = 0.0;
};

}  // namespace hpp
