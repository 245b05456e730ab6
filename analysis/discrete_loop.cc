#include "analysis/discrete_loop.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "analysis/loop_analysis.h"
#include "core/lti/frob_filter.h"

namespace hpp {

namespace {

using Complex = std::complex<double>;
using Eigen::MatrixXd;

void SameDt(const DiscreteStateSpace& a, const DiscreteStateSpace& b, const char* what) {
  if (std::abs(a.dt_s - b.dt_s) > 1e-12 * std::max(a.dt_s, b.dt_s)) {
    throw std::invalid_argument(std::string(what) + ": sample times differ (" + std::to_string(a.dt_s) + " s vs " +
                                std::to_string(b.dt_s) + " s)");
  }
}

DiscreteStateSpace Empty(double dt_s, double d) {
  DiscreteStateSpace s;
  s.ad = MatrixXd::Zero(0, 0);
  s.bd = MatrixXd::Zero(0, 1);
  s.cd = MatrixXd::Zero(1, 0);
  s.dd = MatrixXd::Constant(1, 1, d);
  s.dt_s = dt_s;
  return s;
}

// The realisation of g in balanced coordinates (same transfer function).
StateSpace BalancedStateSpace(const TransferFunction& g) {
  StateSpace ss = ToStateSpace(g);
  if (ss.order() == 0) return ss;
  const Eigen::VectorXd d = Balance(ss.a);  // a = D^-1 A D, x = D x'
  ss.b = d.cwiseInverse().asDiagonal() * ss.b;
  ss.c = ss.c * d.asDiagonal();
  return ss;
}

// [e^{A h}, ∫_0^h e^{Aσ} dσ B] from one matrix exponential.
std::pair<MatrixXd, MatrixXd> PhiGamma(const StateSpace& ss, double h) {
  const Eigen::Index n = ss.a.rows();
  MatrixXd aug = MatrixXd::Zero(n + 1, n + 1);
  aug.topLeftCorner(n, n) = ss.a * h;
  aug.topRightCorner(n, 1) = ss.b * h;
  const MatrixXd e = aug.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, 1)};
}

}  // namespace

DiscreteStateSpace ZohWithInputDelay(const TransferFunction& g, double period_s, double delay_s) {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw std::invalid_argument("ZohWithInputDelay: period_s must be finite and > 0, got " + std::to_string(period_s));
  }
  if (!(delay_s >= 0.0) || !std::isfinite(delay_s)) {
    throw std::invalid_argument("ZohWithInputDelay: delay_s must be finite and >= 0, got " + std::to_string(delay_s));
  }
  const StateSpace ss = BalancedStateSpace(g);
  const Eigen::Index n = ss.order();
  // τ = m T + f, 0 <= f < T; a fraction within 1e-9 T of a whole period counts as whole.
  const double ratio = delay_s / period_s;
  long m = static_cast<long>(std::floor(ratio + 1e-9));
  double f = delay_s - static_cast<double>(m) * period_s;
  if (std::abs(f) <= 1e-9 * period_s) f = 0.0;
  const bool frac = f > 0.0;
  const Eigen::Index regs = static_cast<Eigen::Index>(m) + (frac ? 1 : 0);  // w_j = u[k−j], j = 1..regs
  const Eigen::Index total = n + regs;
  const double d = ss.d(0, 0);

  DiscreteStateSpace out;
  out.dt_s = period_s;
  out.ad = MatrixXd::Zero(total, total);
  out.bd = MatrixXd::Zero(total, 1);
  out.cd = MatrixXd::Zero(1, total);
  out.dd = MatrixXd::Zero(1, 1);
  auto w = [n](long j) { return n + static_cast<Eigen::Index>(j - 1); };  // index of w_j
  if (n > 0) {
    const auto [phi, unused] = PhiGamma(ss, period_s);
    (void)unused;
    const auto [phi_rest, gamma0] = PhiGamma(ss, period_s - f);
    out.ad.topLeftCorner(n, n) = phi;
    if (m == 0) out.bd.topRows(n) = gamma0;
    else out.ad.block(0, w(m), n, 1) = gamma0;
    if (frac) {
      const MatrixXd gamma_f = PhiGamma(ss, f).second;
      out.ad.block(0, w(m + 1), n, 1) = phi_rest * gamma_f;
    }
    out.cd.leftCols(n) = ss.c;
  }
  if (!out.ad.allFinite() || !out.bd.allFinite() || !out.cd.allFinite()) {
    throw std::invalid_argument("ZohWithInputDelay: the discretised plant is not finite (period " +
                                std::to_string(period_s) + " s, delay " + std::to_string(delay_s) + " s)");
  }
  // Shift register: w_1 <- u, w_j <- w_{j−1}.
  if (regs >= 1) out.bd(w(1), 0) = 1.0;
  for (long j = 2; j <= static_cast<long>(regs); ++j) out.ad(w(j), w(j - 1)) = 1.0;
  // Feedthrough D acts on the command held at t = kT.
  if (frac) out.cd(0, w(m + 1)) += d;
  else if (m == 0) out.dd(0, 0) = d;
  else out.cd(0, w(m)) += d;
  return out;
}

DiscreteStateSpace DiscreteGain(double k, double dt_s) { return Empty(dt_s, k); }

DiscreteStateSpace DiscreteDelay(int samples, double dt_s) {
  if (samples < 0) throw std::invalid_argument("DiscreteDelay: samples must be >= 0, got " + std::to_string(samples));
  return ZohWithInputDelay(TransferFunction::Gain(1.0), dt_s, samples * dt_s);
}

DiscreteStateSpace Series(const DiscreteStateSpace& first, const DiscreteStateSpace& second) {
  SameDt(first, second, "Series");
  const Eigen::Index n1 = first.order(), n2 = second.order();
  DiscreteStateSpace s;
  s.dt_s = first.dt_s;
  s.ad = MatrixXd::Zero(n1 + n2, n1 + n2);
  s.ad.topLeftCorner(n1, n1) = first.ad;
  s.ad.bottomLeftCorner(n2, n1) = second.bd * first.cd;
  s.ad.bottomRightCorner(n2, n2) = second.ad;
  s.bd = MatrixXd::Zero(n1 + n2, 1);
  s.bd.topRows(n1) = first.bd;
  s.bd.bottomRows(n2) = second.bd * first.dd;
  s.cd = MatrixXd::Zero(1, n1 + n2);
  s.cd.leftCols(n1) = second.dd * first.cd;
  s.cd.rightCols(n2) = second.cd;
  s.dd = second.dd * first.dd;
  return s;
}

DiscreteStateSpace Parallel(const DiscreteStateSpace& a, const DiscreteStateSpace& b) {
  SameDt(a, b, "Parallel");
  const Eigen::Index n1 = a.order(), n2 = b.order();
  DiscreteStateSpace s;
  s.dt_s = a.dt_s;
  s.ad = MatrixXd::Zero(n1 + n2, n1 + n2);
  s.ad.topLeftCorner(n1, n1) = a.ad;
  s.ad.bottomRightCorner(n2, n2) = b.ad;
  s.bd = MatrixXd::Zero(n1 + n2, 1);
  s.bd.topRows(n1) = a.bd;
  s.bd.bottomRows(n2) = b.bd;
  s.cd = MatrixXd::Zero(1, n1 + n2);
  s.cd.leftCols(n1) = a.cd;
  s.cd.rightCols(n2) = b.cd;
  s.dd = a.dd + b.dd;
  return s;
}

DiscreteStateSpace Scaled(const DiscreteStateSpace& a, double k) {
  DiscreteStateSpace s = a;
  s.cd *= k;
  s.dd *= k;
  return s;
}

DiscreteController MakeDiscreteController(double kp, double ki, double period_s, int order, double omega_c_rad_s,
                                          const std::vector<TransferFunction>& g_n, const std::vector<double>& weights,
                                          DiscretizationMethod method, double prewarp_rad_s, FrobInputTiming timing) {
  if (g_n.size() != weights.size()) {
    throw std::invalid_argument("MakeDiscreteController: " + std::to_string(g_n.size()) + " models but " +
                                std::to_string(weights.size()) + " weights");
  }
  DiscreteController c;
  c.period_s = period_s;
  c.kp = kp;
  c.ki = ki;
  c.timing = timing;
  c.use_frob = order > 0;
  if (!c.use_frob) {
    c.q = DiscreteGain(0.0, period_s);
    c.qg = DiscreteGain(0.0, period_s);
    return c;
  }
  CheckFrobCutoff(omega_c_rad_s, period_s);
  const TransferFunction q = MakeFrobFilter(order, omega_c_rad_s);
  c.q = Discretize(q, period_s, method, prewarp_rad_s);
  c.qg = DiscreteGain(0.0, period_s);
  for (std::size_t i = 0; i < g_n.size(); ++i) {
    if (weights[i] == 0.0) continue;  // that model's states would be unreachable
    c.qg = Parallel(c.qg, Scaled(Discretize(q * g_n[i], period_s, method, prewarp_rad_s), weights[i]));
  }
  return c;
}

DiscreteLoopPoint EvaluateDiscreteLoop(const DiscreteLoop& loop, double omega_rad_s) {
  const DiscreteController& k = loop.controller;
  const Complex z = std::polar(1.0, omega_rad_s * k.period_s);
  const Complex p = loop.plant.Eval(z);
  const Complex qd = k.use_frob ? k.q.Eval(z) : Complex(0.0);
  const Complex qg = k.use_frob ? k.qg.Eval(z) * (k.a() + k.b() / z) : Complex(0.0);
  const Complex c = k.kp + k.ki * k.period_s / (z - 1.0);
  const Complex inner = 1.0 + c * qg;
  const Complex den = inner + c * (1.0 - qd) * p;
  DiscreteLoopPoint pt;
  pt.gyry = c * p / den;
  pt.acceptance = inner / den;
  pt.gny = -(1.0 - qd) * c * p / den;
  pt.l = c * (1.0 - qd) * p / inner;
  return pt;
}

DiscreteStateSpace DiscreteClosedLoop(const DiscreteLoop& loop) {
  const DiscreteStateSpace& p = loop.plant;
  const DiscreteController& k = loop.controller;
  SameDt(p, k.q, "DiscreteClosedLoop");
  SameDt(p, k.qg, "DiscreteClosedLoop");
  if (p.dd(0, 0) != 0.0) {
    throw std::invalid_argument("DiscreteClosedLoop: the plant must have no direct feedthrough (y_m[k] cannot depend "
                                "on u[k])");
  }
  const bool fr = k.use_frob;
  const Eigen::Index np = p.order(), nq = fr ? k.q.order() : 0, ng = fr ? k.qg.order() : 0;
  const Eigen::Index nw = fr ? 1 : 0, ni = k.ki != 0.0 ? 1 : 0;
  const Eigen::Index op = 0, oq = np, og = oq + nq, ow = og + ng, oi = ow + nw, n = oi + ni;
  const double a = fr ? k.a() : 0.0, b = fr ? k.b() : 0.0;
  const double dq = fr ? k.q.dd(0, 0) : 0.0, dg = fr ? k.qg.dd(0, 0) : 0.0;
  // e before the −D_qg·a·u term: e0 = r + (D_q − 1) C_p x_p + C_q x_q − C_qg x_qg − D_qg b w.
  MatrixXd e0 = MatrixXd::Zero(1, n);
  e0.block(0, op, 1, np) = (dq - 1.0) * p.cd;
  if (fr) {
    e0.block(0, oq, 1, nq) = k.q.cd;
    e0.block(0, og, 1, ng) = -k.qg.cd;
    e0(0, ow) = -dg * b;
  }
  const double den = 1.0 + k.kp * dg * a;
  if (std::abs(den) < 1e-12) throw std::invalid_argument("DiscreteClosedLoop: 1 + kp·D·a = 0, the loop is singular");
  MatrixXd ku = k.kp * e0;
  if (ni) ku(0, oi) += 1.0;
  ku /= den;
  const double ku_r = k.kp / den;
  const MatrixXd ke = e0 - dg * a * ku;
  const double ke_r = 1.0 - dg * a * ku_r;

  DiscreteStateSpace cl;
  cl.dt_s = p.dt_s;
  cl.ad = MatrixXd::Zero(n, n);
  cl.bd = MatrixXd::Zero(n, 1);
  cl.ad.block(op, op, np, np) = p.ad;
  cl.ad.block(op, 0, np, n) += p.bd * ku;
  cl.bd.block(op, 0, np, 1) = p.bd * ku_r;
  if (fr) {
    cl.ad.block(oq, oq, nq, nq) = k.q.ad;
    cl.ad.block(oq, op, nq, np) = k.q.bd * p.cd;
    cl.ad.block(og, og, ng, ng) = k.qg.ad;
    cl.ad.block(og, 0, ng, n) += a * k.qg.bd * ku;
    cl.ad.block(og, ow, ng, 1) += b * k.qg.bd;
    cl.bd.block(og, 0, ng, 1) = a * ku_r * k.qg.bd;
    cl.ad.block(ow, 0, 1, n) = ku;
    cl.bd(ow, 0) = ku_r;
  }
  if (ni) {
    cl.ad.block(oi, 0, 1, n) = k.ki * k.period_s * ke;
    cl.ad(oi, oi) += 1.0;
    cl.bd(oi, 0) = k.ki * k.period_s * ke_r;
  }
  cl.cd = MatrixXd::Zero(1, n);
  cl.cd.block(0, op, 1, np) = p.cd;
  cl.dd = MatrixXd::Zero(1, 1);
  return cl;
}

std::vector<std::complex<double>> DiscreteClosedLoopPoles(const DiscreteLoop& loop) {
  const DiscreteStateSpace cl = DiscreteClosedLoop(loop);
  std::vector<Complex> poles;
  if (cl.order() == 0) return poles;
  if (!cl.ad.allFinite()) throw std::runtime_error("DiscreteClosedLoopPoles: the closed loop is not finite");
  MatrixXd a = cl.ad;
  Balance(a);
  Eigen::EigenSolver<MatrixXd> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("DiscreteClosedLoopPoles: eigenvalue solver failed (order " + std::to_string(cl.order()) + ")");
  }
  for (Eigen::Index i = 0; i < cl.order(); ++i) poles.push_back(solver.eigenvalues()(i));
  return poles;
}

DiscreteStability CheckDiscreteStability(const DiscreteLoop& loop) {
  DiscreteStability s;
  for (const Complex& z : DiscreteClosedLoopPoles(loop)) s.max_abs_pole = std::max(s.max_abs_pole, std::abs(z));
  s.stable = s.max_abs_pole < 1.0;
  return s;
}

LoopMargins ComputeMargins(const std::vector<double>& omega_rad_s, const std::vector<std::complex<double>>& l) {
  if (l.size() != omega_rad_s.size() || l.size() < 2) {
    throw std::invalid_argument("ComputeMargins: need >= 2 samples and one per grid frequency");
  }
  const BodeData b = MakeBode(omega_rad_s, l);
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  LoopMargins m;
  m.crossover_rad_s = m.phase_margin_deg = m.delay_margin_s = kNan;
  m.phase_crossover_rad_s = m.gain_margin_db = kNan;
  auto lerp = [&](std::size_t i, double t, const std::vector<double>& v) { return v[i] + t * (v[i + 1] - v[i]); };
  auto log_w = [&](std::size_t i, double t) {
    return std::exp(std::log(omega_rad_s[i]) + t * (std::log(omega_rad_s[i + 1]) - std::log(omega_rad_s[i])));
  };
  for (std::size_t i = 0; i + 1 < l.size(); ++i) {
    if (!m.has_gain_crossover && b.mag_db[i] >= 0.0 && b.mag_db[i + 1] < 0.0) {
      const double t = b.mag_db[i] / (b.mag_db[i] - b.mag_db[i + 1]);
      m.has_gain_crossover = true;
      m.crossover_rad_s = log_w(i, t);
      double pm = 180.0 + lerp(i, t, b.phase_deg);
      pm = pm - 360.0 * std::floor((pm + 180.0) / 360.0);  // into [−180, 180)
      m.phase_margin_deg = pm;
      m.delay_margin_s = pm * std::numbers::pi / 180.0 / m.crossover_rad_s;
    }
    // Phase crossovers: (phase + 180)/360 passes an integer.
    const double k0 = std::floor((b.phase_deg[i] + 180.0) / 360.0);
    const double k1 = std::floor((b.phase_deg[i + 1] + 180.0) / 360.0);
    if (k0 != k1) {
      const double target = -180.0 + 360.0 * std::max(k0, k1);
      const double t = (target - b.phase_deg[i]) / (b.phase_deg[i + 1] - b.phase_deg[i]);
      const double gm = -lerp(i, t, b.mag_db);
      if (!m.has_phase_crossover || gm < m.gain_margin_db) {
        m.has_phase_crossover = true;
        m.gain_margin_db = gm;
        m.phase_crossover_rad_s = log_w(i, t);
      }
    }
  }
  return m;
}

namespace {
void CheckWeights(std::size_t n, const std::vector<double>& weights, const char* what) {
  if (n != weights.size() || n == 0) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(n) + " models but " +
                                std::to_string(weights.size()) + " weights");
  }
  bool any = false;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) {
      throw std::invalid_argument(std::string(what) + ": weights must be finite and >= 0, got " + std::to_string(w));
    }
    any = any || w > 0.0;
  }
  if (!any) throw std::invalid_argument(std::string(what) + ": at least one weight must be > 0");
}
}  // namespace

DiscreteStateSpace HppcDiscretePlant(const std::vector<DiscreteStateSpace>& plant_loops,
                                     const std::vector<double>& weights, int hop_samples) {
  CheckWeights(plant_loops.size(), weights, "HppcDiscretePlant");
  std::optional<DiscreteStateSpace> sum;
  for (std::size_t i = 0; i < plant_loops.size(); ++i) {
    if (weights[i] == 0.0) continue;
    const DiscreteStateSpace path =
        Scaled(Series(DiscreteDelay(hop_samples, plant_loops[i].dt_s), plant_loops[i]), weights[i]);
    sum = sum ? Parallel(*sum, path) : path;
  }
  return *sum;
}

TransferFunction WeightedSum(const std::vector<TransferFunction>& g, const std::vector<double>& weights) {
  CheckWeights(g.size(), weights, "WeightedSum");
  std::optional<TransferFunction> sum;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (weights[i] == 0.0) continue;
    const TransferFunction term = weights[i] * g[i];
    sum = sum ? *sum + term : term;
  }
  return *sum;
}

double LockstepLoopDelay(double base_step_s, double asset_period_s) {
  if (!(base_step_s > 0.0) || !(asset_period_s > 0.0)) {
    throw std::invalid_argument("LockstepLoopDelay: base step and asset period must be > 0");
  }
  const double hop = std::ceil(base_step_s / asset_period_s - 1e-9) * asset_period_s;
  return 3.0 * hop;
}

}  // namespace hpp
