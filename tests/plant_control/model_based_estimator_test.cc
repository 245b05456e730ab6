#include "core/plant_control/model_based_estimator.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

AssetFcSettings FcrOnly(double fcr_up_mw) {
  AssetFcSettings s;
  s.p_rated_mw = 5.0;
  s.reserve_up.fcr_mw = fcr_up_mw;
  s.reserve_down.fcr_mw = fcr_up_mw;
  return s;  // DB_FCR 0.1 Hz, full activation at 49.5 Hz, FFR reserve 0
}

// SPEC §6 droop, closed form for full activation at 49.5 Hz: P = reserve·(|Δf| − DB)/(0.5 − DB).
double DroopClosedForm(double reserve_mw, double f_hz) {
  const double beyond = std::abs(f_hz - 50.0) - 0.1;
  return beyond <= 0.0 ? 0.0 : std::min(reserve_mw, reserve_mw * beyond / 0.4);
}

TEST(ModelBasedEstimatorTest, SteadyStateEqualsTheSumOfDroopClosedForms) {
  ModelBasedEstimatorParams p;
  p.asset_fc = {FcrOnly(0.4), FcrOnly(0.6), FcrOnly(1.0)};
  const ModelBasedEstimator dut(p);
  ModelBasedEstimatorState st;
  dut.Reset(st);
  ModelBasedEstimate e;
  for (int k = 0; k < 100; ++k) e = dut.Step(st, 49.8, 0.1);
  const double expected = DroopClosedForm(0.4, 49.8) + DroopClosedForm(0.6, 49.8) + DroopClosedForm(1.0, 49.8);
  EXPECT_NEAR(expected, 0.5, 1e-12);
  EXPECT_NEAR(e.p_d_sum_mw, expected, 1e-12);
  EXPECT_NEAR(e.y_d_model_mw, expected, 1e-9);
  // Inside the deadband nothing.
  for (int k = 0; k < 100; ++k) e = dut.Step(st, 49.95, 0.1);
  EXPECT_NEAR(e.y_d_model_mw, 0.0, 1e-9);
}

TEST(ModelBasedEstimatorTest, FollowsTheNominalDynamicsAfterAFrequencyStep) {
  // With a single first-order asset model 1/(τs + 1) and ZOH, the estimate after k periods is
  // P·(1 − e^{−kT/τ}) exactly.
  ModelBasedEstimatorParams p;
  p.asset_fc = {FcrOnly(1.0)};
  p.asset_model = TransferFunction::FirstOrderLag(0.3);
  p.method = DiscretizationMethod::kZoh;
  const ModelBasedEstimator dut(p);
  ModelBasedEstimatorState st;
  dut.Reset(st);
  const double target = DroopClosedForm(1.0, 49.7);
  for (int k = 0; k < 20; ++k) {
    const double y = dut.Step(st, 49.7, 0.1).y_d_model_mw;  // ZOH: y[k] from inputs up to k−1
    EXPECT_NEAR(y, target * (1.0 - std::exp(-k * 0.1 / 0.3)), 1e-12) << k;
  }
}

TEST(ModelBasedEstimatorTest, MalfunctionIsInvisibleSoItOverestimatesByThatShare) {
  ModelBasedEstimatorParams p;
  p.asset_fc = {FcrOnly(0.4), FcrOnly(0.6), FcrOnly(1.0)};
  p.asset_fc[1].malfunction = true;  // the real asset 1 does nothing; the estimator cannot know
  const ModelBasedEstimator dut(p);
  ModelBasedEstimatorState st;
  dut.Reset(st);
  // Ground truth: the real asset FCs with the malfunction flag.
  std::vector<AssetFc> real;
  std::vector<AssetFcState> real_st(3);
  for (const auto& s : p.asset_fc) real.emplace_back(s);
  double truth = 0.0;
  ModelBasedEstimate e;
  for (int k = 0; k < 100; ++k) {
    e = dut.Step(st, 49.8, 0.1);
    truth = 0.0;
    for (std::size_t i = 0; i < 3; ++i) truth += real[i].Step(real_st[i], 49.8, 0.1).p_d_mw;
  }
  EXPECT_NEAR(truth, DroopClosedForm(0.4, 49.8) + DroopClosedForm(1.0, 49.8), 1e-12);
  EXPECT_NEAR(e.y_d_model_mw - truth, DroopClosedForm(0.6, 49.8), 1e-9);
}

TEST(ModelBasedEstimatorTest, IncludesTheFfrShot) {
  AssetFcSettings s = FcrOnly(0.0);
  s.reserve_up.ffr_mw = 2.0;
  ModelBasedEstimatorParams p;
  p.asset_fc = {s};
  const ModelBasedEstimator dut(p);
  ModelBasedEstimatorState st;
  dut.Reset(st);
  double peak = 0.0;
  for (int k = 0; k < 40; ++k) peak = std::max(peak, dut.Step(st, 49.6, 0.1).p_d_sum_mw);
  EXPECT_NEAR(peak, 2.0, 1e-12);  // full trapezoid height during the 5 s plateau
}

TEST(ModelBasedEstimatorTest, RejectsBadParametersAndUnresetState) {
  ModelBasedEstimatorParams p;
  EXPECT_THAT([&] { ModelBasedEstimator dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("asset_fc")));
  p.asset_fc = {FcrOnly(1.0)};
  p.period_s = 0.0;
  EXPECT_THAT([&] { ModelBasedEstimator dut(p); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("period_s")));
  p.period_s = 0.1;
  const ModelBasedEstimator dut(p);
  ModelBasedEstimatorState st;  // not Reset
  EXPECT_THAT([&] { (void)dut.Step(st, 50.0, 0.1); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("Reset")));
}

}  // namespace
}  // namespace hpp
