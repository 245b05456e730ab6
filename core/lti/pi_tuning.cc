#include "core/lti/pi_tuning.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hpp {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Continuous (unwrapped) phase of G(jω) in degrees from its poles and zeros, so that no
// ±360° ambiguity enters the phase condition.
struct PhaseModel {
  std::vector<std::complex<double>> zeros;
  std::vector<std::complex<double>> poles;
  double gain_phase_deg = 0.0;  // 0 or 180 from the sign of the leading-coefficient ratio

  explicit PhaseModel(const TransferFunction& g)
      : zeros(g.num().degree() > 0 ? g.num().Roots() : std::vector<std::complex<double>>{}),
        poles(g.den().degree() > 0 ? g.den().Roots() : std::vector<std::complex<double>>{}),
        gain_phase_deg(g.num().leading() / g.den().leading() < 0.0 ? 180.0 : 0.0) {}

  double PhaseDeg(double w) const {
    const std::complex<double> jw(0.0, w);
    double ph = gain_phase_deg;
    for (const auto& z : zeros) ph += std::arg(jw - z) * kDeg;
    for (const auto& p : poles) ph -= std::arg(jw - p) * kDeg;
    return ph;
  }
};

double BandwidthRadS(const TransferFunction& loop) {
  auto t_mag = [&](double w) {
    const std::complex<double> l = loop.FreqResponse(w);
    return std::abs(l / (1.0 + l));
  };
  const double w_lo = 1e-6;
  const double level = t_mag(w_lo) / std::sqrt(2.0);
  double w_prev = w_lo;
  for (double w = w_lo * 1.02; w < 1e6; w *= 1.02) {
    if (t_mag(w) < level) {
      double a = w_prev, b = w;
      for (int it = 0; it < 80; ++it) {
        const double m = std::sqrt(a * b);
        (t_mag(m) < level ? b : a) = m;
      }
      return std::sqrt(a * b);
    }
    w_prev = w;
  }
  return std::numeric_limits<double>::infinity();
}

struct Trial {
  bool admissible = false;
  double kp = 0.0;
  double ki = 0.0;
  double bw_rad_s = 0.0;
};

Trial Evaluate(const TransferFunction& g, const PhaseModel& phase, double pm_deg, double w) {
  Trial t;
  const double phi_c_deg = -180.0 + pm_deg - phase.PhaseDeg(w);
  if (!(phi_c_deg > -89.99 && phi_c_deg < -0.01)) return t;
  const double phi_c = phi_c_deg / kDeg;
  t.kp = std::cos(phi_c) / std::abs(g.FreqResponse(w));
  t.ki = t.kp * w * std::tan(-phi_c);
  t.bw_rad_s = BandwidthRadS(MakePi(t.kp, t.ki) * g);
  t.admissible = std::isfinite(t.bw_rad_s);
  return t;
}

bool ClosedLoopStable(const TransferFunction& loop) {
  const Polynomial char_poly = loop.den() + loop.num();
  for (const auto& r : char_poly.Roots()) {
    if (!(r.real() < 0.0)) return false;
  }
  return true;
}

}  // namespace

void PiTuningTargets::Validate() const {
  if (!(bandwidth_hz > 0.0) || !std::isfinite(bandwidth_hz)) {
    throw std::invalid_argument("PiTuningTargets: bandwidth_hz must be > 0, got " + std::to_string(bandwidth_hz));
  }
  if (!(phase_margin_deg > 0.0 && phase_margin_deg < 180.0)) {
    throw std::invalid_argument("PiTuningTargets: phase_margin_deg must be in (0, 180), got " +
                                std::to_string(phase_margin_deg));
  }
}

TransferFunction MakePi(double kp, double ki) { return TransferFunction(Polynomial({ki, kp}), Polynomial({0.0, 1.0})); }

double ClosedLoopBandwidthHz(const TransferFunction& loop) { return BandwidthRadS(loop) / (2.0 * std::numbers::pi); }

double PhaseMarginDeg(const TransferFunction& loop, double* crossover_rad_s) {
  const PhaseModel phase(loop);
  auto mag = [&](double w) { return std::abs(loop.FreqResponse(w)); };
  double w_prev = 1e-6;
  if (mag(w_prev) < 1.0) return std::numeric_limits<double>::quiet_NaN();
  for (double w = w_prev * 1.02; w < 1e6; w *= 1.02) {
    if (mag(w) < 1.0) {
      double a = w_prev, b = w;
      for (int it = 0; it < 80; ++it) {
        const double m = std::sqrt(a * b);
        (mag(m) < 1.0 ? b : a) = m;
      }
      const double wc = std::sqrt(a * b);
      if (crossover_rad_s != nullptr) *crossover_rad_s = wc;
      return 180.0 + phase.PhaseDeg(wc);
    }
    w_prev = w;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

namespace {

// BandwidthDefinition::kCrossover: the PI whose loop crosses over at the target frequency with
// the phase margin, if its phase lies in (-90, 0) deg there.
PiTuningResult TuneAtCrossover(const TransferFunction& plant, const PhaseModel& phase, double pm,
                               double target_bw_rad_s, double bandwidth_hz) {
  PiTuningResult r;
  const Trial t = Evaluate(plant, phase, pm, target_bw_rad_s);
  std::ostringstream msg;
  if (!t.admissible) {
    msg << "phase margin " << pm << " deg at crossover " << bandwidth_hz << " Hz needs a PI phase of "
        << -180.0 + pm - phase.PhaseDeg(target_bw_rad_s) << " deg, outside (-90, 0); no gains returned";
    r.message = msg.str();
    return r;
  }
  r.kp = t.kp;
  r.ki = t.ki;
  const TransferFunction loop = MakePi(r.kp, r.ki) * plant;
  r.bandwidth_hz = ClosedLoopBandwidthHz(loop);
  r.phase_margin_deg = PhaseMarginDeg(loop, &r.crossover_rad_s);
  r.feasible = ClosedLoopStable(loop);
  msg << (r.feasible ? "met" : "closed loop unstable with") << " crossover "
      << r.crossover_rad_s / (2.0 * std::numbers::pi) << " Hz, phase margin " << r.phase_margin_deg
      << " deg (closed-loop -3 dB bandwidth " << r.bandwidth_hz << " Hz)";
  r.message = msg.str();
  return r;
}

// The first pair of neighbouring admissible grid crossovers between which the closed-loop
// bandwidth passes the target, narrowed by log bisection (60 steps); nullopt if there is none.
std::optional<double> BracketedCrossover(const TransferFunction& plant, const PhaseModel& phase, double pm,
                                         double target_bw_rad_s, const std::vector<double>& ws,
                                         const std::vector<Trial>& trials) {
  for (std::size_t i = 0; i + 1 < ws.size(); ++i) {
    if (!trials[i].admissible || !trials[i + 1].admissible) continue;
    const double e0 = trials[i].bw_rad_s - target_bw_rad_s;
    const double e1 = trials[i + 1].bw_rad_s - target_bw_rad_s;
    if (e0 != 0.0 && (e0 < 0.0) == (e1 < 0.0)) continue;
    double a = ws[i], b = ws[i + 1];
    double ea = e0;
    for (int it = 0; it < 60; ++it) {
      const double m = std::sqrt(a * b);
      const Trial tm = Evaluate(plant, phase, pm, m);
      if (!tm.admissible) break;
      const double em = tm.bw_rad_s - target_bw_rad_s;
      if ((em < 0.0) == (ea < 0.0)) {
        a = m;
        ea = em;
      } else {
        b = m;
      }
    }
    return std::sqrt(a * b);
  }
  return std::nullopt;
}

}  // namespace

PiTuningResult TunePi(const TransferFunction& plant, const PiTuningTargets& targets) {
  targets.Validate();
  const PhaseModel phase(plant);
  const double pm = targets.phase_margin_deg;
  const double target_bw_rad_s = 2.0 * std::numbers::pi * targets.bandwidth_hz;
  if (targets.definition == BandwidthDefinition::kCrossover) {
    return TuneAtCrossover(plant, phase, pm, target_bw_rad_s, targets.bandwidth_hz);
  }

  // Log grid of trial crossovers, 40 per decade, 1e-3..1e3 times the target bandwidth.
  const int n_grid = 241;
  std::vector<double> ws(n_grid);
  std::vector<Trial> trials(n_grid);
  for (int i = 0; i < n_grid; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    ws[ui] = target_bw_rad_s * std::pow(10.0, -3.0 + 6.0 * i / (n_grid - 1));
    trials[ui] = Evaluate(plant, phase, pm, ws[ui]);
  }

  PiTuningResult r;
  const std::optional<double> bracket = BracketedCrossover(plant, phase, pm, target_bw_rad_s, ws, trials);
  const bool bracketed = bracket.has_value();
  double w_best = bracket.value_or(0.0);
  std::ostringstream msg;
  if (!bracketed) {
    double best_err = std::numeric_limits<double>::infinity();
    double bw_lo = std::numeric_limits<double>::infinity(), bw_hi = 0.0;
    for (std::size_t i = 0; i < ws.size(); ++i) {
      if (!trials[i].admissible) continue;
      bw_lo = std::min(bw_lo, trials[i].bw_rad_s);
      bw_hi = std::max(bw_hi, trials[i].bw_rad_s);
      const double err = std::abs(std::log(trials[i].bw_rad_s / target_bw_rad_s));
      if (err < best_err) {
        best_err = err;
        w_best = ws[i];
      }
    }
    if (w_best == 0.0) {
      msg << "phase margin " << pm << " deg is unreachable with a PI on this plant: the plant phase never lies in ("
          << pm - 180.0 << ", " << pm - 90.0 << ") deg on the searched crossovers; no gains returned";
      r.message = msg.str();
      return r;
    }
    msg << "bandwidth " << targets.bandwidth_hz << " Hz is unreachable with phase margin " << pm
        << " deg (reachable about " << bw_lo / (2.0 * std::numbers::pi) << ".." << bw_hi / (2.0 * std::numbers::pi)
        << " Hz); kept the phase margin, returned the nearest bandwidth";
  }

  const Trial t = Evaluate(plant, phase, pm, w_best);
  r.kp = t.kp;
  r.ki = t.ki;
  const TransferFunction loop = MakePi(r.kp, r.ki) * plant;
  r.bandwidth_hz = ClosedLoopBandwidthHz(loop);
  r.phase_margin_deg = PhaseMarginDeg(loop, &r.crossover_rad_s);
  const bool stable = ClosedLoopStable(loop);
  r.feasible = bracketed && stable;
  if (!stable) {
    if (!msg.str().empty()) msg << "; ";
    msg << "closed loop is unstable with these gains";
  }
  if (r.feasible) {
    msg << "met bandwidth " << r.bandwidth_hz << " Hz and phase margin " << r.phase_margin_deg << " deg";
  } else if (bracketed || stable) {
    msg << " (achieved " << r.bandwidth_hz << " Hz, " << r.phase_margin_deg << " deg)";
  }
  r.message = msg.str();
  return r;
}

}  // namespace hpp
