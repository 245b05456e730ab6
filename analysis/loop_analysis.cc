#include "analysis/loop_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "core/control/param_check.h"
#include "core/lti/frob_filter.h"

namespace hpp {

double Db(double magnitude) { return std::max(20.0 * std::log10(magnitude), kDbFloor); }

namespace {

using Complex = std::complex<double>;

std::string Num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// Highest grid frequency up to which ok(i) held at every point (0 if it fails at the first).
template <class Ok>
double BandEdge(const std::vector<double>& omega, Ok ok) {
  double edge = 0.0;
  for (std::size_t i = 0; i < omega.size(); ++i) {
    if (!ok(i)) break;
    edge = omega[i];
  }
  return edge;
}

}  // namespace

TransferFunction FrobFilterOrNone(int order, double omega_c_rad_s) {
  if (order == 0) return TransferFunction(Polynomial(), Polynomial::Constant(1.0));
  return MakeFrobFilter(order, omega_c_rad_s);
}

LoopPoint EvaluateLoop(const PlantLoop& loop, const TransferFunction& q, double omega_rad_s) {
  const Complex g = loop.g.FreqResponse(omega_rad_s);
  const Complex gn = loop.g_n.FreqResponse(omega_rad_s);
  const Complex c = loop.c.FreqResponse(omega_rad_s);
  const Complex qv = q.FreqResponse(omega_rad_s);
  const Complex gpd = loop.g_pd.FreqResponse(omega_rad_s);
  const Complex den = 1.0 + qv * c * gn - qv * c * g + c * g;
  LoopPoint p;
  p.gyry = c * g / den;
  p.gpdy = gpd * (1.0 + qv * c * gn) / den;
  p.gny = -(1.0 - qv) * c * g / den;
  p.l = (1.0 - qv) * c * g / (1.0 + qv * c * gn);
  p.gpd = gpd;
  return p;
}

LoopResponse EvaluateLoop(const PlantLoop& loop, const TransferFunction& q, const std::vector<double>& omega_rad_s) {
  LoopResponse r;
  r.omega_rad_s = omega_rad_s;
  r.points.reserve(omega_rad_s.size());
  for (double w : omega_rad_s) r.points.push_back(EvaluateLoop(loop, q, w));
  return r;
}

Polynomial ClosedLoopCharacteristic(const PlantLoop& loop, const TransferFunction& q) {
  const Polynomial& gn = loop.g.num();
  const Polynomial& gd = loop.g.den();
  const Polynomial& hn = loop.g_n.num();
  const Polynomial& hd = loop.g_n.den();
  const Polynomial& cn = loop.c.num();
  const Polynomial& cd = loop.c.den();
  const Polynomial& qn = q.num();
  const Polynomial& qd = q.den();
  return gd * (qd * cd * hd + qn * cn * hn) + (qd - qn) * cn * gn * hd;
}

// Parlett-Reinsch balancing (loop_analysis.h).
Eigen::VectorXd Balance(Eigen::MatrixXd& a) {
  const Eigen::Index n = a.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  bool changed = true;
  for (int sweep = 0; changed && sweep < 100; ++sweep) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(a(j, i));
        r += std::abs(a(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double total = c + r;
      while (c < r / 2.0) {
        c *= 2.0;
        r /= 2.0;
        f *= 2.0;
      }
      while (c >= r * 2.0) {
        c /= 2.0;
        r *= 2.0;
        f /= 2.0;
      }
      if ((c + r) < 0.95 * total) {
        changed = true;
        a.row(i) /= f;
        a.col(i) *= f;
        d(i) *= f;
      }
    }
  }
  return d;
}


std::vector<std::complex<double>> ClosedLoopPoles(const PlantLoop& loop, const TransferFunction& q) {
  const StateSpace g = ToStateSpace(loop.g);
  const StateSpace h = ToStateSpace(loop.g_n);
  const StateSpace f = ToStateSpace(q);
  const StateSpace c = ToStateSpace(loop.c);
  if (g.d(0, 0) != 0.0 || h.d(0, 0) != 0.0 || f.d(0, 0) != 0.0) {
    throw std::invalid_argument("ClosedLoopPoles: G, G_n and Q must be strictly proper");
  }
  const Eigen::Index ng = g.order(), nh = h.order(), nq = f.order(), nc = c.order();
  const Eigen::Index n = ng + nh + nq + nc;
  const Eigen::Index og = 0, oh = ng, oq = ng + nh, oc = ng + nh + nq;
  // u = C_c x_C + D_c (−C_G x_G + C_Q x_Q)  as a row over the stacked state.
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(1, n);
  const double dc = c.d(0, 0);
  u.block(0, og, 1, ng) = -dc * g.c;
  u.block(0, oq, 1, nq) = dc * f.c;
  u.block(0, oc, 1, nc) = c.c;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a.block(og, og, ng, ng) = g.a;
  a.block(og, 0, ng, n) += g.b * u;
  a.block(oh, oh, nh, nh) = h.a;
  a.block(oh, 0, nh, n) += h.b * u;
  a.block(oq, og, nq, ng) = f.b * g.c;  // Q acts on y − G_n u
  a.block(oq, oh, nq, nh) = -f.b * h.c;
  a.block(oq, oq, nq, nq) = f.a;
  a.block(oc, og, nc, ng) = -c.b * g.c;  // e = −(y − ŷ) (reference 0)
  a.block(oc, oq, nc, nq) = c.b * f.c;
  a.block(oc, oc, nc, nc) = c.a;
  std::vector<std::complex<double>> poles;
  if (n == 0) return poles;
  Balance(a);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) throw std::runtime_error("ClosedLoopPoles: eigenvalue solver failed");
  for (Eigen::Index i = 0; i < n; ++i) poles.push_back(solver.eigenvalues()(i));
  return poles;
}

StabilityResult CheckClosedLoopStability(const PlantLoop& loop, const TransferFunction& q) {
  StabilityResult r;
  r.max_real_part = -std::numeric_limits<double>::infinity();
  for (const Complex& p : ClosedLoopPoles(loop, q)) r.max_real_part = std::max(r.max_real_part, p.real());
  r.stable = r.max_real_part < 0.0;
  return r;
}

FrobMerit MeasureMerit(const LoopResponse& r, int order, double accept_tol_db, double noise_max_db) {
  FrobMerit m;
  m.order = order;
  const auto& pts = r.points;
  m.acceptance_band_rad_s = BandEdge(r.omega_rad_s, [&](std::size_t i) {
    return std::abs(Db(std::abs(pts[i].gpdy / pts[i].gpd))) <= accept_tol_db;
  });
  m.noise_band_rad_s =
      BandEdge(r.omega_rad_s, [&](std::size_t i) { return Db(std::abs(pts[i].gny)) <= noise_max_db; });
  m.gny_peak_db = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double db = Db(std::abs(pts[i].gny));
    if (db > m.gny_peak_db) {
      m.gny_peak_db = db;
      m.gny_peak_rad_s = r.omega_rad_s[i];
    }
  }
  return m;
}

void Algorithm1Options::Validate() const {
  constexpr const char* kBlock = "Algorithm1Options";
  if (!(omega_c_rad_s > 0.0) || !std::isfinite(omega_c_rad_s)) {
    param_check::Fail(kBlock, "omega_c_rad_s", "finite and > 0", omega_c_rad_s);
  }
  if (tune_omega_c && !(omega_c_max_rad_s >= omega_c_rad_s)) {
    param_check::Fail(kBlock, "omega_c_max_rad_s", ">= omega_c_rad_s", omega_c_max_rad_s);
  }
  if (!(fr_band_rad_s > 0.0)) param_check::Fail(kBlock, "fr_band_rad_s", "> 0", fr_band_rad_s);
  if (!(noise_rad_s >= 0.0)) param_check::Fail(kBlock, "noise_rad_s", ">= 0", noise_rad_s);
  if (!(accept_tol_db > 0.0)) param_check::Fail(kBlock, "accept_tol_db", "> 0", accept_tol_db);
  if (!std::isfinite(noise_max_db)) param_check::Fail(kBlock, "noise_max_db", "finite", noise_max_db);
  if (max_order < kFrobMinOrder || max_order > kFrobMaxOrder) {
    param_check::Fail(kBlock, "max_order", "in [1, 5]", max_order);
  }
  if (omega_rad_s.size() < 2) {
    param_check::Fail(kBlock, "omega_rad_s.size()", ">= 2", static_cast<double>(omega_rad_s.size()));
  }
  for (std::size_t i = 0; i < omega_rad_s.size(); ++i) {
    if (!(omega_rad_s[i] > 0.0) || (i > 0 && !(omega_rad_s[i] > omega_rad_s[i - 1]))) {
      param_check::Fail(kBlock, "omega_rad_s", "positive and increasing", omega_rad_s[i]);
    }
  }
}

Algorithm1Result RunAlgorithm1(const PlantLoop& loop, const Algorithm1Options& o) {
  o.Validate();
  Algorithm1Result res;
  auto merit = [&](int n, double wc) {
    return MeasureMerit(EvaluateLoop(loop, FrobFilterOrNone(n, wc), o.omega_rad_s), n, o.accept_tol_db,
                        o.noise_max_db);
  };
  // Step 2.
  double wc = o.omega_c_rad_s;
  if (wc < o.noise_rad_s) {
    res.steps.push_back("step 2: omega_c " + Num(wc) + " rad/s raised to the noise frequency " + Num(o.noise_rad_s) +
                        " rad/s");
    wc = o.noise_rad_s;
  } else {
    res.steps.push_back("step 2: omega_c = " + Num(wc) + " rad/s (>= noise frequency " + Num(o.noise_rad_s) +
                        " rad/s)");
  }
  // Step 3.
  FrobMerit m1 = merit(1, wc);
  if (o.tune_omega_c) {
    while (m1.acceptance_band_rad_s < o.fr_band_rad_s && wc * 1.25 <= o.omega_c_max_rad_s) {
      wc *= 1.25;
      m1 = merit(1, wc);
    }
    res.steps.push_back("step 3: n = 1, omega_c tuned to " + Num(wc) + " rad/s: acceptance band " +
                        Num(m1.acceptance_band_rad_s) + " rad/s " +
                        (m1.acceptance_band_rad_s >= o.fr_band_rad_s ? "covers" : "does NOT cover (omega_c limit " +
                                                                                      Num(o.omega_c_max_rad_s) +
                                                                                      " rad/s reached)") +
                        " the frequency-response range " + Num(o.fr_band_rad_s) + " rad/s");
  } else {
    res.steps.push_back("step 3: omega_c kept fixed; n = 1 acceptance band " + Num(m1.acceptance_band_rad_s) +
                        " rad/s vs frequency-response range " + Num(o.fr_band_rad_s) + " rad/s");
  }
  res.omega_c_rad_s = wc;
  res.merits.push_back(m1);
  // Steps 4-8.
  int n = 1;
  while (true) {
    const FrobMerit now = res.merits.back();  // copy: push_back below may reallocate
    if (n >= o.max_order) {
      res.reason = "n = " + std::to_string(n) + ": reached the highest order allowed (" +
                   std::to_string(o.max_order) + "); acceptance band " + Num(now.acceptance_band_rad_s) +
                   " rad/s, noise band " + Num(now.noise_band_rad_s) + " rad/s";
      break;
    }
    const FrobMerit next = merit(n + 1, wc);
    res.merits.push_back(next);
    const bool acc_kept = next.acceptance_band_rad_s >= 0.99 * now.acceptance_band_rad_s;
    const bool noise_kept = next.noise_band_rad_s >= 0.99 * now.noise_band_rad_s;
    const bool acc_wider = next.acceptance_band_rad_s > 1.01 * now.acceptance_band_rad_s;
    const bool noise_wider = next.noise_band_rad_s > 1.01 * now.noise_band_rad_s;
    const std::string cmp = "acceptance band " + Num(now.acceptance_band_rad_s) + " -> " +
                            Num(next.acceptance_band_rad_s) + " rad/s, noise band " + Num(now.noise_band_rad_s) +
                            " -> " + Num(next.noise_band_rad_s) + " rad/s";
    if (acc_kept && noise_kept && (acc_wider || noise_wider)) {
      res.steps.push_back("step 4-6: n = " + std::to_string(n + 1) + " is better than n = " + std::to_string(n) +
                          " (" + cmp + "): repeat");
      ++n;
    } else {
      res.steps.push_back("step 7-8: n = " + std::to_string(n + 1) + " is not better than n = " + std::to_string(n) +
                          " (" + cmp + ")");
      std::string why;
      if (!acc_kept) why = "the acceptance band would shrink";
      else if (!noise_kept) why = "the noise band would shrink";
      else why = "neither band widens by more than 1 %";
      const double top = o.omega_rad_s.back();
      if (next.acceptance_band_rad_s >= top && next.noise_band_rad_s >= top) {
        why += " (both bands already cover the whole grid up to " + Num(top) + " rad/s: any n >= " +
               std::to_string(n) + " meets both criteria there)";
      }
      res.reason = "n = " + std::to_string(n) + ": going to n = " + std::to_string(n + 1) + " " + why + " (" + cmp + ")";
      break;
    }
  }
  res.order = n;
  return res;
}

double DelayBound(double omega_rad_s, double t1_s, double t2_s) {
  if (!(t1_s >= 0.0) || !(t2_s >= t1_s)) {
    throw std::invalid_argument("DelayBound: need 0 <= t1_s <= t2_s, got t1_s = " + Num(t1_s) +
                                ", t2_s = " + Num(t2_s));
  }
  const double w = std::abs(omega_rad_s);
  const double a = 0.5 * w * t1_s;
  const double b = 0.5 * w * t2_s;
  // |sin x| = 1 at x = π/2 + kπ: the first such point at or above a.
  const double half_pi = 0.5 * std::numbers::pi;
  const double k = std::ceil((a - half_pi) / std::numbers::pi);
  const double peak = half_pi + k * std::numbers::pi;
  if (peak <= b) return 2.0;
  return 2.0 * std::max(std::abs(std::sin(a)), std::abs(std::sin(b)));
}

std::vector<double> MultiplicativeBound(const std::vector<TransferFunction>& perturbed,
                                        const TransferFunction& nominal, const std::vector<double>& omega_rad_s) {
  std::vector<double> w(omega_rad_s.size(), 0.0);
  for (std::size_t i = 0; i < omega_rad_s.size(); ++i) {
    const Complex gn = nominal.FreqResponse(omega_rad_s[i]);
    for (const TransferFunction& gk : perturbed) {
      w[i] = std::max(w[i], std::abs(gk.FreqResponse(omega_rad_s[i]) / gn - 1.0));
    }
  }
  return w;
}

std::vector<double> MultiplicativeBound(const std::vector<std::vector<Complex>>& perturbed,
                                        const std::vector<Complex>& nominal) {
  std::vector<double> w(nominal.size(), 0.0);
  for (const std::vector<Complex>& gk : perturbed) {
    if (gk.size() != nominal.size()) {
      throw std::invalid_argument("MultiplicativeBound: perturbed response has " + std::to_string(gk.size()) +
                                  " samples, nominal " + std::to_string(nominal.size()));
    }
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = std::max(w[i], std::abs(gk[i] / nominal[i] - 1.0));
  }
  return w;
}

RobustCheck CheckRobustStability(const std::vector<double>& omega_rad_s, const std::vector<double>& w_abs,
                                 const std::vector<std::complex<double>>& l) {
  if (w_abs.size() != omega_rad_s.size() || l.size() != omega_rad_s.size()) {
    throw std::invalid_argument("CheckRobustStability: w_abs (" + std::to_string(w_abs.size()) + ") and l (" +
                                std::to_string(l.size()) + ") must have the grid's size " +
                                std::to_string(omega_rad_s.size()));
  }
  RobustCheck r;
  r.omega_rad_s = omega_rad_s;
  r.w_abs = w_abs;
  r.bound_abs.resize(l.size());
  r.min_margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < l.size(); ++i) {
    // |1 + 1/L| = |1 + L| / |L|; L = 0 exactly gives +inf (no loop: any perturbation is tolerated).
    r.bound_abs[i] = std::abs(l[i]) == 0.0 ? std::numeric_limits<double>::infinity() : std::abs(1.0 + 1.0 / l[i]);
    if (w_abs[i] > 0.0) {
      const double m = r.bound_abs[i] / w_abs[i];
      if (m < r.min_margin) {
        r.min_margin = m;
        r.omega_at_min_rad_s = omega_rad_s[i];
      }
    }
  }
  r.min_margin_db = Db(r.min_margin);
  r.pass = r.min_margin > 1.0;
  return r;
}

void WtDeltaOptions::Validate() const {
  constexpr const char* kBlock = "WtDeltaOptions";
  if (levels < 2 || levels > 5) param_check::Fail(kBlock, "levels", "in [2, 5]", levels);
  if (!(delta4_max_s > 0.001) || !(delta4_max_s <= 0.1)) {
    param_check::Fail(kBlock, "delta4_max_s", "in (0.001, 0.1]", delta4_max_s);
  }
}

std::vector<double> LinearLevels(double lo, double hi, int levels) {
  if (levels < 2) throw std::invalid_argument("LinearLevels: levels must be >= 2, got " + std::to_string(levels));
  std::vector<double> v(static_cast<std::size_t>(levels));
  for (int i = 0; i < levels; ++i) v[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / (levels - 1);
  return v;
}

std::vector<double> LogLevels(double lo, double hi, int levels) {
  if (!(lo > 0.0)) throw std::invalid_argument("LogLevels: lo must be > 0, got " + Num(lo));
  std::vector<double> v = LinearLevels(std::log(lo), std::log(hi), levels);
  for (double& x : v) x = std::exp(x);
  return v;
}

WtDeltaSets MakeWtDeltaSets(const WtDeltaOptions& o) {
  o.Validate();
  const WtConverterParams lo = WtConverterParams::LowerBound();
  const WtConverterParams hi = WtConverterParams::UpperBound();
  const std::vector<std::vector<double>> values = {
      LogLevels(lo.t_cc_msc_s, hi.t_cc_msc_s, o.levels),   LinearLevels(lo.kp_pc_msc, hi.kp_pc_msc, o.levels),
      LinearLevels(lo.ki_pc_msc, hi.ki_pc_msc, o.levels),  LogLevels(lo.t_cc_gsc_s, o.delta4_max_s, o.levels),
      LinearLevels(lo.kp_vc_gsc, hi.kp_vc_gsc, o.levels),  LinearLevels(lo.ki_vc_gsc, hi.ki_vc_gsc, o.levels)};
  WtDeltaSets out;
  auto keep = [&out](const WtConverterParams& p) {
    ++out.total;
    if (!WtConverter::DcLoopStable(p)) {
      ++out.unstable_excluded;
      return;
    }
    std::ostringstream os;
    os.precision(4);
    os << "d1=" << p.t_cc_msc_s << " d2=" << p.kp_pc_msc << " d3=" << p.ki_pc_msc << " d4=" << p.t_cc_gsc_s
       << " d5=" << p.kp_vc_gsc << " d6=" << p.ki_vc_gsc;
    out.sets.push_back(p);
    out.labels.push_back(os.str());
  };
  if (o.bounds_only) {
    WtConverterParams up = hi;
    up.t_cc_gsc_s = o.delta4_max_s;
    keep(lo);
    keep(up);
    return out;
  }
  std::vector<std::size_t> idx(6, 0);
  const std::size_t nl = static_cast<std::size_t>(o.levels);
  while (true) {
    WtConverterParams p;  // nominal except the six δ
    p.t_cc_msc_s = values[0][idx[0]];
    p.kp_pc_msc = values[1][idx[1]];
    p.ki_pc_msc = values[2][idx[2]];
    p.t_cc_gsc_s = values[3][idx[3]];
    p.kp_vc_gsc = values[4][idx[4]];
    p.ki_vc_gsc = values[5][idx[5]];
    keep(p);
    std::size_t k = 0;
    while (k < 6 && ++idx[k] == nl) idx[k++] = 0;
    if (k == 6) break;
  }
  return out;
}

}  // namespace hpp
