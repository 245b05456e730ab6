// Issue #13 item 4: what of the paper's parameter-uncertainty claim (Figs. 18-19, δ1..δ6 of the WT
// converter) this converter model reproduces, and why the rest cannot hold.
//   - The DC-voltage loop (PI on v_dc through the GSC current lag δ4 into the DC link 2H_dc) is
//     stable iff δ4 < δ5/δ6 whatever 2H_dc, and at the boundary it rings at sqrt(δ5/(2H_dc δ4)).
//     The paper's ranges have δ5/δ6 = 0.1 at both bounds, the upper bound of δ4.
//   - M1 for the paper's two systems (all δ at the lower / upper bound) holds with δ4 <= 0.098,
//     with the scenario's FROB (n = 3, ω_c = 20 rad/s) and without, and fails from 0.099 at the
//     upper system's DC resonance; over the whole box (3 levels per δ) it fails there too, worst
//     for mixed sets with a fast MSC current loop (δ1 = 0.001).

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/loop_analysis.h"
#include "core/lti/frob_filter.h"
#include "core/lti/pi_tuning.h"
#include "core/physics/wind/wt_converter.h"
#include "core/plant_control/nominal_models.h"

namespace hpp {
namespace {

double MaxRealPole(const WtConverterParams& p) {
  double m = -1e300;
  for (const auto& z : ToTransferFunction(WtConverter::TransferFunction(p)).Poles()) m = std::max(m, z.real());
  return m;
}

TEST(WtUncertainty, DcLoopBoundaryIsDelta5OverDelta6WhateverTheDcLinkConstant) {
  for (double two_h : {0.005, 0.01, 0.05}) {
    WtConverterParams p = WtConverterParams::UpperBound();  // δ5/δ6 = 22.5/225 = 0.1
    p.two_h_dc_s = two_h;
    p.t_cc_gsc_s = 0.1 * (1.0 - 1e-3);
    EXPECT_LT(MaxRealPole(p), 0.0) << "2H_dc = " << two_h;
    p.t_cc_gsc_s = 0.1 * (1.0 + 1e-3);
    EXPECT_GT(MaxRealPole(p), 0.0) << "2H_dc = " << two_h;
    // On the boundary: a pole pair at ±j sqrt(δ5/(2H_dc δ4)).
    p.t_cc_gsc_s = 0.1;
    double best = 1e300;
    for (const auto& z : ToTransferFunction(WtConverter::TransferFunction(p)).Poles()) {
      best = std::min(best, std::abs(z - std::complex<double>(0.0, std::sqrt(22.5 / (two_h * 0.1)))));
    }
    EXPECT_LT(best, 1e-3 * std::sqrt(22.5 / (two_h * 0.1))) << "2H_dc = " << two_h;
  }
  // The lower bounds have the same ratio (7.5/75).
  const WtConverterParams lo = WtConverterParams::LowerBound();
  EXPECT_DOUBLE_EQ(lo.kp_vc_gsc / lo.ki_vc_gsc, 0.1);
}

// The WPP loop as hpp_analyze builds it: G = G_n = C_A1·G_A,WT,red, tuned PI, Q_n(ω_c = 20);
// W1 from the FULL converter model of each set (times C_A1).
RobustCheck WppM1(int order, const WtDeltaOptions& sets_options, int points, std::string* worst = nullptr) {
  const NominalAssetParams nom;
  PlantLoop loop;
  loop.g_n = ReducedPlantModel(AssetKind::kWt, nom);
  loop.g = loop.g_n;
  const PiTuningResult pi = TunedPlantGains(loop.g_n);
  loop.c = MakePi(pi.kp, pi.ki);
  loop.g_pd = ReducedAssetModel(AssetKind::kWt, nom);
  const TransferFunction q = FrobFilterOrNone(order, 20.0);
  // Log grid plus a dense band around the DC-link resonance (ζ ≈ 0.03 % at δ4 = 0.099: its peak
  // is 0.1 rad/s wide, far narrower than a log grid's spacing).
  std::vector<double> w = LogSpace(2e-3 * std::numbers::pi, 200.0 * std::numbers::pi, points);
  for (double x = 140.0; x < 160.0; x += 0.0005) w.push_back(x);
  std::sort(w.begin(), w.end());
  const WtDeltaSets sets = MakeWtDeltaSets(sets_options);
  std::vector<TransferFunction> perturbed;
  for (const WtConverterParams& p : sets.sets) {
    perturbed.push_back(NominalSetpointLag(nom) * ToTransferFunction(WtConverter::TransferFunction(p)));
  }
  const std::vector<double> w1 = MultiplicativeBound(perturbed, loop.g, w);
  std::vector<std::complex<double>> l;
  for (double x : w) l.push_back(EvaluateLoop(loop, q, x).l);
  const RobustCheck r = CheckRobustStability(w, w1, l);
  if (worst) {
    double best = -1.0;
    for (std::size_t k = 0; k < perturbed.size(); ++k) {
      const double m = std::abs(perturbed[k].FreqResponse(r.omega_at_min_rad_s) /
                                    loop.g.FreqResponse(r.omega_at_min_rad_s) -
                                1.0);
      if (m > best) {
        best = m;
        *worst = sets.labels[k];
      }
    }
  }
  return r;
}

TEST(WtUncertainty, PaperBoundSystemsPassM1OnlyAwayFromTheDcBoundary) {
  // The paper's two systems (every δ at its lower / upper bound). With δ4's upper bound at 0.098
  // M1 holds, with and without FROB; at 0.099 the upper system's DC resonance (≈ 151 rad/s)
  // breaks it, at 0.1 (the paper's bound) the DC loop is undamped.
  WtDeltaOptions bounds;
  bounds.bounds_only = true;
  for (int n : {0, 3}) {
    bounds.delta4_max_s = 0.098;
    const RobustCheck ok = WppM1(n, bounds, 500);
    EXPECT_TRUE(ok.pass) << "n = " << n << ": " << ok.min_margin_db << " dB at " << ok.omega_at_min_rad_s;
    bounds.delta4_max_s = 0.099;
    const RobustCheck bad = WppM1(n, bounds, 500);
    EXPECT_FALSE(bad.pass) << "n = " << n << ": " << bad.min_margin_db << " dB";
    EXPECT_NEAR(bad.omega_at_min_rad_s, 151.0, 2.0) << "n = " << n;
  }
  // The whole box, 3 levels per δ (δ4 up to 0.099): fails near the DC resonance, worst for a set
  // with a fast MSC current loop.
  WtDeltaOptions grid;
  grid.levels = 3;
  std::string worst;
  const RobustCheck r = WppM1(3, grid, 500, &worst);
  EXPECT_FALSE(r.pass) << r.min_margin_db << " dB";
  EXPECT_GT(r.omega_at_min_rad_s, 80.0);
  EXPECT_LT(r.omega_at_min_rad_s, 200.0);
  EXPECT_NE(worst.find("d1=0.001 "), std::string::npos) << worst;
}

}  // namespace
}  // namespace hpp
