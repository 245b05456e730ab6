// hpp_analyze: frequency-domain design and robustness check of the FROB loops of a scenario
// (paper §III, SPEC §7; math in analysis/loop_analysis.h).
//
// For each analysed loop (plant controllers of the WPP, SPP, ESS; the HPPC over the plants'
// closed loops) the tool takes the PI gains, FROB settings and nominal models the nodes really
// use for the scenario (core/scenario/controller_config.h), then
//   1. runs Algorithm 1 (filter order n and ω_c, with the reason),
//   2. evaluates G_yry, G_Pdy, G_ny, L (eqs. 10-12, 20) for no FROB, the --orders and the
//      scenario's own filter, on a log grid, and checks the nominal closed-loop poles,
//   3. checks robust stability |W(jω)| < |1 + 1/L(jω)| for parameter uncertainty (M1) and a
//      delay T ∈ [T1, T2] (M2), and for M1 also the exact closed-loop poles of every sampled set,
//   4. repeats 2-3 for the sampled-data loop as the nodes run it (discrete_loop.h: Tustin FROB,
//      forward-Euler PI, ZOH plant with the lockstep loop delay, --loop-delay), with the margins,
//      max|z|, the critical extra command delay, and a DISAGREE line per differing verdict.
// Models: the loop is analysed on the nominal model (G = G_n, the paper's design assumption).
//   WPP   G_n = C_A1·G_A,WT,red (MSC loop only, as in the nodes); M1 sets: the FULL converter
//         model (MSC + DC link + GSC) at the δ1..δ6 grid, so W1 also covers the model reduction.
//         The δ4 upper bound is 0.099 instead of the paper's 0.1 (0.1 puts the DC loop on its
//         stability boundary); mixed sets with δ4 >= δ5/δ6 are unstable converters and excluded.
//   SPP   G_n = C_A1·1/(T_i s + 1);  M1: T_i ∈ T_i,nom·[1 − spread, 1 + spread].
//   ESS   G_n = C_A1·1/(T_ord s + 1)·1/(T_i s + 1);  M1: both time constants on the same range.
//   HPPC  MISO (eq. 20): G = G_n = Σ_i d_i G_yry,i with the dispatch weights d (--hppc-dispatch,
//         default (0, 0, 1): the PI correction of the HPPC ends on the ESS, hpp_controller.h),
//         C = HPPC PI (tuned on G_yry,ESS as the node does), FC path G_pd = G_Pdy,ESS with the
//         ESS plant's own FROB; M1: each weighted plant's sets through its plant loop, one plant
//         at a time; M2: delay HPPC -> plant. Sampled: Σ_i d_i z^-1 T_i(z), T_i the plant's
//         discrete loop.
// Output (--out DIR, one sub-folder per loop): bode_gyry.csv, bode_gpdy.csv, bode_gny.csv,
// bode_l.csv, robust.csv, merits.csv, bode_discrete.csv; DIR/analysis.json; PNGs from
// analysis/plot_analysis.py.
// Exit status: 0 done (whatever the verdicts), 2 bad input or failure.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "analysis/discrete_loop.h"
#include "analysis/loop_analysis.h"
#include "core/config/config_node.h"
#include "core/lti/frob_filter.h"
#include "core/lti/pi_tuning.h"
#include "core/plant_control/hpp_controller.h"
#include "core/plant_control/nominal_models.h"
#include "core/scenario/scenario.h"
#include "core/scenario/controller_config.h"
#include "launch/process_supervisor.h"

#include <fmt/format.h>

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
  std::optional<double> loop_delay_s;         // plant loop delay τ (default: LockstepLoopDelay)
  std::vector<double> hppc_dispatch{0.0, 0.0, 1.0};  // d_WPP, d_SPP, d_ESS of the HPPC's PI correction
  double delay_scan_max_s = 10.0;             // critical-delay scan of the discrete loops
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
  std::optional<TransferFunction> lo_tf, hi_tf;  // the all-lower / all-upper plants (PlantCase)
  // Sampled-data loop as implemented (discrete_loop.h).
  std::vector<TransferFunction> frob_models;     // the controller's FROB models G_n,i
  std::vector<double> frob_weights;              // and the weights of their inputs
  DiscretizationMethod frob_method = DiscretizationMethod::kTustin;
  double frob_prewarp_rad_s = 0.0;
  FrobInputTiming frob_timing = FrobInputTiming::kHeldAverage;
  std::string discrete_model;                    // human description
  std::string discrete_unavailable;              // non-empty: why there is no discrete analysis
  double delay_step_s = 0.1;                     // critical-delay scan step
  // Discrete plant with an extra delay (s) on the controller's command path.
  std::function<DiscreteStateSpace(double)> discrete_plant;
  // The M1 sets as discrete plants (ZOH of G_k with the loop delay; HPPC: the plants' discrete
  // loops with the perturbed plant), one per perturbed[k]; empty: M1 uses the continuous W1.
  std::vector<DiscreteStateSpace> discrete_perturbed;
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

double PlantLoopDelay(const Scenario& sc, const Options& o) {
  return o.loop_delay_s.value_or(LockstepLoopDelay(sc.timing.base_step.seconds(), sc.timing.asset_period.seconds()));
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
  c.frob_models = {pc.nominal_model};
  c.frob_weights = {1.0};
  c.frob_method = pc.frob_method;
  c.frob_prewarp_rad_s = pc.frob_prewarp_rad_s;
  c.frob_timing = pc.frob_input_timing;
  const double tau = PlantLoopDelay(sc, o);
  c.discrete_model = "ZOH plant G with loop delay " + Fmt(tau) + " s" +
                     (o.loop_delay_s ? std::string(" (--loop-delay)")
                                     : std::string(" (lockstep: command, asset->grid and meter->plant hops of " +
                                                   Fmt(tau / 3.0) + " s)")) +
                     ", PI forward Euler, FROB " + ToString(pc.frob_method) + " with v = " +
                     (pc.frob_input_timing == FrobInputTiming::kHeldAverage ? "(u[k] + u[k-1])/2" : "u[k-1]");
  c.delay_step_s = c.period_s;
  c.discrete_plant = [g = c.loop.g, t = c.period_s, tau](double extra) { return ZohWithInputDelay(g, t, tau + extra); };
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
    c.lo_tf = lag * ToTransferFunction(WtConverter::TransferFunction(WtConverterParams::LowerBound()));
    c.hi_tf = lag * ToTransferFunction(WtConverter::TransferFunction(hi));
    c.m1_lo = RelativeError(Sample(*c.lo_tf, grid), gn);
    c.m1_hi = RelativeError(Sample(*c.hi_tf, grid), gn);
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
    c.lo_tf = model(f.front(), f.front());
    c.hi_tf = model(f.back(), f.back());
    c.m1_lo = RelativeError(Sample(*c.lo_tf, grid), gn);
    c.m1_hi = RelativeError(Sample(*c.hi_tf, grid), gn);
  }
  for (const TransferFunction& gk : c.perturbed_tf) c.discrete_perturbed.push_back(ZohWithInputDelay(gk, c.period_s, tau));
  return c;
}

// Plant i's loop r_i -> y_m,i in discrete time as the HPPC sees it: the scenario's strategy and
// FROB on the nominal plant (G = G_n), loop delay τ. Open loop: the plant itself (u = r); the
// model-based strategy has the loop of "none" (its estimate is an input, not a feedback).
DiscreteStateSpace PlantDiscreteClosedLoop(const PlantControllerParams& pc, double tau,
                                           const std::optional<TransferFunction>& actual = std::nullopt) {
  const DiscreteStateSpace plant = ZohWithInputDelay(actual.value_or(pc.nominal_model), pc.period_s, tau);
  if (pc.strategy == CompensationStrategy::kOpenLoop) return plant;
  DiscreteLoop l;
  l.plant = plant;
  const int order = pc.strategy == CompensationStrategy::kFrob ? pc.frob_order : 0;
  l.controller = MakeDiscreteController(pc.kp, pc.ki, pc.period_s, order, pc.frob_omega_c_rad_s, {pc.nominal_model},
                                        {1.0}, pc.frob_method, pc.frob_prewarp_rad_s, pc.frob_input_timing);
  return DiscreteClosedLoop(l);
}

Case HppcCase(const Scenario& sc, const Options& o, const std::vector<double>& grid) {
  const HppControllerParams hp = HppControllerParamsFor(sc);
  const std::vector<double>& d = o.hppc_dispatch;
  const std::vector<TransferFunction> models(hp.plant_models.begin(), hp.plant_models.end());
  const Case ess = PlantCase(sc, PlantId::kEss, o, grid);
  const PlantControllerParams pc = PlantControllerParamsFor(sc, PlantId::kEss);
  const TransferFunction q_ess = FrobFilterOrNone(pc.frob_order, pc.frob_omega_c_rad_s);
  Case c;
  c.name = "hppc";
  const std::string weights = "d = (WPP, SPP, ESS) = (" + Fmt(d[0]) + ", " + Fmt(d[1]) + ", " + Fmt(d[2]) + ")";
  c.model = "MISO (eq. 20): G = G_n = sum_i d_i G_yry,i, G_yry,i = C_p,i G_n,i/(1 + C_p,i G_n,i), " + weights +
            " (the share of the HPPC's PI correction each plant gets; the dispatcher puts it on the ESS: (0, 0, 1)); "
            "FC path G_Pdy,ESS with the ESS FROB (n = " + std::to_string(pc.frob_order) +
            ", omega_c = " + Fmt(pc.frob_omega_c_rad_s) + " rad/s)";
  c.loop.g = WeightedSum(models, d);
  c.loop.g_n = c.loop.g;
  // G_Pdy,ESS (G = G_n) = G_pd (1 + Q C G_n)/(1 + C G_n). The acceptance G_Pdy/G_pd at the HPPC
  // does not depend on which plant's FC response it is.
  const TransferFunction qcg = q_ess * ess.loop.c * ess.loop.g_n;
  c.loop.g_pd = ess.loop.g_pd * (TransferFunction::Gain(1.0) + qcg) *
                Feedback(TransferFunction::Gain(1.0), ess.loop.c * ess.loop.g_n);
  // The node tunes on the ESS model whatever the dispatch (hpp_controller.h).
  PiTuningResult tuned;
  if (hp.auto_tune) {
    tuned = TunedHppGains(models[static_cast<std::size_t>(PlantId::kEss)], hp.tuning_targets);
    if (!tuned.feasible) throw std::invalid_argument("hpp.pi: " + tuned.message);
  }
  c.kp = hp.auto_tune ? tuned.kp : hp.kp;
  c.ki = hp.auto_tune ? tuned.ki : hp.ki;
  c.loop.c = MakePi(c.kp, c.ki);
  c.period_s = hp.period_s;
  c.crossover_hz = sc.hpp.pi.crossover_hz;
  c.scenario_order = hp.frob_order;
  c.scenario_omega_c_rad_s = hp.frob_omega_c_rad_s;
  // M1: each weighted plant's uncertain parameters seen through its closed loop (with its FROB),
  // one plant at a time (the others nominal).
  const std::vector<Complex> g0 = Sample(c.loop.g, grid);
  std::vector<Complex> lo = g0, hi = g0;
  std::vector<std::string> descr;
  std::vector<std::pair<PlantId, TransferFunction>> perturbed_sets;
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    if (d[i] == 0.0) continue;
    const auto id = static_cast<PlantId>(i);
    const Case pcase = id == PlantId::kEss ? ess : PlantCase(sc, id, o, grid);
    const PlantControllerParams pci = PlantControllerParamsFor(sc, id);
    const TransferFunction qi = FrobFilterOrNone(pci.frob_order, pci.frob_omega_c_rad_s);
    const std::vector<Complex> yry0 = Sample(models[i], grid);
    auto yry = [&](const TransferFunction& gk) {
      PlantLoop l = pcase.loop;
      l.g = gk;
      std::vector<Complex> out(grid.size());
      for (std::size_t j = 0; j < grid.size(); ++j) {
        out[j] = g0[j] + d[i] * (EvaluateLoop(l, qi, grid[j]).gyry - yry0[j]);
      }
      return out;
    };
    for (std::size_t k = 0; k < pcase.perturbed_tf.size(); ++k) {
      c.perturbed.push_back(yry(pcase.perturbed_tf[k]));
      c.labels.push_back(pcase.name + ": " + pcase.labels[k]);
      perturbed_sets.emplace_back(id, pcase.perturbed_tf[k]);
    }
    const std::vector<Complex> l_i = yry(*pcase.lo_tf), h_i = yry(*pcase.hi_tf);
    for (std::size_t j = 0; j < grid.size(); ++j) {
      lo[j] += l_i[j] - g0[j];
      hi[j] += h_i[j] - g0[j];
    }
    descr.push_back(pcase.name + " (weight " + Fmt(d[i]) + "): closed loop G_yry with " + pcase.m1_description);
  }
  c.m1_total = static_cast<int>(c.perturbed.size());
  c.m1_description = "one plant at a time, ";
  for (std::size_t k = 0; k < descr.size(); ++k) c.m1_description += (k ? "; " : "") + descr[k];
  c.m1_lo = RelativeError(lo, g0);
  c.m1_hi = RelativeError(hi, g0);
  // Sampled-data loop: the HPPC's Tustin MISO FROB on u_i[k-1], each plant's own discrete loop
  // one HPPC period after the HPPC's tick.
  c.frob_models = models;
  c.frob_weights = d;
  c.frob_method = hp.frob_method;
  c.frob_prewarp_rad_s = hp.frob_prewarp_rad_s;
  c.frob_timing = FrobInputTiming::kPreviousCommand;
  c.delay_step_s = hp.period_s;
  const double tau = PlantLoopDelay(sc, o);
  if (std::abs(sc.timing.plant_period.seconds() - hp.period_s) > 1e-12) {
    c.discrete_unavailable = "the sampled-data HPPC loop needs equal HPPC and plant periods (" + Fmt(hp.period_s) +
                             " s vs " + Fmt(sc.timing.plant_period.seconds()) + " s)";
  } else {
    std::vector<PlantControllerParams> pcs;
    std::vector<DiscreteStateSpace> loops;
    for (std::size_t i = 0; i < kPlantCount; ++i) {
      pcs.push_back(PlantControllerParamsFor(sc, static_cast<PlantId>(i)));
      loops.push_back(PlantDiscreteClosedLoop(pcs.back(), tau));
    }
    c.discrete_model = "sum_i d_i z^-(1 + hops) T_i(z): each plant's discrete loop (scenario strategy and FROB, plant "
                       "loop delay " + Fmt(tau) + " s) one HPPC period after the HPPC's tick, " + weights +
                       "; HPPC PI forward Euler, MISO FROB " + ToString(hp.frob_method) + " on u_i[k-1]";
    c.discrete_plant = [loops, d, t = hp.period_s](double extra) {
      return HppcDiscretePlant(loops, d, 1 + static_cast<int>(std::lround(extra / t)));
    };
    for (const auto& [id, gk] : perturbed_sets) {
      std::vector<DiscreteStateSpace> pert = loops;
      pert[static_cast<std::size_t>(id)] = PlantDiscreteClosedLoop(pcs[static_cast<std::size_t>(id)], tau, gk);
      c.discrete_perturbed.push_back(HppcDiscretePlant(pert, d, 1));
    }
  }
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

// ---- One case: compute (CaseResult), then print, write the CSVs and the JSON apart ---------

// The continuous-time loop of one filter variant: nominal poles, M1 / M2 and the exact poles of
// every M1 set.
struct ContinuousVariant {
  StabilityResult nominal;
  RobustCheck m1, m2;
  int exact_stable = 0;
  double exact_max_re = -1e300;
  std::vector<std::string> unstable_sets;
  std::string worst_set;  // the set with the largest |M1| where the M1 margin is smallest
};

// The sampled-data loop of one filter variant (discrete_loop.h).
struct DiscreteVariant {
  LoopMargins continuous_margins;
  std::string unavailable;                    // non-empty: the controller is not realisable at T
  std::vector<DiscreteLoopPoint> points;      // on the grid below π/T
  LoopMargins margins;
  DiscreteStability stability;
  RobustCheck m1, m2;
  std::optional<double> critical_extra_delay_s;  // unset: stable up to the scan's end
  int sets_stable = 0;
  double sets_max_abs = 0.0;
  std::vector<std::string> disagreements;     // with the continuous analysis
};

struct CaseResult {
  double nyquist = 0.0;
  Algorithm1Options ao;
  Algorithm1Result a1;
  std::vector<Variant> vars;
  std::vector<LoopResponse> resp;
  std::vector<double> w1, w2;                 // M1 and M2 weights on the grid
  std::vector<ContinuousVariant> continuous;  // per variant
  std::string discrete_skipped;               // non-empty: why the sampled-data loop is not analysed
  std::vector<double> grid_d;                 // the grid below π/T
  std::vector<DiscreteVariant> discrete;      // per variant (empty when skipped)
};

std::vector<Complex> OpenLoopOf(const LoopResponse& r) {
  std::vector<Complex> l;
  for (const LoopPoint& p : r.points) l.push_back(p.l);
  return l;
}

ContinuousVariant ComputeContinuous(const Case& c, const std::vector<double>& grid, const CaseResult& r,
                                    std::size_t vi) {
  const Variant& v = r.vars[vi];
  const TransferFunction q = FrobFilterOrNone(v.order, v.omega_c_rad_s);
  const std::vector<Complex> l = OpenLoopOf(r.resp[vi]);
  ContinuousVariant cv;
  cv.nominal = CheckClosedLoopStability(c.loop, q);
  cv.m1 = CheckRobustStability(grid, r.w1, l);
  cv.m2 = CheckRobustStability(grid, r.w2, l);
  for (std::size_t k = 0; k < c.perturbed_tf.size(); ++k) {
    PlantLoop pl = c.loop;
    pl.g = c.perturbed_tf[k];
    const StabilityResult s = CheckClosedLoopStability(pl, q);
    cv.exact_stable += s.stable ? 1 : 0;
    cv.exact_max_re = std::max(cv.exact_max_re, s.max_real_part);
    if (!s.stable) cv.unstable_sets.push_back(c.labels[k]);
  }
  if (!c.perturbed.empty() && std::isfinite(cv.m1.min_margin)) {
    const std::size_t i = static_cast<std::size_t>(
        std::lower_bound(grid.begin(), grid.end(), cv.m1.omega_at_min_rad_s) - grid.begin());
    const std::vector<Complex> g0 = Sample(c.loop.g, {grid[i]});
    double best = -1.0;
    for (std::size_t k = 0; k < c.perturbed.size(); ++k) {
      const double m = std::abs(c.perturbed[k][i] / g0[0] - 1.0);
      if (m > best) {
        best = m;
        cv.worst_set = c.labels[k];
      }
    }
  }
  return cv;
}

DiscreteVariant ComputeDiscrete(const Case& c, const Options& o, const std::vector<double>& grid, const CaseResult& r,
                                const std::vector<double>& w1_d, const std::vector<double>& w2_d, std::size_t vi) {
  const Variant& v = r.vars[vi];
  const std::vector<Complex> l_c = OpenLoopOf(r.resp[vi]);
  DiscreteVariant dv;
  dv.continuous_margins = ComputeMargins(grid, l_c);
  const LoopMargins& mc = dv.continuous_margins;
  DiscreteLoop dl;
  dl.plant = c.discrete_plant(0.0);
  try {
    dl.controller = MakeDiscreteController(c.kp, c.ki, c.period_s, v.order, v.omega_c_rad_s, c.frob_models,
                                           c.frob_weights, c.frob_method, c.frob_prewarp_rad_s, c.frob_timing);
  } catch (const std::invalid_argument& e) {
    dv.unavailable = e.what();
    return dv;
  }
  std::vector<Complex> l_d;
  for (double w : r.grid_d) {
    dv.points.push_back(EvaluateDiscreteLoop(dl, w));
    l_d.push_back(dv.points.back().l);
  }
  dv.margins = ComputeMargins(r.grid_d, l_d);
  dv.stability = CheckDiscreteStability(dl);
  dv.m1 = CheckRobustStability(r.grid_d, w1_d, l_d);
  dv.m2 = CheckRobustStability(r.grid_d, w2_d, l_d);
  const RobustCheck r1c = CheckRobustStability(grid, r.w1, l_c);
  const RobustCheck r2c = CheckRobustStability(grid, r.w2, l_c);
  // Critical extra delay on the command path: first unstable point of a scan, then bisection.
  auto stable_at = [&](double extra) {
    DiscreteLoop x = dl;
    x.plant = c.discrete_plant(extra);
    return CheckDiscreteStability(x).stable;
  };
  if (dv.stability.stable) {
    double ok = 0.0;
    for (double t = c.delay_step_s; t <= o.delay_scan_max_s + 1e-9; t += c.delay_step_s) {
      if (!stable_at(t)) {
        double lo = ok, hi = t;
        const bool integer_hops = c.name == "hppc";
        while (!integer_hops && hi - lo > 1e-3) {
          const double mid = 0.5 * (lo + hi);
          (stable_at(mid) ? lo : hi) = mid;
        }
        dv.critical_extra_delay_s = hi;
        break;
      }
      ok = t;
    }
  } else {
    dv.critical_extra_delay_s = 0.0;
  }
  // Exact discrete poles of every M1 set.
  for (const DiscreteStateSpace& pk : c.discrete_perturbed) {
    DiscreteLoop x = dl;
    x.plant = pk;
    const DiscreteStability s = CheckDiscreteStability(x);
    dv.sets_stable += s.stable ? 1 : 0;
    dv.sets_max_abs = std::max(dv.sets_max_abs, s.max_abs_pole);
  }
  // Where the two analyses disagree.
  const ContinuousVariant& cv = r.continuous[vi];
  const DiscreteStability& ds = dv.stability;
  const RobustCheck& r1 = dv.m1;
  const RobustCheck& r2 = dv.m2;
  const LoopMargins& md = dv.margins;
  const std::optional<double>& critical = dv.critical_extra_delay_s;
  const int sets_stable = dv.sets_stable;
  auto disagree = [&](const std::string& what) { dv.disagreements.push_back(what); };
  if (cv.nominal.stable != ds.stable) {
    disagree(std::string("nominal stability: continuous ") + (cv.nominal.stable ? "stable" : "unstable") +
             ", discrete " + (ds.stable ? "stable" : "unstable") + " (max|z| = " + Fmt(ds.max_abs_pole) + ")");
  }
  if (r1c.pass != r1.pass) {
    disagree("M1: continuous " + Fmt(r1c.min_margin_db, 3) + " dB, discrete " + Fmt(r1.min_margin_db, 3) + " dB");
  }
  if (!c.discrete_perturbed.empty() && !c.perturbed_tf.empty() && cv.exact_stable != sets_stable) {
    disagree("M1 exact poles: continuous " + std::to_string(cv.exact_stable) + "/" +
             std::to_string(c.perturbed_tf.size()) + " sets stable, discrete " + std::to_string(sets_stable) + "/" +
             std::to_string(c.discrete_perturbed.size()));
  }
  if (r1.pass && sets_stable < static_cast<int>(c.discrete_perturbed.size())) {
    disagree("discrete M1 passes, but " + std::to_string(c.discrete_perturbed.size() - sets_stable) + " of " +
             std::to_string(c.discrete_perturbed.size()) +
             " sets give an unstable closed loop: their perturbation is not stable (for the HPPC: the plant's "
             "own loop), so the small-gain test does not apply to them");
  }
  if (r2c.pass != r2.pass) {
    disagree("M2: continuous " + Fmt(r2c.min_margin_db, 3) + " dB, discrete " + Fmt(r2.min_margin_db, 3) + " dB");
  }
  if (mc.has_gain_crossover && md.has_gain_crossover && std::abs(mc.phase_margin_deg - md.phase_margin_deg) > 10.0) {
    disagree("phase margin: continuous " + Fmt(mc.phase_margin_deg, 3) + " deg, discrete " +
             Fmt(md.phase_margin_deg, 3) + " deg");
  }
  if (mc.has_gain_crossover && critical && mc.delay_margin_s > 0.0 &&
      std::abs(*critical - mc.delay_margin_s) > 0.25 * mc.delay_margin_s) {
    disagree("delay margin: continuous PM/w_gc " + Fmt(mc.delay_margin_s, 3) + " s, discrete critical extra delay " +
             Fmt(*critical, 3) + " s");
  }
  return dv;
}

// The sampled-data loop of every variant, beside the continuous one.
void ComputeDiscreteLoops(const Case& c, const Options& o, const std::vector<double>& grid, CaseResult& r) {
  const bool grid_below_nyquist = grid.size() >= 2 && grid[1] < 0.999 * r.nyquist;
  if (!c.discrete_unavailable.empty() || !c.discrete_plant || !grid_below_nyquist) {
    r.discrete_skipped = !c.discrete_unavailable.empty() ? c.discrete_unavailable
                         : !c.discrete_plant             ? "no discrete model"
                                                         : "fewer than 2 grid points below pi/T";
    return;
  }
  // Grid below the Nyquist frequency π/T (the discrete response is periodic beyond it).
  std::vector<double> w1_d, w2_d;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!(grid[i] < 0.999 * r.nyquist)) continue;
    r.grid_d.push_back(grid[i]);
    w1_d.push_back(r.w1[i]);
    w2_d.push_back(r.w2[i]);
  }
  const DiscreteStateSpace plant0 = c.discrete_plant(0.0);
  // W1 of the sampled loop: the M1 sets as discrete plants against the nominal one (this keeps
  // what sampling folds below π/T, e.g. a plant resonance above it).
  if (!c.discrete_perturbed.empty()) {
    std::fill(w1_d.begin(), w1_d.end(), 0.0);
    for (const DiscreteStateSpace& pk : c.discrete_perturbed) {
      for (std::size_t j = 0; j < r.grid_d.size(); ++j) {
        const double w = r.grid_d[j];
        w1_d[j] = std::max(w1_d[j], std::abs(pk.FreqResponse(w) / plant0.FreqResponse(w) - 1.0));
      }
    }
  }
  for (std::size_t vi = 0; vi < r.vars.size(); ++vi) r.discrete.push_back(ComputeDiscrete(c, o, grid, r, w1_d, w2_d, vi));
}

CaseResult ComputeCase(const Case& c, const Options& o, const std::vector<double>& grid) {
  CaseResult r;
  r.nyquist = std::numbers::pi / c.period_s;
  // Algorithm 1.
  Algorithm1Options& ao = r.ao;
  ao.omega_c_rad_s = o.omega_c_rad_s.value_or(c.scenario_omega_c_rad_s);
  ao.tune_omega_c = !o.omega_c_rad_s.has_value();
  ao.omega_c_max_rad_s = std::max(0.9 * r.nyquist, ao.omega_c_rad_s);
  ao.fr_band_rad_s = o.fr_band_rad_s.value_or(2.0 * std::numbers::pi * c.crossover_hz);
  ao.noise_rad_s = o.noise_rad_s;
  ao.accept_tol_db = o.accept_tol_db;
  ao.noise_max_db = o.noise_max_db;
  ao.max_order = o.max_order;
  ao.omega_rad_s = grid;
  r.a1 = RunAlgorithm1(c.loop, ao);
  // Variants: the requested orders at the chosen ω_c, the Algorithm 1 choice, the scenario's filter.
  std::set<int> orders(o.orders.begin(), o.orders.end());
  orders.insert(r.a1.order);
  for (int n : orders) r.vars.push_back({Label(n), n, r.a1.omega_c_rad_s});
  r.vars.push_back({"scenario", c.scenario_order, c.scenario_omega_c_rad_s});
  for (const Variant& v : r.vars) r.resp.push_back(EvaluateLoop(c.loop, FrobFilterOrNone(v.order, v.omega_c_rad_s), grid));
  // Robust stability.
  r.w1 = MultiplicativeBound(c.perturbed, Sample(c.loop.g, grid));
  r.w2.resize(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) r.w2[i] = DelayBound(grid[i], o.delay_s[0], o.delay_s[1]);
  for (std::size_t vi = 0; vi < r.vars.size(); ++vi) r.continuous.push_back(ComputeContinuous(c, grid, r, vi));
  ComputeDiscreteLoops(c, o, grid, r);
  return r;
}

std::string MarginsText(const LoopMargins& m) {
  if (!m.has_gain_crossover) return "no crossover";
  return fmt::format("{:6.1f} deg @ {:<6.3g} {}, DM {:.3g} s", m.phase_margin_deg, m.crossover_rad_s,
                     m.has_phase_crossover ? Fmt(m.gain_margin_db, 3) + " dB" : std::string("GM inf"), m.delay_margin_s);
}

// The case's text summary on stdout.
void PrintCase(const Case& c, const Options& o, const CaseResult& r) {
  const double nyquist = r.nyquist;
  const Algorithm1Result& a1 = r.a1;
  std::printf("\n== %s ==\n  model: %s\n  PI: kp = %.6g, ki = %.6g 1/s (target crossover %.4g Hz); period %.4g s "
              "(pi/T_s = %.4g rad/s)\n",
              c.name.c_str(), c.model.c_str(), c.kp, c.ki, c.crossover_hz, c.period_s, nyquist);
  std::printf("  scenario FROB: n = %d, omega_c = %.4g rad/s\n", c.scenario_order, c.scenario_omega_c_rad_s);
  std::printf("  Algorithm 1 (acceptance: |G_Pdy/(C_A2 G_A)| within +-%.3g dB; noise: |G_ny| <= %.3g dB; "
              "frequency-response range %.4g rad/s):\n",
              o.accept_tol_db, o.noise_max_db, r.ao.fr_band_rad_s);
  for (const std::string& s : a1.steps) std::printf("    %s\n", s.c_str());
  std::printf("    -> choice n = %d, omega_c = %.4g rad/s. Reason: %s\n", a1.order, a1.omega_c_rad_s, a1.reason.c_str());
  if (a1.omega_c_rad_s >= nyquist) {
    std::printf("    WARNING: omega_c >= pi/T_s: the discretised filter cannot realise it\n");
  }
  std::printf("  M1: %s\n  M2: delay T in [%.4g, %.4g] s\n", c.m1_description.c_str(), o.delay_s[0], o.delay_s[1]);
  std::printf("  %-9s %5s %8s | %-9s | %-28s | %-28s | %s\n", "filter", "n", "omega_c", "nominal", "M1 margin (min |1+1/L|/|W1|)",
              "M2 margin (min |1+1/L|/|W2|)", "M1 exact poles");
  auto cell = [](const RobustCheck& x) {
    return fmt::format("{:8.2f} dB @ {:<8.3g} {}", x.min_margin_db, x.omega_at_min_rad_s, x.pass ? "PASS" : "FAIL");
  };
  for (std::size_t vi = 0; vi < r.vars.size(); ++vi) {
    const Variant& v = r.vars[vi];
    const ContinuousVariant& cv = r.continuous[vi];
    const std::string exact = c.perturbed_tf.empty()
                                  ? std::string("n/a")
                                  : std::to_string(cv.exact_stable) + "/" + std::to_string(c.perturbed_tf.size()) +
                                        " stable (max Re " + Fmt(cv.exact_max_re, 3) + ")";
    std::printf("  %-9s %5d %8.4g | %-9s | %-28s | %-28s | %s\n", v.label.c_str(), v.order, v.omega_c_rad_s,
                cv.nominal.stable ? "stable" : "UNSTABLE", cell(cv.m1).c_str(), cell(cv.m2).c_str(), exact.c_str());
  }
  for (std::size_t vi = 0; vi < r.vars.size(); ++vi) {
    const ContinuousVariant& cv = r.continuous[vi];
    std::printf("%s\n", ("    " + r.vars[vi].label + ": M1 worst set at " + Fmt(cv.m1.omega_at_min_rad_s) +
                         " rad/s: " + cv.worst_set +
                         (cv.unstable_sets.empty() ? std::string()
                                                   : "; exact poles unstable for " + std::to_string(cv.unstable_sets.size()) +
                                                         " sets, e.g. " + cv.unstable_sets.front()))
                            .c_str());
  }
  if (!r.discrete_skipped.empty()) {
    std::printf("  sampled-data loop: not analysed (%s)\n", r.discrete_skipped.c_str());
    return;
  }
  std::printf("  sampled-data loop as implemented (T = %.4g s): %s\n", c.period_s, c.discrete_model.c_str());
  std::printf("  %-9s | %-36s | %-51s | %s\n", "filter", "continuous: PM @ w_gc, GM, delay margin",
              "discrete: max|z|, PM @ w_gc, GM, delay margin", "discrete M1 / M2 (min margin @ w), critical extra delay, M1 sets");
  bool any_disagreement = false;
  for (std::size_t vi = 0; vi < r.vars.size(); ++vi) {
    const Variant& v = r.vars[vi];
    const DiscreteVariant& dv = r.discrete[vi];
    if (!dv.unavailable.empty()) {
      std::printf("  %-9s | %-36s | not realisable at T: %s\n", v.label.c_str(), MarginsText(dv.continuous_margins).c_str(),
                  dv.unavailable.c_str());
      continue;
    }
    const std::string crit = dv.critical_extra_delay_s ? Fmt(*dv.critical_extra_delay_s, 3) + " s"
                                                       : "> " + Fmt(o.delay_scan_max_s) + " s";
    const std::string sets = c.discrete_perturbed.empty()
                                 ? std::string()
                                 : ", M1 sets " + std::to_string(dv.sets_stable) + "/" +
                                       std::to_string(c.discrete_perturbed.size()) + " stable (max|z| " +
                                       Fmt(dv.sets_max_abs, 4) + ")";
    const std::string dbuf = fmt::format("{:.4f} {}, {}", dv.stability.max_abs_pole,
                                         dv.stability.stable ? "stable" : "UNSTABLE", MarginsText(dv.margins));
    auto rc = [](const RobustCheck& x) {
      return Fmt(x.min_margin_db, 3) + " dB @ " + Fmt(x.omega_at_min_rad_s, 3) + (x.pass ? " PASS" : " FAIL");
    };
    std::printf("  %-9s | %-36s | %-51s | %s / %s, %s%s\n", v.label.c_str(), MarginsText(dv.continuous_margins).c_str(),
                dbuf.c_str(), rc(dv.m1).c_str(), rc(dv.m2).c_str(), crit.c_str(), sets.c_str());
    for (const std::string& what : dv.disagreements) std::printf("    DISAGREE %s: %s\n", v.label.c_str(), what.c_str());
    any_disagreement = any_disagreement || !dv.disagreements.empty();
  }
  if (!any_disagreement) std::printf("    continuous and sampled-data verdicts agree for every filter\n");
}

// merits.csv, bode_*.csv, robust.csv, bode_discrete.csv.
void WriteCaseCsvs(const Case& c, const Options& o, const std::vector<double>& grid, const CaseResult& r,
                   const fs::path& dir) {
  {
    std::ofstream f = OpenCsv(dir / "merits.csv");
    f << "order,omega_c_rad_s,acceptance_band_rad_s,noise_band_rad_s,gny_peak_db,gny_peak_rad_s\n";
    for (const FrobMerit& m : r.a1.merits) {
      f << m.order << "," << r.a1.omega_c_rad_s << "," << m.acceptance_band_rad_s << "," << m.noise_band_rad_s << ","
        << m.gny_peak_db << "," << m.gny_peak_rad_s << "\n";
    }
  }
  auto bode_csv = [&](const std::string& file, const std::string& key, auto pick, bool with_gpd) {
    std::ofstream f = OpenCsv(dir / file);
    std::vector<BodeData> b;
    for (const LoopResponse& x : r.resp) {
      std::vector<Complex> h;
      for (const LoopPoint& p : x.points) h.push_back(pick(p));
      b.push_back(MakeBode(grid, h));
    }
    BodeData ref;
    if (with_gpd) {
      std::vector<Complex> h;
      for (const LoopPoint& p : r.resp.front().points) h.push_back(p.gpd);
      ref = MakeBode(grid, h);
    }
    f << "omega_rad_s,f_hz";
    if (with_gpd) f << ",gpd_mag_db,gpd_phase_deg";
    for (const Variant& v : r.vars) f << "," << key << "_mag_db_" << v.label << "," << key << "_phase_deg_" << v.label;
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
  {
    std::ofstream f = OpenCsv(dir / "robust.csv");
    f << "omega_rad_s,f_hz,w1_mag_db,w2_mag_db,m1_lower_mag_db,m1_upper_mag_db,m2_t2_mag_db";
    for (const Variant& v : r.vars) f << ",one_plus_inv_l_mag_db_" << v.label;
    f << "\n";
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const double m2 = std::abs(std::exp(Complex(0.0, -grid[i] * o.delay_s[1])) - 1.0);
      f << grid[i] << "," << grid[i] / (2.0 * std::numbers::pi) << "," << Db(r.w1[i]) << "," << Db(r.w2[i]) << ","
        << Db(std::abs(c.m1_lo[i])) << "," << Db(std::abs(c.m1_hi[i])) << "," << Db(m2);
      for (const ContinuousVariant& cv : r.continuous) {
        const double b = cv.m1.bound_abs[i];
        f << "," << (std::isfinite(b) ? Db(b) : 400.0);
      }
      f << "\n";
    }
  }
  if (!r.discrete_skipped.empty()) return;
  std::ofstream bf = OpenCsv(dir / "bode_discrete.csv");
  bf << "omega_rad_s,f_hz";
  for (const Variant& v : r.vars) {
    bf << ",l_mag_db_" << v.label << ",l_phase_deg_" << v.label << ",gyry_mag_db_" << v.label << ",acceptance_mag_db_"
       << v.label << ",gny_mag_db_" << v.label;
  }
  bf << "\n";
  for (std::size_t j = 0; j < r.grid_d.size(); ++j) {
    bf << r.grid_d[j] << "," << r.grid_d[j] / (2.0 * std::numbers::pi);
    for (const DiscreteVariant& dv : r.discrete) {
      if (dv.points.empty()) {
        bf << ",,,,,";
        continue;
      }
      const DiscreteLoopPoint& p = dv.points[j];
      bf << "," << Db(std::abs(p.l)) << "," << std::arg(p.l) * 180.0 / std::numbers::pi << "," << Db(std::abs(p.gyry))
         << "," << Db(std::abs(p.acceptance)) << "," << Db(std::abs(p.gny));
    }
    bf << "\n";
  }
}

json InfOr(double x) { return std::isfinite(x) ? json(x) : json("inf"); }

json MarginsJson(const LoopMargins& m) {
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  return json{{"gain_crossover_rad_s", num(m.crossover_rad_s)}, {"phase_margin_deg", num(m.phase_margin_deg)},
              {"delay_margin_s", num(m.delay_margin_s)}, {"phase_crossover_rad_s", num(m.phase_crossover_rad_s)},
              {"gain_margin_db", num(m.gain_margin_db)}};
}

// The case's entry of analysis.json.
json CaseJson(const Case& c, const Options& o, const CaseResult& r) {
  auto jr = [](const RobustCheck& x) {
    return json{{"min_margin", InfOr(x.min_margin)},
                {"min_margin_db", InfOr(x.min_margin_db)},
                {"omega_at_min_rad_s", x.omega_at_min_rad_s},
                {"pass", x.pass}};
  };
  json jvars = json::array();
  json disagreements = json::array();
  for (std::size_t vi = 0; vi < r.vars.size(); ++vi) {
    const Variant& v = r.vars[vi];
    const ContinuousVariant& cv = r.continuous[vi];
    json jv = {{"label", v.label},
               {"order", v.order},
               {"omega_c_rad_s", v.omega_c_rad_s},
               {"nominal_stable", cv.nominal.stable},
               {"nominal_max_real_part", cv.nominal.max_real_part},
               {"m1", jr(cv.m1)},
               {"m2", jr(cv.m2)},
               {"m1_exact_sets_stable", cv.exact_stable},
               {"m1_worst_set", cv.worst_set},
               {"m1_unstable_sets", cv.unstable_sets},
               {"m1_exact_sets", c.perturbed_tf.size()}};
    if (r.discrete_skipped.empty()) {
      const DiscreteVariant& dv = r.discrete[vi];
      jv["continuous_margins"] = MarginsJson(dv.continuous_margins);
      if (!dv.unavailable.empty()) {
        jv["discrete"] = {{"unavailable", dv.unavailable}};
      } else {
        for (const std::string& what : dv.disagreements) disagreements.push_back({{"filter", v.label}, {"what", what}});
        jv["discrete"] = {{"stable", dv.stability.stable},
                          {"max_abs_pole", dv.stability.max_abs_pole},
                          {"margins", MarginsJson(dv.margins)},
                          {"m1_min_margin_db", InfOr(dv.m1.min_margin_db)},
                          {"m1_pass", dv.m1.pass},
                          {"m2_min_margin_db", InfOr(dv.m2.min_margin_db)},
                          {"m2_pass", dv.m2.pass},
                          {"critical_extra_delay_s", dv.critical_extra_delay_s ? json(*dv.critical_extra_delay_s) : json(nullptr)},
                          {"m1_sets_stable", dv.sets_stable},
                          {"m1_sets", c.discrete_perturbed.size()},
                          {"delay_scan_max_s", o.delay_scan_max_s}};
      }
    }
    jvars.push_back(std::move(jv));
  }
  json merits = json::array();
  for (const FrobMerit& m : r.a1.merits) {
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
           {{"order", r.a1.order},
            {"omega_c_rad_s", r.a1.omega_c_rad_s},
            {"reason", r.a1.reason},
            {"steps", r.a1.steps},
            {"fr_band_rad_s", r.ao.fr_band_rad_s},
            {"merits", merits}}},
          {"m1", {{"description", c.m1_description}, {"sets", c.m1_total}, {"excluded_unstable", c.m1_excluded}}},
          {"m2", {{"t1_s", o.delay_s[0]}, {"t2_s", o.delay_s[1]}}},
          {"discrete_model", c.discrete_model},
          {"disagreements", disagreements},
          {"variants", jvars}};
}

// Analyse one case; prints the summary, writes its folder, returns its JSON.
json Analyse(const Case& c, const Options& o, const std::vector<double>& grid, const fs::path& dir) {
  fs::create_directories(dir);
  const CaseResult r = ComputeCase(c, o, grid);
  PrintCase(c, o, r);
  WriteCaseCsvs(c, o, grid, r, dir);
  return CaseJson(c, o, r);
}

void RunPlots(const std::string& out_dir) {
  const std::string script = std::string(HPP_SOURCE_DIR) + "/analysis/plot_analysis.py";
  if (!fs::exists("/usr/bin/python3") || !fs::exists(script)) {
    std::fprintf(stderr, "hpp_analyze: plots skipped (/usr/bin/python3 or %s missing)\n", script.c_str());
    return;
  }
  if (RunToEnd({"plots", {"/usr/bin/python3", script, out_dir}, {}, out_dir + "/plots.log"}) != 0) {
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
  app.add_option("--set", o.overrides, hpp::kOverrideHelp);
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
  app.add_option("--loop-delay", o.loop_delay_s,
                 "sampled-data analysis: delay [s] from a plant controller's command to its meter sample (default: "
                 "the lockstep value, 3 hops of the asset period = 0.06 s with the default timing)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--hppc-dispatch", o.hppc_dispatch,
                 "MISO HPPC loop: share d_WPP,d_SPP,d_ESS of the HPPC's PI correction each plant gets (>= 0, not all 0; "
                 "the reserve dispatcher gives 0,0,1)")
      ->delimiter(',')
      ->expected(3)
      ->capture_default_str();
  app.add_option("--delay-scan-max", o.delay_scan_max_s,
                 "sampled-data analysis: the critical extra command delay is searched up to this [s]")
      ->check(CLI::Range(0.1, 100.0))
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
    if (o.hppc_dispatch.size() != 3 || !(o.hppc_dispatch[0] >= 0.0 && o.hppc_dispatch[1] >= 0.0 &&
                                         o.hppc_dispatch[2] >= 0.0) ||
        !(o.hppc_dispatch[0] + o.hppc_dispatch[1] + o.hppc_dispatch[2] > 0.0)) {
      throw std::invalid_argument("--hppc-dispatch needs three weights d_WPP,d_SPP,d_ESS >= 0, not all 0");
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
