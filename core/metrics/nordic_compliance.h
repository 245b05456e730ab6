#pragma once
// Pass/fail of a run against the Nordic reserve requirements (SPEC §8), measured on sampled
// signals (`Series`, core/metrics/event_metrics.h: strictly increasing t_s, finite values).
// Every crossing time is found by linear interpolation between the two samples around it, so a
// piecewise-linear signal gives exact times.
//
// Definitions (also printed in summary.json under "definitions"):
//
// FFR (under-frequency). Let t_a be the first time f(t) <= f_activation_hz (49.7 Hz) and f_min the
// lowest frequency of the run after t_a. r(t) is the FFR response (MW, >= 0 for up-regulation)
// and R the FFR reserve (MW).
//   activation time   t_full - t_a, where t_full is the first t >= t_a with r(t) >= full_fraction
//                     * R ("full activation" = 90 % of the reserve by default).
//                     Limit: 1.3 s if f_min > 49.6 Hz, 1.0 s if 49.5 < f_min <= 49.6 Hz, 0.7 s if
//                     f_min <= 49.5 Hz (the limit of the lowest activation level the frequency
//                     reached; a step function, no interpolation between the levels).
//   support duration  length of the first contiguous interval from t_full during which
//                     r(t) >= full_fraction * R. Limit: >= 5 s.
//   deactivation rate after the support interval, the largest decrease of r over any window of
//                     `rate_window_s` (1 s), divided by the window and by R, in %/s.
//                     Limit: <= 20 %/s (a 5 s linear fall from 100 % is exactly 20 %/s; the
//                     comparison allows a relative 1e-6 for rounding).
//   Not applicable when f never reaches 49.7 Hz or R <= 0.
//
// FCR-D (up). t0 is the first time f(t) <= f_n - deadband_hz (leaves the FCR deadband). The
// frequency reached is f_min = min f over [t0, t0 + 30 s]. The expected activation is what the
// static droop asks for there:
//     E = R_FCR * clamp((f_n - f_min - db) / (f_n - f_full - db), 0, 1)
// with f_full the frequency of full activation (49.5 Hz). The response r(t) (MW) is measured
// against it:
//   t50   first t >= t0 with r >= 0.5 E, minus t0.   Limit: <= 5 s.
//   t100  first t >= t0 with r >= full_fraction * E, minus t0 ("100 %" = 95 % of E by default, a
//         tolerance for measured responses that approach E asymptotically). Limit: <= 30 s.
//   A threshold never reached gives measured = +inf (fails). Not applicable when f never leaves
//   the deadband downwards or E <= 0.
//
// aFRR. For each request (time t_r, set point S in MW) the activated FRR p(t) must reach S
// within 5 min: measured = first t >= t_r with |p(t) - S| <= tolerance, minus t_r, where
// tolerance = max(tolerance_fraction * |S - p(t_r)|, tolerance_floor_mw) (1 % of the step by
// default). Limit: <= 300 s. A set point never reached gives +inf (fails); "not applicable" when
// the data end (or the next request comes) before the limit without the set point reached.

#include <limits>
#include <string>
#include <vector>

#include "core/metrics/event_metrics.h"

namespace hpp {

// One measured requirement. When `applicable` is false, `measured` is NaN, `pass` is false and
// `note` says why.
struct ComplianceCheck {
  bool applicable = false;
  double measured = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
  bool pass = false;
  std::string note;
};

struct FfrCheckParams {
  double f_activation_hz = 49.7;
  double full_fraction = 0.9;      // "full activation" level as a fraction of the reserve, (0, 1]
  double min_support_s = 5.0;
  double max_deactivation_pct_per_s = 20.0;
  double rate_window_s = 1.0;      // window of the deactivation slope, > 0
  void Validate() const;           // throws std::invalid_argument naming the field
};

struct FfrCompliance {
  double t_activation_level_s = std::numeric_limits<double>::quiet_NaN();  // t_a
  double f_min_hz = std::numeric_limits<double>::quiet_NaN();
  ComplianceCheck activation_time_s;
  ComplianceCheck support_duration_s;
  ComplianceCheck deactivation_rate_pct_per_s;
  bool applicable() const { return activation_time_s.applicable; }
  bool pass() const;  // all three pass (false when not applicable)
};

// Activation-time limit for the lowest frequency reached (see the header comment).
double FfrActivationLimitS(double f_min_hz);

FfrCompliance CheckFfr(const Series& frequency_hz, const Series& response_mw, double reserve_mw,
                       const FfrCheckParams& params = {});

struct FcrCheckParams {
  double f_nominal_hz = 50.0;
  double deadband_hz = 0.1;
  double f_full_activation_hz = 49.5;
  double window_s = 30.0;          // the frequency reached is the minimum over [t0, t0 + window]
  double full_fraction = 0.95;     // "100 %" level as a fraction of the expected activation
  double limit_50_s = 5.0;
  double limit_100_s = 30.0;
  void Validate() const;
};

struct FcrCompliance {
  double t_leave_deadband_s = std::numeric_limits<double>::quiet_NaN();  // t0
  double f_reached_hz = std::numeric_limits<double>::quiet_NaN();
  double expected_mw = std::numeric_limits<double>::quiet_NaN();         // E
  ComplianceCheck t50_s;
  ComplianceCheck t100_s;
  bool applicable() const { return t50_s.applicable; }
  bool pass() const;
};

// Static droop of FCR-D up at frequency f (the formula of E above).
double FcrExpectedMw(double f_hz, double reserve_mw, const FcrCheckParams& params);

FcrCompliance CheckFcrD(const Series& frequency_hz, const Series& response_mw, double reserve_mw,
                        const FcrCheckParams& params = {});

struct FrrCheckParams {
  double limit_s = 300.0;
  double tolerance_fraction = 0.01;
  double tolerance_floor_mw = 1e-6;
  void Validate() const;
};

struct FrrRequest {
  double t_s = 0.0;
  double set_point_mw = 0.0;
};

struct FrrCompliance {
  FrrRequest request;
  ComplianceCheck full_activation_s;
};

// One result per request, in the order given. A request with no data after it is "not
// applicable".
std::vector<FrrCompliance> CheckAfrr(const Series& activated_frr_mw, const std::vector<FrrRequest>& requests,
                                     const FrrCheckParams& params = {});

}  // namespace hpp
