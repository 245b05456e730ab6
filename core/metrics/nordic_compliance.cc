#include "core/metrics/nordic_compliance.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace hpp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void Bad(const char* block, const char* field, const std::string& rule, double got) {
  throw std::invalid_argument(std::string(block) + ": " + field + " must be " + rule + ", got " +
                              std::to_string(got));
}

// First time t >= t_from at which `above(v)` becomes true, interpolated linearly between the
// sample before and the sample where it first holds (`level` is the threshold crossed).
// nullopt when it never holds.
std::optional<double> FirstCrossingUp(const Series& s, double t_from, double level) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.t_s[i] < t_from) continue;
    if (s.v[i] >= level) {
      if (i == 0 || s.t_s[i - 1] < t_from || s.v[i - 1] >= level) return s.t_s[i];
      const double a = (level - s.v[i - 1]) / (s.v[i] - s.v[i - 1]);
      return std::max(t_from, s.t_s[i - 1] + a * (s.t_s[i] - s.t_s[i - 1]));
    }
  }
  return std::nullopt;
}

std::optional<double> FirstCrossingDown(const Series& s, double t_from, double level) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.t_s[i] < t_from) continue;
    if (s.v[i] <= level) {
      if (i == 0 || s.t_s[i - 1] < t_from || s.v[i - 1] <= level) return s.t_s[i];
      const double a = (s.v[i - 1] - level) / (s.v[i - 1] - s.v[i]);
      return std::max(t_from, s.t_s[i - 1] + a * (s.t_s[i] - s.t_s[i - 1]));
    }
  }
  return std::nullopt;
}

// Linear interpolation of s at t (clamped to the ends).
double ValueAt(const Series& s, double t) {
  if (t <= s.t_s.front()) return s.v.front();
  if (t >= s.t_s.back()) return s.v.back();
  const auto it = std::upper_bound(s.t_s.begin(), s.t_s.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - s.t_s.begin());
  const double a = (t - s.t_s[i - 1]) / (s.t_s[i] - s.t_s[i - 1]);
  return s.v[i - 1] + a * (s.v[i] - s.v[i - 1]);
}

ComplianceCheck NotApplicable(std::string why) {
  ComplianceCheck c;
  c.note = std::move(why);
  return c;
}

ComplianceCheck AtMost(double measured, double limit, double rel_tol = 0.0) {
  ComplianceCheck c;
  c.applicable = true;
  c.measured = measured;
  c.limit = limit;
  c.pass = measured <= limit * (1.0 + rel_tol);
  return c;
}

ComplianceCheck AtLeast(double measured, double limit) {
  ComplianceCheck c;
  c.applicable = true;
  c.measured = measured;
  c.limit = limit;
  c.pass = measured >= limit;
  return c;
}

}  // namespace

void FfrCheckParams::Validate() const {
  if (!(f_activation_hz > 0.0)) Bad("FfrCheckParams", "f_activation_hz", "> 0", f_activation_hz);
  if (!(full_fraction > 0.0 && full_fraction <= 1.0)) Bad("FfrCheckParams", "full_fraction", "in (0, 1]", full_fraction);
  if (!(min_support_s >= 0.0)) Bad("FfrCheckParams", "min_support_s", ">= 0", min_support_s);
  if (!(max_deactivation_pct_per_s > 0.0)) {
    Bad("FfrCheckParams", "max_deactivation_pct_per_s", "> 0", max_deactivation_pct_per_s);
  }
  if (!(rate_window_s > 0.0)) Bad("FfrCheckParams", "rate_window_s", "> 0", rate_window_s);
}

void FcrCheckParams::Validate() const {
  if (!(f_nominal_hz > 0.0)) Bad("FcrCheckParams", "f_nominal_hz", "> 0", f_nominal_hz);
  if (!(deadband_hz >= 0.0 && deadband_hz < f_nominal_hz)) Bad("FcrCheckParams", "deadband_hz", "in [0, f_nominal_hz)", deadband_hz);
  if (!(f_full_activation_hz < f_nominal_hz - deadband_hz)) {
    Bad("FcrCheckParams", "f_full_activation_hz", "< f_nominal_hz - deadband_hz", f_full_activation_hz);
  }
  if (!(window_s > 0.0)) Bad("FcrCheckParams", "window_s", "> 0", window_s);
  if (!(full_fraction > 0.5 && full_fraction <= 1.0)) Bad("FcrCheckParams", "full_fraction", "in (0.5, 1]", full_fraction);
  if (!(limit_50_s > 0.0)) Bad("FcrCheckParams", "limit_50_s", "> 0", limit_50_s);
  if (!(limit_100_s > 0.0)) Bad("FcrCheckParams", "limit_100_s", "> 0", limit_100_s);
}

void FrrCheckParams::Validate() const {
  if (!(limit_s > 0.0)) Bad("FrrCheckParams", "limit_s", "> 0", limit_s);
  if (!(tolerance_fraction >= 0.0 && tolerance_fraction < 1.0)) {
    Bad("FrrCheckParams", "tolerance_fraction", "in [0, 1)", tolerance_fraction);
  }
  if (!(tolerance_floor_mw >= 0.0)) Bad("FrrCheckParams", "tolerance_floor_mw", ">= 0", tolerance_floor_mw);
}

bool FfrCompliance::pass() const {
  return applicable() && activation_time_s.pass && support_duration_s.pass && deactivation_rate_pct_per_s.pass;
}

bool FcrCompliance::pass() const { return applicable() && t50_s.pass && t100_s.pass; }

double FfrActivationLimitS(double f_min_hz) {
  if (f_min_hz <= 49.5) return 0.7;
  if (f_min_hz <= 49.6) return 1.0;
  return 1.3;
}

FfrCompliance CheckFfr(const Series& f, const Series& r, double reserve_mw, const FfrCheckParams& p) {
  p.Validate();
  f.Validate("CheckFfr frequency_hz");
  r.Validate("CheckFfr response_mw");
  FfrCompliance out;
  const auto set_all = [&](const std::string& why) {
    out.activation_time_s = out.support_duration_s = out.deactivation_rate_pct_per_s = NotApplicable(why);
  };
  if (f.size() == 0 || r.size() == 0) {
    set_all("no data");
    return out;
  }
  if (!(reserve_mw > 0.0)) {
    set_all("no FFR reserve");
    return out;
  }
  const auto t_a = FirstCrossingDown(f, f.t_s.front(), p.f_activation_hz);
  if (!t_a) {
    set_all("frequency never reached the FFR activation level");
    return out;
  }
  out.t_activation_level_s = *t_a;
  double f_min = kInf;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.t_s[i] >= *t_a) f_min = std::min(f_min, f.v[i]);
  }
  f_min = std::min(f_min, p.f_activation_hz);
  out.f_min_hz = f_min;
  const double level = p.full_fraction * reserve_mw;
  const double limit = FfrActivationLimitS(f_min);
  const auto t_full = FirstCrossingUp(r, *t_a, level);
  if (!t_full) {
    out.activation_time_s = AtMost(kInf, limit);
    out.activation_time_s.note = "the response never reached the full-activation level";
    out.support_duration_s = AtLeast(0.0, p.min_support_s);
    out.deactivation_rate_pct_per_s = NotApplicable("never fully activated");
    return out;
  }
  out.activation_time_s = AtMost(*t_full - *t_a, limit);

  // Support: from t_full until r first drops below the level again.
  const auto t_drop = FirstCrossingDown(r, *t_full, std::nextafter(level, -kInf));
  const double t_end = t_drop ? *t_drop : r.t_s.back();
  out.support_duration_s = AtLeast(t_end - *t_full, p.min_support_s);
  if (!t_drop) out.support_duration_s.note = "still at full activation at the end of the data";

  // Deactivation: steepest decrease over rate_window_s after the support ends.
  if (!t_drop) {
    out.deactivation_rate_pct_per_s = NotApplicable("no deactivation within the data");
    return out;
  }
  double worst = 0.0;
  const double w = p.rate_window_s;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double t = r.t_s[i];
    if (t < *t_drop) continue;
    if (t - w >= *t_full) worst = std::max(worst, (ValueAt(r, t - w) - r.v[i]) / w);
    if (t + w <= r.t_s.back()) worst = std::max(worst, (r.v[i] - ValueAt(r, t + w)) / w);
  }
  out.deactivation_rate_pct_per_s = AtMost(100.0 * worst / reserve_mw, p.max_deactivation_pct_per_s, 1e-6);
  return out;
}

double FcrExpectedMw(double f_hz, double reserve_mw, const FcrCheckParams& p) {
  const double span = p.f_nominal_hz - p.f_full_activation_hz - p.deadband_hz;
  const double x = (p.f_nominal_hz - f_hz - p.deadband_hz) / span;
  return reserve_mw * std::clamp(x, 0.0, 1.0);
}

FcrCompliance CheckFcrD(const Series& f, const Series& r, double reserve_mw, const FcrCheckParams& p) {
  p.Validate();
  f.Validate("CheckFcrD frequency_hz");
  r.Validate("CheckFcrD response_mw");
  FcrCompliance out;
  if (f.size() == 0 || r.size() == 0) {
    out.t50_s = out.t100_s = NotApplicable("no data");
    return out;
  }
  if (!(reserve_mw > 0.0)) {
    out.t50_s = out.t100_s = NotApplicable("no FCR reserve");
    return out;
  }
  // Leaving the deadband: strictly below f_n - db (the droop is zero on the edge).
  const double edge = p.f_nominal_hz - p.deadband_hz;
  const auto t0 = FirstCrossingDown(f, f.t_s.front(), std::nextafter(edge, -kInf));
  if (!t0) {
    out.t50_s = out.t100_s = NotApplicable("frequency never left the FCR deadband downwards");
    return out;
  }
  out.t_leave_deadband_s = *t0;
  double f_min = edge;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.t_s[i] >= *t0 && f.t_s[i] <= *t0 + p.window_s) f_min = std::min(f_min, f.v[i]);
  }
  out.f_reached_hz = f_min;
  const double e = FcrExpectedMw(f_min, reserve_mw, p);
  out.expected_mw = e;
  if (!(e > 0.0)) {
    out.t50_s = out.t100_s = NotApplicable("the droop asks for no activation");
    return out;
  }
  const auto t50 = FirstCrossingUp(r, *t0, 0.5 * e);
  const auto t100 = FirstCrossingUp(r, *t0, p.full_fraction * e);
  out.t50_s = AtMost(t50 ? *t50 - *t0 : kInf, p.limit_50_s);
  out.t100_s = AtMost(t100 ? *t100 - *t0 : kInf, p.limit_100_s);
  if (!t50) out.t50_s.note = "never reached 50 % of the expected activation";
  if (!t100) out.t100_s.note = "never reached the full expected activation";
  return out;
}

std::vector<FrrCompliance> CheckAfrr(const Series& p, const std::vector<FrrRequest>& requests,
                                     const FrrCheckParams& params) {
  params.Validate();
  p.Validate("CheckAfrr activated_frr_mw");
  std::vector<FrrCompliance> out;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    FrrCompliance c;
    c.request = requests[k];
    const double t_r = requests[k].t_s;
    const double t_next = k + 1 < requests.size() ? requests[k + 1].t_s : kInf;
    if (!std::isfinite(t_r) || !std::isfinite(requests[k].set_point_mw)) {
      c.full_activation_s = NotApplicable("non-finite request");
      out.push_back(c);
      continue;
    }
    if (p.size() == 0 || p.t_s.back() < t_r) {
      c.full_activation_s = NotApplicable("no data after the request");
      out.push_back(c);
      continue;
    }
    const double s = requests[k].set_point_mw;
    const double tol = std::max(params.tolerance_fraction * std::abs(s - ValueAt(p, t_r)), params.tolerance_floor_mw);
    std::optional<double> reached;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.t_s[i] < t_r) continue;
      if (p.t_s[i] >= t_next) break;
      if (std::abs(p.v[i] - s) <= tol) {
        reached = p.t_s[i];
        // Refine between the previous sample and this one (linear path into the band).
        if (i > 0 && p.t_s[i - 1] >= t_r && p.v[i] != p.v[i - 1]) {
          const double edge = p.v[i - 1] < s ? s - tol : s + tol;
          const double a = (edge - p.v[i - 1]) / (p.v[i] - p.v[i - 1]);
          if (a >= 0.0 && a <= 1.0) reached = p.t_s[i - 1] + a * (p.t_s[i] - p.t_s[i - 1]);
        }
        break;
      }
    }
    if (reached) {
      c.full_activation_s = AtMost(*reached - t_r, params.limit_s);
    } else if (std::isfinite(t_next) && t_next - t_r < params.limit_s) {
      c.full_activation_s = NotApplicable("superseded by the next request before the limit");
    } else if (!std::isfinite(t_next) && p.t_s.back() - t_r < params.limit_s) {
      c.full_activation_s = NotApplicable("the data end before the limit and the set point was not reached");
    } else {
      c.full_activation_s = AtMost(kInf, params.limit_s);
      c.full_activation_s.note = "set point not reached";
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace hpp
