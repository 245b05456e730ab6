// hpp_analyze: frequency-domain design and robustness check of the FROB loops of a scenario
// (paper §III, SPEC §7; math in analysis/loop_analysis.h).
//
// For each analysed loop (plant controllers of the WPP, SPP, ESS; the HPPC over the plants'
// closed loops) the tool takes the PI gains, FROB settings and nominal models the nodes really
// use for the scenario (host/controller_config.h), then
//   1. runs Algorithm 1 (filter order n and ω_c, with the reason),
//   2. evaluates G_yry, G_Pdy, G_ny, L (eqs. 10-12, 20) for no FROB, the --orders and the
//      scenario's own filter, on a log grid, and checks the nominal closed-loop poles,
//   3. checks robust stability |W(jω)| < |1 + 1/L(jω)| for parameter uncertainty (M1) and a
//      delay T ∈ [T1, T2] (M2), and for M1 also the exact closed-loop poles of every sampled set.
// Models: the loop is analysed on the nominal model (G = G_n, the paper's design assumption).
//   WPP   G_n = C_A1·G_A,WT,red (MSC loop only, as in the nodes); M1 sets: the FULL converter
//         model (MSC + DC link + GSC) at the δ1..δ6 grid, so W1 also covers the model reduction.
//         The δ4 upper bound is 0.099 instead of the paper's 0.1 (0.1 puts the DC loop on its
//         stability boundary); mixed sets with δ4 >= δ5/δ6 are unstable converters and excluded.
//   SPP   G_n = C_A1·1/(T_i s + 1);  M1: T_i ∈ T_i,nom·[1 − spread, 1 + spread].
//   ESS   G_n = C_A1·1/(T_ord s + 1)·1/(T_i s + 1);  M1: both time constants on the same range.
//   HPPC  G = G_n = G_yry,ESS (the PI correction of the HPPC ends on the ESS, hpp_controller.h),
//         C = HPPC PI, FC path G_pd = G_Pdy,ESS with the ESS plant's own FROB; M1: the ESS
//         time-constant sets propagated through the ESS plant loop; M2: delay HPPC -> plant.
// Output (--out DIR, one sub-folder per loop): bode_gyry.csv, bode_gpdy.csv, bode_gny.csv,
// bode_l.csv, robust.csv, merits.csv; DIR/analysis.json; PNGs from analysis/plot_analysis.py.
// Exit status: 0 done (whatever the verdicts), 2 bad input or failure.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "analysis/loop_analysis.h"
#include "core/config/config_node.h"
#include "core/lti/frob_filter.h"
#include "core/lti/pi_tuning.h"
#include "core/plant_control/hpp_controller.h"
#include "core/plant_control/nominal_models.h"
#include "core/scenario/scenario.h"
#include "host/controller_config.h"

#ifndef HPP_SOURCE_DIR
#define HPP_SOURCE_DIR "."
#endif

namespace fs = std::filesystem;

namespace hpp {
namespace {

using Complex = std::complex<double>;
using nlohmann::json;

struct Options {
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::vector<std::string> plants{"wpp", "spp", "ess"};
  std::vector<int> orders{0, 1, 2, 3};
  std::optional<double> omega_c_rad_s;
  std::vector<double> delay_s{0.0, 2.0};
  double fmin_hz = 1e-3;
  double fmax_hz = 100.0;
  int points = 500;
  std::string out_dir = "analysis_out";
  bool no_plots = false;
  int max_order = 5;
  std::optional<double> fr_band_rad_s;  // default: 2π·(the loop's PI crossover)
  double noise_rad_s = 0.0;
  double accept_tol_db = 1.0;
  double noise_max_db = -20.0;
  int delta_levels = 3;
  std::string delta_sets = "grid";
  double delta4_max_s = 0.099;
  double tau_spread = 0.5;
};

// One loop to analyse.
struct Case {
  std::string name;
  std::string model;  // human description
  PlantLoop loop;
  double kp = 0.0, ki = 0.0;
  double period_s = 0.1;
  double crossover_hz = 0.25;
  int scenario_order = 3;
  double scenario_omega_c_rad_s = 20.0;
  std::string m1_description;
  int m1_total = 0, m1_excluded = 0;
  std::vector<std::vector<Complex>> perturbed;   // G_k(jω) on the grid
  std::vector<TransferFunction> perturbed_tf;    // G_k as TFs (exact pole check), may be empty
  std::vector<std::string> labels;               // one per perturbed set
  std::vector<Complex> m1_lo, m1_hi;             // M1 of the all-lower / all-upper sets (plots)
};

std::vector<Complex> Sample(const TransferFunction& g, const std::vector<double>& w) {
  std::vector<Complex> out;
  out.reserve(w.size());
  for (double x : w) out.push_back(g.FreqResponse(x));
  return out;
}

std::vector<Complex> RelativeError(const std::vector<Complex>& gk, const std::vector<Complex>& g) {
  std::vector<Complex> m(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) m[i] = gk[i] / g[i] - 1.0;
  return m;
}

std::string Fmt(double v, int prec = 4) {
  std::ostringstream os;
  os.precision(prec);
  os << v;
  return os.str();
}

NominalAssetParams NominalFor(const Scenario& sc, PlantId p) {
  NominalAssetParams nom;
  nom.setpoint_lag_s = sc.plant(p).assets.controller.setpoint_lag_s;
  return nom;
}

Case PlantCase(const Scenario& sc, PlantId id, const Options& o, const std::vector<double>& grid) {
  const PlantControllerParams pc = PlantControllerParamsFor(sc, id);
  const NominalAssetParams nom = NominalFor(sc, id);
  const AssetKind kind = AssetKindOf(id);
  Case c;
  c.name = id == PlantId::kWpp ? "wpp" : id == PlantId::kSpp ? "spp" : "ess";
  c.loop.g_n = pc.nominal_model;
  c.loop.g = pc.nominal_model;
  c.loop.g_pd = ReducedAssetModel(kind, nom);
  c.loop.c = MakePi(pc.kp, pc.ki);
  c.kp = pc.kp;
  c.ki = pc.ki;
  c.period_s = pc.period_s;
  c.crossover_hz = sc.plant(id).pi.crossover_hz;
  c.scenario_order = pc.frob_order;
  c.scenario_omega_c_rad_s = pc.frob_omega_c_rad_s;
  const TransferFunction lag = NominalSetpointLag(nom);
  const std::vector<Complex> gn = Sample(c.loop.g_n, grid);
  auto add = [&](const TransferFunction& gk, const std::string& label) {
    c.labels.push_back(label);
    c.perturbed_tf.push_back(gk);
    c.perturbed.push_back(Sample(gk, grid));
  };
  if (kind == AssetKind::kWt) {
    c.model = "G_n = C_A1 G_A,WT,red = 1/(" + Fmt(nom.setpoint_lag_s) + " s + 1) * (d2 s + d3)/(d1 s^2 + (1 + d2) s + d3)";
    WtDeltaOptions wo;
    wo.levels = o.delta_levels;
    wo.delta4_max_s = o.delta4_max_s;
    wo.bounds_only = o.delta_sets == "bounds";
    const WtDeltaSets sets = MakeWtDeltaSets(wo);
    for (std::size_t k = 0; k < sets.sets.size(); ++k) {
      add(lag * ToTransferFunction(WtConverter::TransferFunction(sets.sets[k])), sets.labels[k]);
    }
    c.m1_total = sets.total;
    c.m1_excluded = sets.unstable_excluded;
    c.m1_description = "full WT converter model at " + std::to_string(sets.total) + " delta1..delta6 sets (" +
                       (wo.bounds_only ? std::string("the paper's all-lower and all-upper systems")
                                       : std::to_string(o.delta_levels) + " levels each") +
                       ", delta4 upper bound " +
                       Fmt(o.delta4_max_s) + " s instead of 0.1: at 0.1 the DC loop is on its stability "
                       "boundary); " + std::to_string(sets.unstable_excluded) +
                       " sets with delta4 >= delta5/delta6 are unstable converters and excluded";
    WtConverterParams hi = WtConverterParams::UpperBound();
    hi.t_cc_gsc_s = o.delta4_max_s;
    c.m1_lo = RelativeError(Sample(lag * ToTransferFunction(WtConverter::TransferFunction(WtConverterParams::LowerBound())), grid), gn);
    c.m1_hi = RelativeError(Sample(lag * ToTransferFunction(WtConverter::TransferFunction(hi)), grid), gn);
  } else {
    const std::vector<double> f = LinearLevels(1.0 - o.tau_spread, 1.0 + o.tau_spread, o.delta_levels);
    auto model = [&](double k1, double k2) {
      NominalAssetParams p = nom;
      p.pv_current_time_constant_s *= k1;
      p.es_order_time_constant_s *= k1;
      p.es_current_time_constant_s *= k2;
      return NominalPlantModel(kind, p);
    };
    if (kind == AssetKind::kPv) {
      c.model = "G_n = C_A1 G_A,PV = 1/(" + Fmt(nom.setpoint_lag_s) + " s + 1) * 1/(" +
                Fmt(nom.pv_current_time_constant_s) + " s + 1)";
      for (double k : f) add(model(k, 1.0), "T_i x" + Fmt(k));
      c.m1_description = "PV current time constant T_i in " + Fmt(nom.pv_current_time_constant_s) + " s x [" +
                         Fmt(1.0 - o.tau_spread) + ", " + Fmt(1.0 + o.tau_spread) + "] (" +
                         std::to_string(f.size()) + " values)";
    } else {
      c.model = "G_n = C_A1 G_A,ES = 1/(" + Fmt(nom.setpoint_lag_s) + " s + 1) * 1/(" +
                Fmt(nom.es_order_time_constant_s) + " s + 1) * 1/(" + Fmt(nom.es_current_time_constant_s) +
                " s + 1)";
      for (double k1 : f) {
        for (double k2 : f) add(model(k1, k2), "T_ord x" + Fmt(k1) + " T_i x" + Fmt(k2));
      }
      c.m1_description = "ES time constants T_ord, T_i each in nominal x [" + Fmt(1.0 - o.tau_spread) + ", " +
                         Fmt(1.0 + o.tau_spread) + "] (" + std::to_string(f.size() * f.size()) + " sets)";
    }
    c.m1_total = static_cast<int>(c.perturbed.size());
    c.m1_lo = RelativeError(Sample(model(f.front(), f.front()), grid), gn);
    c.m1_hi = RelativeError(Sample(model(f.back(), f.back()), grid), gn);
  }
  return c;
}

Case HppcCase(const Scenario& sc, const Options& o, const std::vector<double>& grid) {
  const HppControllerParams hp = HppControllerParamsFor(sc);
  const Case ess = PlantCase(sc, PlantId::kEss, o, grid);
  const PlantControllerParams pc = PlantControllerParamsFor(sc, PlantId::kEss);
  const TransferFunction q_ess = FrobFilterOrNone(pc.frob_order, pc.frob_omega_c_rad_s);
  Case c;
  c.name = "hppc";
  c.model = "G = G_n = G_yry,ESS = C_p G_n,ESS/(1 + C_p G_n,ESS); FC path G_Pdy,ESS with the ESS FROB (n = " +
            std::to_string(pc.frob_order) + ", omega_c = " + Fmt(pc.frob_omega_c_rad_s) + " rad/s)";
  c.loop.g = hp.plant_models[static_cast<std::size_t>(PlantId::kEss)];
  c.loop.g_n = c.loop.g;
  // G_Pdy,ESS (G = G_n) = G_pd (1 + Q C G_n)/(1 + C G_n).
  const TransferFunction qcg = q_ess * ess.loop.c * ess.loop.g_n;
  c.loop.g_pd = ess.loop.g_pd * (TransferFunction::Gain(1.0) + qcg) *
                Feedback(TransferFunction::Gain(1.0), ess.loop.c * ess.loop.g_n);
  PiTuningResult tuned;
  if (hp.auto_tune) {
    tuned = TunedHppGains(c.loop.g_n, hp.tuning_targets);
    if (!tuned.feasible) throw std::invalid_argument("hpp.pi: " + tuned.message);
  }
  c.kp = hp.auto_tune ? tuned.kp : hp.kp;
  c.ki = hp.auto_tune ? tuned.ki : hp.ki;
  c.loop.c = MakePi(c.kp, c.ki);
  c.period_s = hp.period_s;
  c.crossover_hz = sc.hpp.pi.crossover_hz;
  c.scenario_order = hp.frob_order;
  c.scenario_omega_c_rad_s = hp.frob_omega_c_rad_s;
  // M1: the ESS plant's uncertain time constants seen through its closed loop (with its FROB).
  auto yry = [&](const TransferFunction& gk) {
    PlantLoop l = ess.loop;
    l.g = gk;
    std::vector<Complex> out;
    for (double w : grid) out.push_back(EvaluateLoop(l, q_ess, w).gyry);
    return out;
  };
  const std::vector<Complex> g0 = Sample(c.loop.g, grid);
  for (const TransferFunction& gk : ess.perturbed_tf) c.perturbed.push_back(yry(gk));
  c.labels = ess.labels;
  c.m1_total = static_cast<int>(c.perturbed.size());
  c.m1_description = "ESS plant closed loop G_yry,ESS with " + ess.m1_description;
  NominalAssetParams lo = NominalFor(sc, PlantId::kEss), hi = lo;
  lo.es_order_time_constant_s *= 1.0 - o.tau_spread;
  lo.es_current_time_constant_s *= 1.0 - o.tau_spread;
  hi.es_order_time_constant_s *= 1.0 + o.tau_spread;
  hi.es_current_time_constant_s *= 1.0 + o.tau_spread;
  c.m1_lo = RelativeError(yry(NominalPlantModel(AssetKind::kEs, lo)), g0);
  c.m1_hi = RelativeError(yry(NominalPlantModel(AssetKind::kEs, hi)), g0);
  return c;
}

struct Variant {
  std::string label;
  int order = 0;
  double omega_c_rad_s = 0.0;
};

std::string Label(int n) { return n == 0 ? "none" : "n" + std::to_string(n); }

std::ofstream OpenCsv(const fs::path& p) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error("cannot write " + p.string());
  f.precision(10);
  return f;
}

// Analyse one case; prints the summary, writes its folder, returns its JSON.
json Analyse(const Case& c, const Options& o, const std::vector<double>& grid, const fs::path& dir) {
  fs::create_directories(dir);
  const double nyquist = std::numbers::pi / c.period_s;
  std::printf("\n== %s ==\n  model: %s\n  PI: kp = %.6g, ki = %.6g 1/s (target crossover %.4g Hz); period %.4g s "
              "(pi/T_s = %.4g rad/s)\n",
              c.name.c_str(), c.model.c_str(), c.kp, c.ki, c.crossover_hz, c.period_s, nyquist);
  std::printf("  scenario FROB: n = %d, omega_c = %.4g rad/s\n", c.scenario_order, c.scenario_omega_c_rad_s);

  // Algorithm 1.
  Algorithm1Options ao;
  ao.omega_c_rad_s = o.omega_c_rad_s.value_or(c.scenario_omega_c_rad_s);
  ao.tune_omega_c = !o.omega_c_rad_s.has_value();
  ao.omega_c_max_rad_s = std::max(0.9 * nyquist, ao.omega_c_rad_s);
  ao.fr_band_rad_s = o.fr_band_rad_s.value_or(2.0 * std::numbers::pi * c.crossover_hz);
  ao.noise_rad_s = o.noise_rad_s;
  ao.accept_tol_db = o.accept_tol_db;
  ao.noise_max_db = o.noise_max_db;
  ao.max_order = o.max_order;
  ao.omega_rad_s = grid;
  const Algorithm1Result a1 = RunAlgorithm1(c.loop, ao);
  std::printf("  Algorithm 1 (acceptance: |G_Pdy/(C_A2 G_A)| within +-%.3g dB; noise: |G_ny| <= %.3g dB; "
              "frequency-response range %.4g rad/s):\n",
              o.accept_tol_db, o.noise_max_db, ao.fr_band_rad_s);
  for (const std::string& s : a1.steps) std::printf("    %s\n", s.c_str());
  std::printf("    -> choice n = %d, omega_c = %.4g rad/s. Reason: %s\n", a1.order, a1.omega_c_rad_s, a1.reason.c_str());
  if (a1.omega_c_rad_s >= nyquist) {
    std::printf("    WARNING: omega_c >= pi/T_s: the discretised filter cannot realise it\n");
  }
  {
    std::ofstream f = OpenCsv(dir / "merits.csv");
    f << "order,omega_c_rad_s,acceptance_band_rad_s,noise_band_rad_s,gny_peak_db,gny_peak_rad_s\n";
    for (const FrobMerit& m : a1.merits) {
      f << m.order << "," << a1.omega_c_rad_s << "," << m.acceptance_band_rad_s << "," << m.noise_band_rad_s << ","
        << m.gny_peak_db << "," << m.gny_peak_rad_s << "\n";
    }
  }

  // Variants: the requested orders at the chosen ω_c, the Algorithm 1 choice, the scenario's filter.
  std::set<int> orders(o.orders.begin(), o.orders.end());
  orders.insert(a1.order);
  std::vector<Variant> vars;
  for (int n : orders) vars.push_back({Label(n), n, a1.omega_c_rad_s});
  vars.push_back({"scenario", c.scenario_order, c.scenario_omega_c_rad_s});

  std::vector<LoopResponse> resp;
  for (const Variant& v : vars) resp.push_back(EvaluateLoop(c.loop, FrobFilterOrNone(v.order, v.omega_c_rad_s), grid));

  // Bode CSVs.
  auto bode_csv = [&](const std::string& file, const std::string& key, auto pick, bool with_gpd) {
    std::ofstream f = OpenCsv(dir / file);
    std::vector<BodeData> b;
    for (const LoopResponse& r : resp) {
      std::vector<Complex> h;
      for (const LoopPoint& p : r.points) h.push_back(pick(p));
      b.push_back(MakeBode(grid, h));
    }
    BodeData ref;
    if (with_gpd) {
      std::vector<Complex> h;
      for (const LoopPoint& p : resp.front().points) h.push_back(p.gpd);
      ref = MakeBode(grid, h);
    }
    f << "omega_rad_s,f_hz";
    if (with_gpd) f << ",gpd_mag_db,gpd_phase_deg";
    for (const Variant& v : vars) f << "," << key << "_mag_db_" << v.label << "," << key << "_phase_deg_" << v.label;
    f << "\n";
    for (std::size_t i = 0; i < grid.size(); ++i) {
      f << grid[i] << "," << grid[i] / (2.0 * std::numbers::pi);
      if (with_gpd) f << "," << std::max(ref.mag_db[i], -400.0) << "," << ref.phase_deg[i];
      for (const BodeData& d : b) f << "," << std::max(d.mag_db[i], -400.0) << "," << d.phase_deg[i];
      f << "\n";
    }
  };
  bode_csv("bode_gyry.csv", "gyry", [](const LoopPoint& p) { return p.gyry; }, false);
  bode_csv("bode_gpdy.csv", "gpdy", [](const LoopPoint& p) { return p.gpdy; }, true);
  bode_csv("bode_gny.csv", "gny", [](const LoopPoint& p) { return p.gny; }, false);
  bode_csv("bode_l.csv", "l", [](const LoopPoint& p) { return p.l; }, false);

  // Robust stability.
  const std::vector<double> w1 = MultiplicativeBound(c.perturbed, Sample(c.loop.g, grid));
  std::vector<double> w2(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) w2[i] = DelayBound(grid[i], o.delay_s[0], o.delay_s[1]);
  std::printf("  M1: %s\n  M2: delay T in [%.4g, %.4g] s\n", c.m1_description.c_str(), o.delay_s[0], o.delay_s[1]);
  std::printf("  %-9s %5s %8s | %-9s | %-28s | %-28s | %s\n", "filter", "n", "omega_c", "nominal", "M1 margin (min |1+1/L|/|W1|)",
              "M2 margin (min |1+1/L|/|W2|)", "M1 exact poles");
  json jvars = json::array();
  std::vector<std::string> notes;
  std::vector<std::vector<double>> bounds;
  for (std::size_t vi = 0; vi < vars.size(); ++vi) {
    const Variant& v = vars[vi];
    const TransferFunction q = FrobFilterOrNone(v.order, v.omega_c_rad_s);
    std::vector<Complex> l;
    for (const LoopPoint& p : resp[vi].points) l.push_back(p.l);
    const StabilityResult st = CheckClosedLoopStability(c.loop, q);
    const RobustCheck r1 = CheckRobustStability(grid, w1, l);
    const RobustCheck r2 = CheckRobustStability(grid, w2, l);
    bounds.push_back(r1.bound_abs);
    int exact_stable = 0;
    double exact_max_re = -1e300;
    std::vector<std::string> unstable_sets;
    for (std::size_t k = 0; k < c.perturbed_tf.size(); ++k) {
      PlantLoop pl = c.loop;
      pl.g = c.perturbed_tf[k];
      const StabilityResult s = CheckClosedLoopStability(pl, q);
      exact_stable += s.stable ? 1 : 0;
      exact_max_re = std::max(exact_max_re, s.max_real_part);
      if (!s.stable) unstable_sets.push_back(c.labels[k]);
    }
    // The set with the largest |M1| where the M1 margin is smallest.
    std::string worst_set;
    if (!c.perturbed.empty() && std::isfinite(r1.min_margin)) {
      const std::size_t i = static_cast<std::size_t>(
          std::lower_bound(grid.begin(), grid.end(), r1.omega_at_min_rad_s) - grid.begin());
      const std::vector<Complex> g0 = Sample(c.loop.g, {grid[i]});
      double best = -1.0;
      for (std::size_t k = 0; k < c.perturbed.size(); ++k) {
        const double m = std::abs(c.perturbed[k][i] / g0[0] - 1.0);
        if (m > best) {
          best = m;
          worst_set = c.labels[k];
        }
      }
    }
    notes.push_back("    " + v.label + ": M1 worst set at " + Fmt(r1.omega_at_min_rad_s) + " rad/s: " + worst_set +
                    (unstable_sets.empty() ? std::string()
                                           : "; exact poles unstable for " + std::to_string(unstable_sets.size()) +
                                                 " sets, e.g. " + unstable_sets.front()));
    const std::string exact = c.perturbed_tf.empty()
                                  ? std::string("n/a")
                                  : std::to_string(exact_stable) + "/" + std::to_string(c.perturbed_tf.size()) +
                                        " stable (max Re " + Fmt(exact_max_re, 3) + ")";
    auto cell = [](const RobustCheck& r) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%8.2f dB @ %-8.3g %s", r.min_margin_db, r.omega_at_min_rad_s,
                    r.pass ? "PASS" : "FAIL");
      return std::string(buf);
    };
    std::printf("  %-9s %5d %8.4g | %-9s | %-28s | %-28s | %s\n", v.label.c_str(), v.order, v.omega_c_rad_s,
                st.stable ? "stable" : "UNSTABLE", cell(r1).c_str(), cell(r2).c_str(), exact.c_str());
    auto jr = [](const RobustCheck& r) {
      return json{{"min_margin", std::isfinite(r.min_margin) ? json(r.min_margin) : json("inf")},
                  {"min_margin_db", std::isfinite(r.min_margin_db) ? json(r.min_margin_db) : json("inf")},
                  {"omega_at_min_rad_s", r.omega_at_min_rad_s},
                  {"pass", r.pass}};
    };
    jvars.push_back({{"label", v.label},
                     {"order", v.order},
                     {"omega_c_rad_s", v.omega_c_rad_s},
                     {"nominal_stable", st.stable},
                     {"nominal_max_real_part", st.max_real_part},
                     {"m1", jr(r1)},
                     {"m2", jr(r2)},
                     {"m1_exact_sets_stable", exact_stable},
                     {"m1_worst_set", worst_set},
                     {"m1_unstable_sets", unstable_sets},
                     {"m1_exact_sets", c.perturbed_tf.size()}});
  }
  for (const std::string& n : notes) std::printf("%s\n", n.c_str());
  {
    std::ofstream f = OpenCsv(dir / "robust.csv");
    f << "omega_rad_s,f_hz,w1_mag_db,w2_mag_db,m1_lower_mag_db,m1_upper_mag_db,m2_t2_mag_db";
    for (const Variant& v : vars) f << ",one_plus_inv_l_mag_db_" << v.label;
    f << "\n";
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const double m2 = std::abs(std::exp(Complex(0.0, -grid[i] * o.delay_s[1])) - 1.0);
      f << grid[i] << "," << grid[i] / (2.0 * std::numbers::pi) << "," << Db(w1[i]) << "," << Db(w2[i]) << ","
        << Db(std::abs(c.m1_lo[i])) << "," << Db(std::abs(c.m1_hi[i])) << "," << Db(m2);
      for (const std::vector<double>& b : bounds) f << "," << (std::isfinite(b[i]) ? Db(b[i]) : 400.0);
      f << "\n";
    }
  }
  json merits = json::array();
  for (const FrobMerit& m : a1.merits) {
    merits.push_back({{"order", m.order},
                      {"acceptance_band_rad_s", m.acceptance_band_rad_s},
                      {"noise_band_rad_s", m.noise_band_rad_s},
                      {"gny_peak_db", m.gny_peak_db},
                      {"gny_peak_rad_s", m.gny_peak_rad_s}});
  }
  return {{"name", c.name},
          {"model", c.model},
          {"pi", {{"kp", c.kp}, {"ki", c.ki}, {"crossover_hz", c.crossover_hz}}},
          {"period_s", c.period_s},
          {"scenario_frob", {{"order", c.scenario_order}, {"omega_c_rad_s", c.scenario_omega_c_rad_s}}},
          {"algorithm1",
           {{"order", a1.order},
            {"omega_c_rad_s", a1.omega_c_rad_s},
            {"reason", a1.reason},
            {"steps", a1.steps},
            {"fr_band_rad_s", ao.fr_band_rad_s},
            {"merits", merits}}},
          {"m1", {{"description", c.m1_description}, {"sets", c.m1_total}, {"excluded_unstable", c.m1_excluded}}},
          {"m2", {{"t1_s", o.delay_s[0]}, {"t2_s", o.delay_s[1]}}},
          {"variants", jvars}};
}

void RunPlots(const std::string& out_dir) {
  const std::string script = std::string(HPP_SOURCE_DIR) + "/analysis/plot_analysis.py";
  if (!fs::exists("/usr/bin/python3") || !fs::exists(script)) {
    std::fprintf(stderr, "hpp_analyze: plots skipped (/usr/bin/python3 or %s missing)\n", script.c_str());
    return;
  }
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out_dir + "' > '" + out_dir + "/plots.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "hpp_analyze: plotting failed, see %s/plots.log\n", out_dir.c_str());
  } else {
    std::printf("\nplots: %s/<loop>/fig14_bode.png, fig19_robust.png\n", out_dir.c_str());
  }
}

}  // namespace
}  // namespace hpp

int main(int argc, char** argv) {
  CLI::App app{"Frequency-domain FROB design and robustness analysis of a scenario's control loops (paper §III): "
               "G_yry, G_Pdy, G_ny, L (eqs. 10-12, 20), Algorithm 1 (filter order n and omega_c, with the reason) "
               "and robust stability |W(jw)| < |1 + 1/L(jw)| for parameter uncertainty (M1) and delay (M2). "
               "Writes CSV, analysis.json and PNG plots to --out.",
               "hpp_analyze"};
  hpp::Options o;
  std::string plant = "all";
  app.add_option("scenario", o.scenario_path, "scenario YAML (launch/*.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--set", o.overrides, "override a scenario value, key.path=value (repeatable), as in hpp_launch");
  app.add_option("--plant", plant,
                 "loop to analyse: wpp, spp, ess (plant controllers), hppc (HPP controller over the plants' "
                 "closed loops) or all (= wpp, spp, ess, hppc)")
      ->check(CLI::IsMember({"wpp", "spp", "ess", "hppc", "all"}))
      ->capture_default_str();
  app.add_option("--orders", o.orders, "FROB filter orders to evaluate, 0 = no FROB (comma separated, 0..5)")
      ->delimiter(',')
      ->check(CLI::Range(0, 5))
      ->capture_default_str();
  app.add_option("--omega-c", o.omega_c_rad_s,
                 "FROB cut-off omega_c [rad/s], fixed (default: the scenario's value, fine-tuned by Algorithm 1 "
                 "step 3 up to 0.9 pi/T_s if the n = 1 acceptance band misses the frequency-response range)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-order", o.max_order, "highest filter order Algorithm 1 may choose (1..5)")
      ->check(CLI::Range(1, 5))
      ->capture_default_str();
  app.add_option("--fr-band", o.fr_band_rad_s,
                 "frequency range of the frequency response [rad/s] that G_Pdy must accept (Algorithm 1 step 3; "
                 "default 2 pi x the loop's PI crossover)")
      ->check(CLI::PositiveNumber);
  app.add_option("--noise", o.noise_rad_s, "frequency of measurement noise [rad/s]; omega_c is kept >= it (0 = none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--accept-tol-db", o.accept_tol_db, "acceptance: |G_Pdy/(C_A2 G_A)| within +- this [dB]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--noise-max-db", o.noise_max_db, "noise attenuation: |G_ny| at most this [dB]")->capture_default_str();
  app.add_option("--delay", o.delay_s, "delay range T1,T2 [s] between the controller and its plants (M2)")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  app.add_option("--delta-levels", o.delta_levels,
                 "M1 sampling: values per uncertain parameter between its bounds (2 = corners only, 2..5)")
      ->check(CLI::Range(2, 5))
      ->capture_default_str();
  app.add_option("--delta-sets", o.delta_sets,
                 "M1 sets of the WT: grid (--delta-levels values per delta, all combinations) or bounds (the "
                 "paper's two systems: every delta at its lower / upper bound)")
      ->check(CLI::IsMember({"grid", "bounds"}))
      ->capture_default_str();
  app.add_option("--delta4-max", o.delta4_max_s,
                 "upper bound used for the WT delta4 = T_cc,GSC [s] (paper 0.1 = DC-loop stability boundary)")
      ->check(CLI::Range(0.0011, 0.1))
      ->capture_default_str();
  app.add_option("--tau-spread", o.tau_spread, "M1 for PV/ES: time constants in nominal x [1 - x, 1 + x] (0 < x < 1)")
      ->check(CLI::Range(0.01, 0.99))
      ->capture_default_str();
  app.add_option("--fmin", o.fmin_hz, "lowest grid frequency [Hz]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--fmax", o.fmax_hz, "highest grid frequency [Hz]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--points", o.points, "log-spaced grid points (20..100000)")
      ->check(CLI::Range(20, 100000))
      ->capture_default_str();
  app.add_option("--out", o.out_dir, "output folder (created)")->capture_default_str();
  app.add_flag("--no-plots", o.no_plots, "do not draw the PNG plots (plot_analysis.py)");
  CLI11_PARSE(app, argc, argv);

  try {
    if (!(o.fmin_hz < o.fmax_hz)) {
      throw std::invalid_argument("--fmin must be below --fmax, got " + hpp::Fmt(o.fmin_hz) + " >= " + hpp::Fmt(o.fmax_hz));
    }
    if (o.delay_s.size() != 2 || !(o.delay_s[0] >= 0.0) || !(o.delay_s[1] >= o.delay_s[0])) {
      throw std::invalid_argument("--delay needs T1,T2 with 0 <= T1 <= T2");
    }
    std::vector<std::string> loops = plant == "all" ? std::vector<std::string>{"wpp", "spp", "ess", "hppc"}
                                                    : std::vector<std::string>{plant};
    const hpp::Scenario sc = hpp::LoadScenario(o.scenario_path, o.overrides);
    const std::vector<double> grid =
        hpp::LogSpace(2.0 * std::numbers::pi * o.fmin_hz, 2.0 * std::numbers::pi * o.fmax_hz, o.points);
    std::printf("hpp_analyze: scenario %s (%s), grid %.3g..%.3g Hz, %d points\n", sc.name.c_str(), o.scenario_path.c_str(),
                o.fmin_hz, o.fmax_hz, o.points);
    fs::create_directories(o.out_dir);
    nlohmann::json cases = nlohmann::json::array();
    for (const std::string& name : loops) {
      hpp::Case c;
      if (name == "hppc") {
        c = HppcCase(sc, o, grid);
      } else {
        c = PlantCase(sc, name == "wpp" ? hpp::PlantId::kWpp : name == "spp" ? hpp::PlantId::kSpp : hpp::PlantId::kEss,
                      o, grid);
      }
      cases.push_back(Analyse(c, o, grid, fs::path(o.out_dir) / name));
    }
    nlohmann::json root = {{"scenario", sc.name},
                 {"scenario_path", o.scenario_path},
                 {"overrides", o.overrides},
                 {"grid", {{"fmin_hz", o.fmin_hz}, {"fmax_hz", o.fmax_hz}, {"points", o.points}}},
                 {"delta4_max_s", o.delta4_max_s},
                 {"note", "WT delta4 upper bound taken as delta4_max_s (< 0.1): at 0.1 the DC-voltage loop is on "
                          "its stability boundary"},
                 {"loops", cases}};
    std::ofstream jf(fs::path(o.out_dir) / "analysis.json");
    if (!jf) throw std::runtime_error("cannot write " + o.out_dir + "/analysis.json");
    jf << root.dump(2) << "\n";
    std::printf("\nwritten: %s/analysis.json and %s/<loop>/{bode_gyry,bode_gpdy,bode_gny,bode_l,robust,merits}.csv\n",
                o.out_dir.c_str(), o.out_dir.c_str());
    if (!o.no_plots) hpp::RunPlots(o.out_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpp_analyze: %s\n", e.what());
    return 2;
  }
  return 0;
}
