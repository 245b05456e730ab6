#include "core/physics/wind/wt_converter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

struct StepResult {
  double t63_s = -1.0;
  double t90_s = -1.0;
  double peak = 0.0;
  std::vector<double> y;  // sampled every dt
};

// Small-signal step of P_order 0.4 → 0.5 pu (no limit reached), normalised to a unit step.
StepResult SimulateStep(const WtConverterParams& p, double dt_s, double t_end_s) {
  const WtConverter dut(p);
  WtConverterState s = dut.SteadyState(0.4);
  StepResult r;
  const int n = static_cast<int>(std::lround(t_end_s / dt_s));
  for (int k = 1; k <= n; ++k) {
    const double y = (dut.Step(s, 0.5, dt_s) - 0.4) / 0.1;
    if (r.t63_s < 0.0 && y >= 1.0 - std::exp(-1.0)) r.t63_s = k * dt_s;
    if (r.t90_s < 0.0 && y >= 0.9) r.t90_s = k * dt_s;
    r.peak = std::max(r.peak, y);
    r.y.push_back(y);
  }
  return r;
}

// Unit-step response of num/den (ascending powers) by RK4 on its controllable canonical
// form, an independent reference for the exported transfer function.
std::vector<double> TfStepResponse(const WtConverterTf& tf, double dt_s, double t_end_s) {
  const std::size_t n = tf.den.size() - 1;
  const double an = tf.den[n];
  std::vector<double> a(n), b(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) a[i] = tf.den[i] / an;
  // Strictly proper here: numerator degree < n.
  for (std::size_t i = 0; i < tf.num.size(); ++i) b[i] = tf.num[i] / an;
  std::vector<double> x(n, 0.0), k1(n), k2(n), k3(n), k4(n), tmp(n);
  auto deriv = [&](const std::vector<double>& xs, std::vector<double>& dx) {
    for (std::size_t i = 0; i + 1 < n; ++i) dx[i] = xs[i + 1];
    double last = 1.0;  // u = 1
    for (std::size_t i = 0; i < n; ++i) last -= a[i] * xs[i];
    dx[n - 1] = last;
  };
  const double h = 1e-5;
  const int per_sample = static_cast<int>(std::lround(dt_s / h));
  const int samples = static_cast<int>(std::lround(t_end_s / dt_s));
  std::vector<double> y;
  for (int sidx = 0; sidx < samples; ++sidx) {
    for (int j = 0; j < per_sample; ++j) {
      deriv(x, k1);
      for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
      deriv(tmp, k2);
      for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
      deriv(tmp, k3);
      for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
      deriv(tmp, k4);
      for (std::size_t i = 0; i < n; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    double out = 0.0;
    for (std::size_t i = 0; i < n; ++i) out += b[i] * x[i];
    y.push_back(out);
  }
  return y;
}

TEST(WtConverterTest, NominalDominantPoleIsMinusTen) {
  // δ1 s² + (1 + δ2) s + δ3 = 0.01 s² + 1.1 s + 10 = 0.01 (s + 10)(s + 100).
  EXPECT_NEAR(WtConverter::MscDominantPole(WtConverterParams::Nominal()), -10.0, 1e-9);
}

TEST(WtConverterTest, NominalStep63PercentTimeMatchesDominantPole) {
  const double tau_s = -1.0 / WtConverter::MscDominantPole(WtConverterParams::Nominal());
  const StepResult r = SimulateStep(WtConverterParams::Nominal(), 1e-4, 1.0);
  std::printf("[measured] converter nominal: t63 %.4f s (1/|p| %.4f s), t90 %.4f s, peak %.5f\n",
              r.t63_s, tau_s, r.t90_s, r.peak);
  EXPECT_NEAR(r.t63_s / tau_s, 1.0, 0.05);
  // A first-order response also has t90 = τ·ln 10.
  EXPECT_NEAR(r.t90_s / (tau_s * std::log(10.0)), 1.0, 0.05);
  EXPECT_LE(r.peak, 1.0 + 1e-3);  // no overshoot at nominal
}

TEST(WtConverterTest, BoundSetsChangeTheResponseVisibly) {
  const StepResult nom = SimulateStep(WtConverterParams::Nominal(), 1e-4, 2.0);
  const StepResult lower = SimulateStep(WtConverterParams::LowerBound(), 1e-4, 2.0);
  const StepResult upper = SimulateStep(WtConverterParams::UpperBound(), 1e-4, 2.0);
  std::printf("[measured] converter t63: nominal %.4f s, lower %.4f s, upper %.4f s; "
              "peak: nominal %.4f, lower %.4f, upper %.4f\n",
              nom.t63_s, lower.t63_s, upper.t63_s, nom.peak, lower.peak, upper.peak);
  // Lower bounds halve the MSC gains: roughly twice as slow.
  EXPECT_GT(lower.t63_s, 1.5 * nom.t63_s);
  // Upper bounds: slower current loops and higher gains give a visible overshoot.
  EXPECT_GT(upper.peak, 1.03);
  EXPECT_GT(std::abs(upper.t63_s - nom.t63_s), 0.05 * nom.t63_s);
  // The paper's ranges.
  const WtConverterParams lo = WtConverterParams::LowerBound();
  const WtConverterParams hi = WtConverterParams::UpperBound();
  EXPECT_EQ((std::array<double, 6>{lo.t_cc_msc_s, lo.kp_pc_msc, lo.ki_pc_msc, lo.t_cc_gsc_s,
                                   lo.kp_vc_gsc, lo.ki_vc_gsc}),
            (std::array<double, 6>{0.001, 0.05, 5.0, 0.001, 7.5, 75.0}));
  EXPECT_EQ((std::array<double, 6>{hi.t_cc_msc_s, hi.kp_pc_msc, hi.ki_pc_msc, hi.t_cc_gsc_s,
                                   hi.kp_vc_gsc, hi.ki_vc_gsc}),
            (std::array<double, 6>{0.1, 0.15, 15.0, 0.1, 22.5, 225.0}));
}

TEST(WtConverterTest, ExportedTransferFunctionMatchesSimulatedStep) {
  const WtConverterTf nominal = WtConverter::NominalTransferFunction();
  EXPECT_NEAR(nominal.num.front() / nominal.den.front(), 1.0, 1e-12);  // unity DC gain
  EXPECT_EQ(nominal.den.size(), 6u);  // 2nd-order MSC loop × 3rd-order DC loop
  struct Case {
    const char* name;
    WtConverterParams params;
    double tol;
  };
  // The upper set rings at 150 rad/s (DC-loop stability boundary), so it is compared over
  // 1 s with a looser tolerance.
  for (const Case& c : {Case{"nominal", WtConverterParams::Nominal(), 3e-3},
                        Case{"lower", WtConverterParams::LowerBound(), 3e-3},
                        Case{"upper", WtConverterParams::UpperBound(), 1e-2}}) {
    const double dt = 1e-3;
    const StepResult sim = SimulateStep(c.params, dt, 1.0);
    const std::vector<double> ref = TfStepResponse(WtConverter::TransferFunction(c.params), dt, 1.0);
    double max_err = 0.0;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      max_err = std::max(max_err, std::abs(sim.y[k] - ref[k]));
    }
    std::printf("[measured] converter %s: max |sim − TF| over 1 s at dt 1 ms = %.2e\n", c.name,
                max_err);
    EXPECT_LT(max_err, c.tol) << c.name;
  }
}

TEST(WtConverterTest, DcLoopStabilityBoundaryAsDocumented) {
  EXPECT_TRUE(WtConverter::DcLoopStable(WtConverterParams::Nominal()));
  EXPECT_TRUE(WtConverter::DcLoopStable(WtConverterParams::LowerBound()));
  EXPECT_FALSE(WtConverter::DcLoopStable(WtConverterParams::UpperBound()));
  // Simulated: nominal settles completely, the upper set keeps ringing after 10 s.
  for (int which = 0; which < 2; ++which) {
    const WtConverterParams p =
        which == 0 ? WtConverterParams::Nominal() : WtConverterParams::UpperBound();
    const WtConverter dut(p);
    WtConverterState s = dut.SteadyState(0.5);
    double lo = 1e9;
    double hi = -1e9;
    for (int k = 1; k <= 12000; ++k) {
      const double y = dut.Step(s, 0.6, 1e-3);
      if (k > 10000) {
        lo = std::min(lo, y);
        hi = std::max(hi, y);
      }
    }
    if (which == 0) {
      EXPECT_LT(hi - lo, 1e-9);
    } else {
      std::printf("[measured] upper set, 0.1 pu step: ripple p-p after 10 s = %.2e pu\n", hi - lo);
      EXPECT_GT(hi - lo, 1e-4);
    }
  }
}

TEST(WtConverterTest, SteadyStateHoldsAndDcVoltageReturnsToOne) {
  const WtConverter dut(WtConverterParams{});
  WtConverterState s = dut.SteadyState(0.7);
  for (int k = 0; k < 1000; ++k) dut.Step(s, 0.7, 1e-3);
  EXPECT_NEAR(s.p_gsc.y, 0.7, 1e-12);
  EXPECT_NEAR(s.v_dc_pu, 1.0, 1e-12);
  for (int k = 0; k < 3000; ++k) dut.Step(s, 0.2, 1e-3);
  EXPECT_NEAR(s.p_gsc.y, 0.2, 1e-6);
  EXPECT_NEAR(s.p_msc.y, 0.2, 1e-6);
  EXPECT_NEAR(s.v_dc_pu, 1.0, 1e-6);
}

TEST(WtConverterTest, StableAtLowerBoundsWithOneMillisecondSteps) {
  // 1 ms current loops with the asset's 1 ms step: the sub-stepped, exact-lag update must
  // stay stable and not depend on the caller's step (same internal sub-step either way).
  const StepResult coarse = SimulateStep(WtConverterParams::LowerBound(), 1e-3, 3.0);
  const StepResult fine = SimulateStep(WtConverterParams::LowerBound(), 1e-4, 3.0);
  double max_diff = 0.0;
  for (std::size_t k = 0; k < coarse.y.size(); ++k) {
    ASSERT_TRUE(std::isfinite(coarse.y[k]));
    max_diff = std::max(max_diff, std::abs(coarse.y[k] - fine.y[10 * k + 9]));
  }
  std::printf("[measured] lower set: max |y(dt 1 ms) − y(dt 0.1 ms)| = %.2e\n", max_diff);
  EXPECT_LT(max_diff, 1e-9);
  EXPECT_NEAR(coarse.y.back(), 1.0, 1e-3);
}

TEST(WtConverterTest, OutputNeverNegativeAndWithinCurrentLimit) {
  const WtConverterParams p;
  const WtConverter dut(p);
  WtConverterState s = dut.SteadyState(0.5);
  for (int k = 0; k < 2000; ++k) {
    const double y = dut.Step(s, -1.0, 1e-3);
    ASSERT_GE(y, 0.0);
  }
  EXPECT_NEAR(s.p_gsc.y, 0.0, 1e-6);
  for (int k = 0; k < 3000; ++k) {
    const double y = dut.Step(s, 5.0, 1e-3);
    ASSERT_LE(y, p.p_max_pu);
  }
  EXPECT_NEAR(s.p_gsc.y, p.p_max_pu, 1e-6);
}

TEST(WtConverterTest, BadParametersThrowWithNameAndValue) {
  WtConverterParams p;
  p.t_cc_msc_s = 0.0;
  try {
    const WtConverter dut(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("t_cc_msc_s"));
    EXPECT_THAT(e.what(), HasSubstr("got 0"));
  }
  WtConverterParams q;
  q.ki_vc_gsc = -150.0;
  try {
    q.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ki_vc_gsc"));
    EXPECT_THAT(e.what(), HasSubstr("-150"));
  }
}

}  // namespace
}  // namespace hpp
