#include "core/lti/frob.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/lti/frob_filter.h"
#include "core/plant_control/nominal_models.h"
#include "tests/lti/alloc_counter.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;

// The "true" plant is simulated with ZOH, exact for the piecewise-constant controller output.
struct Plant {
  explicit Plant(const TransferFunction& g, double dt) : sys(Discretize(g, dt, DiscretizationMethod::kZoh)) {}
  double Step(double u) { return sys.Step(state, u); }
  DiscreteSystem sys;
  DiscreteSystemState state;
};

FrobParams SisoParams(const TransferFunction& g) {
  FrobParams p;
  p.order = 3;
  p.omega_c_rad_s = 20.0;
  p.period_s = 0.02;
  p.nominal_models = {g};
  return p;
}

const TransferFunction kG = TransferFunction::FirstOrderLag(0.2, 0.9);

// Unit-step response of a continuous system at t = k·dt, by RK4 on its state space with 200
// sub-steps per sample (independent of Discretize).
std::vector<double> Rk4StepResponse(const TransferFunction& g, double dt, int n) {
  const StateSpace ss = ToStateSpace(g);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ss.order());
  auto f = [&](const Eigen::VectorXd& xv) -> Eigen::VectorXd { return ss.a * xv + ss.b; };
  const double h = dt / 200.0;
  std::vector<double> y;
  for (int k = 0; k < n; ++k) {
    y.push_back((ss.c * x)(0, 0) + ss.d(0, 0));
    for (int i = 0; i < 200; ++i) {
      const Eigen::VectorXd k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return y;
}

TEST(FrobTest, TracksStepDisturbanceAtOutput) {
  // y = G u + d, G_n = G. Plant and observer start in steady state at u = 1 (bumpless
  // Reset), d = 0.3 steps at t = 1 s. Ideally ŷ_d = Q d, i.e. d times the step response of Q
  // (overshoot and ringing of the Butterworth complement). With ZOH and d stepping at a
  // sample this is exact at the samples (1e-6·d against RK4). Tustin shifts by about half a
  // sample (ωc·T = 0.4 here), so it only gets 0.1·d after 5/ωc. Both reach d within 1e-6
  // after 2 s.
  const double d = 0.3, u = 1.0;
  const int k_d = 50;  // t = 1 s
  const FrobParams base = SisoParams(kG);
  const std::vector<double> q_step = Rk4StepResponse(MakeFrobFilter(base.order, base.omega_c_rad_s), base.period_s, 200);
  for (auto method : {DiscretizationMethod::kTustin, DiscretizationMethod::kZoh}) {
    FrobParams p = base;
    p.method = method;
    const FrequencyResponseObserver dut(p);
    FrobState state;
    Plant plant(kG, p.period_s);
    plant.sys.ResetToSteadyState(plant.state, u);
    const std::array<double, 1> in0{u};
    dut.Reset(state, kG.DcGain() * u, in0);
    for (int k = 0; k < 200; ++k) {
      const double y = plant.Step(u) + (k >= k_d ? d : 0.0);
      const std::array<double, 1> in{u};
      const double est = dut.Step(state, y, in);
      const double t_since = (k - k_d) * p.period_s;
      if (k == k_d - 1) {
        EXPECT_NEAR(est, 0.0, 1e-12) << ToString(method);
      }
      if (method == DiscretizationMethod::kZoh && k >= k_d) {
        EXPECT_NEAR(est, d * q_step[static_cast<std::size_t>(k - k_d)], 1e-6 * d) << "zoh k=" << k;
      }
      if (t_since >= 5.0 / p.omega_c_rad_s) {
        EXPECT_NEAR(est, d, 0.1 * d) << ToString(method) << " k=" << k;
      }
      if (t_since >= 2.0) {
        EXPECT_NEAR(est, d, 1e-6) << ToString(method) << " k=" << k;
      }
    }
  }
}

TEST(FrobTest, ZeroEstimateInSteadyStateWithoutDisturbance) {
  const FrequencyResponseObserver dut(SisoParams(kG));
  FrobState state;
  const double u = 0.7;
  const std::array<double, 1> in{u};
  dut.Reset(state, kG.DcGain() * u, in);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(dut.Step(state, kG.DcGain() * u, in), 0.0, 1e-12) << k;
  // From rest, after a u step with d = 0 the estimate returns to zero.
  FrobState fresh;
  Plant plant(kG, 0.02);
  double est = 1.0;
  for (int k = 0; k < 250; ++k) est = dut.Step(fresh, plant.Step(u), in);
  EXPECT_NEAR(est, 0.0, 1e-6);
}

TEST(FrobTest, ResetIsBumplessWithDisturbancePresent) {
  const FrequencyResponseObserver dut(SisoParams(kG));
  FrobState state;
  const double u = 1.2, d = -0.15;
  const double y = kG.DcGain() * u + d;
  const std::array<double, 1> in{u};
  dut.Reset(state, y, in);
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(dut.Step(state, y, in), d, 1e-12);
}

TEST(FrobTest, MisoTwoInputsSeparatesDisturbance) {
  const TransferFunction g1 = TransferFunction::FirstOrderLag(0.2, 0.5);
  const TransferFunction g2 = TransferFunction::FirstOrderLag(0.05) * TransferFunction::FirstOrderLag(0.3, 2.0);
  FrobParams p = SisoParams(g1);
  p.nominal_models = {g1, g2};
  const FrequencyResponseObserver dut(p);
  ASSERT_EQ(dut.num_inputs(), 2);
  Plant plant1(g1, p.period_s), plant2(g2, p.period_s);
  FrobState state;
  const double d = 0.4;
  for (int k = 0; k < 300; ++k) {
    const double u1 = 1.0;                      // step at t = 0
    const double u2 = k >= 25 ? -0.5 : 0.0;     // step at t = 0.5 s
    const double dk = k >= 100 ? d : 0.0;       // disturbance at t = 2 s
    const double y = plant1.Step(u1) + plant2.Step(u2) + dk;
    const std::array<double, 2> in{u1, u2};
    const double est = dut.Step(state, y, in);
    if (k == 99) {
      EXPECT_NEAR(est, 0.0, 1e-3);
    }  // both input responses explained by G_n
    if (k >= 299) {
      EXPECT_NEAR(est, d, 1e-6);
    }
  }
}

TEST(FrobTest, WppOrder5WithWtModelTracksStepDisturbance) {
  // Algorithm 1's choice for the WPP (issue #13 leftover): n = 5, ω_c = 20 rad/s, T = 0.1 s,
  // G_n = G_n,WT (C_A1·G_A,WT,red), Tustin. Q_5·G_n,WT used to be refused by Discretize. The
  // plant is the same model (ZOH); from a bumpless start at u = 1, d = 0.2 steps at t = 2 s: the
  // estimate is 0 before and d within 1e-6 from 5 s after the step (the error decays with the
  // discrete poles of Q_5; the slowest, from the Butterworth pole at 20·e^{j·0.6π}, has
  // |z| = |(k + s)/(k − s)| = 0.73 at k = 2/T = 20, so 0.73^50 = 1.2e-7).
  const TransferFunction g = ReducedPlantModel(AssetKind::kWt);
  FrobParams p;
  p.order = 5;
  p.omega_c_rad_s = 20.0;
  p.period_s = 0.1;
  p.nominal_models = {g};
  const FrequencyResponseObserver dut(p);
  Plant plant(g, p.period_s);
  const double u = 1.0, d = 0.2;
  plant.sys.ResetToSteadyState(plant.state, u);
  FrobState state;
  const std::array<double, 1> in{u};
  dut.Reset(state, g.DcGain() * u, in);
  for (int k = 0; k < 100; ++k) {
    const double est = dut.Step(state, plant.Step(u) + (k >= 20 ? d : 0.0), in);
    if (k < 20) {
      EXPECT_NEAR(est, 0.0, 1e-9) << k;
    }
    if (k >= 70) {
      EXPECT_NEAR(est, d, 1e-6) << k;
    }
  }
}

TEST(FrobTest, StepDoesNotAllocate) {
  FrobParams p = SisoParams(kG);
  p.nominal_models = {kG, kG, kG};
  const FrequencyResponseObserver dut(p);
  FrobState state;
  const std::array<double, 3> in{0.1, 0.2, 0.3};
  double sink = 0.0;
  const long before = testing_alloc::g_new_calls.load();
  dut.Reset(state, 1.0, in);
  for (int k = 0; k < 1000; ++k) sink += dut.Step(state, 1.0 + 0.001 * k, in);
  EXPECT_EQ(testing_alloc::g_new_calls.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(FrobTest, BadParametersThrowNamingThem) {
  auto expect_throw = [](FrobParams p, const char* what) {
    EXPECT_THAT([&] { FrequencyResponseObserver dut(p); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr(what)))
        << what;
  };
  FrobParams p = SisoParams(kG);
  p.order = 0;
  expect_throw(p, "order");
  p = SisoParams(kG);
  p.order = 6;
  expect_throw(p, "order");
  p = SisoParams(kG);
  p.omega_c_rad_s = 200.0;  // π/0.02 ≈ 157 rad/s
  expect_throw(p, "omega_c_rad_s");
  p = SisoParams(kG);
  p.period_s = -0.1;
  expect_throw(p, "period_s");
  p = SisoParams(kG);
  p.nominal_models.clear();
  expect_throw(p, "nominal_models");
  p = SisoParams(TransferFunction(Polynomial({1.0}), Polynomial({0.0, 1.0})));
  expect_throw(p, "nominal_models[0] must have no pole at s = 0");
  const FrequencyResponseObserver dut(SisoParams(kG));
  FrobState state;
  const std::array<double, 2> two{1.0, 2.0};
  EXPECT_THAT([&] { (void)dut.Step(state, 0.0, two); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("u must have 1 entries, got 2")));
}

}  // namespace
}  // namespace hpp
