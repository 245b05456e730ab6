#include "core/plant_control/nominal_models.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

TEST(NominalModelsTest, DcGainIsOneForEveryAssetKindAndPlantModel) {
  for (AssetKind kind : {AssetKind::kWt, AssetKind::kPv, AssetKind::kEs}) {
    EXPECT_NEAR(NominalAssetModel(kind).DcGain(), 1.0, 1e-12) << ToString(kind);
    EXPECT_NEAR(NominalPlantModel(kind).DcGain(), 1.0, 1e-12) << ToString(kind);
  }
}

TEST(NominalModelsTest, WindAssetModelEqualsTheConverterTransferFunction) {
  const WtConverterTf tf = WtConverter::NominalTransferFunction();
  const TransferFunction dut = NominalAssetModel(AssetKind::kWt);
  for (double w : {0.01, 0.3, 3.0, 30.0, 387.0, 3000.0}) {
    const std::complex<double> s(0.0, w);
    std::complex<double> num = 0.0, den = 0.0, p = 1.0;
    for (std::size_t i = 0; i < std::max(tf.num.size(), tf.den.size()); ++i) {
      if (i < tf.num.size()) num += tf.num[i] * p;
      if (i < tf.den.size()) den += tf.den[i] * p;
      p *= s;
    }
    EXPECT_NEAR(std::abs(dut.FreqResponse(w) - num / den), 0.0, 1e-12 * std::abs(num / den)) << w;
  }
  EXPECT_EQ(dut.order(), 5);
}

TEST(NominalModelsTest, PvAndEssModelsMatchTheirLagsInClosedForm) {
  NominalAssetParams p;
  p.pv_current_time_constant_s = 0.03;
  p.es_order_time_constant_s = 0.01;
  p.es_current_time_constant_s = 0.05;
  p.setpoint_lag_s = 0.2;
  const double w = 7.0;
  const std::complex<double> jw(0.0, w);
  const std::complex<double> pv = 1.0 / (0.03 * jw + 1.0);
  const std::complex<double> es = 1.0 / ((0.01 * jw + 1.0) * (0.05 * jw + 1.0));
  const std::complex<double> ca1 = 1.0 / (0.2 * jw + 1.0);
  EXPECT_NEAR(std::abs(NominalAssetModel(AssetKind::kPv, p).FreqResponse(w) - pv), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(NominalAssetModel(AssetKind::kEs, p).FreqResponse(w) - es), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(NominalSetpointLag(p).FreqResponse(w) - ca1), 0.0, 1e-14);
  // G_n = C_A1·G_A (D = 1, C_A2 = 1).
  EXPECT_NEAR(std::abs(NominalPlantModel(AssetKind::kEs, p).FreqResponse(w) - ca1 * es), 0.0, 1e-14);
  EXPECT_EQ(NominalPlantModel(AssetKind::kPv, p).order(), 2);
  EXPECT_EQ(NominalPlantModel(AssetKind::kEs, p).order(), 3);
}

TEST(NominalModelsTest, ClosedLoopModelHasUnitDcGainAndMatchesEq10) {
  const TransferFunction g = NominalPlantModel(AssetKind::kEs);
  const double kp = 0.4, ki = 1.7;
  const TransferFunction dut = ClosedLoopPlantModel(g, kp, ki);
  EXPECT_NEAR(dut.DcGain(), 1.0, 1e-12);
  for (double w : {0.1, 1.0, 10.0}) {
    const std::complex<double> jw(0.0, w);
    const std::complex<double> l = (kp + ki / jw) * g.FreqResponse(w);
    EXPECT_NEAR(std::abs(dut.FreqResponse(w) - l / (1.0 + l)), 0.0, 1e-12) << w;
  }
}

TEST(NominalModelsTest, TunedPlantGainsMeetCrossoverAndPhaseMargin) {
  for (AssetKind kind : {AssetKind::kWt, AssetKind::kPv, AssetKind::kEs}) {
    const PiTuningResult r = TunedPlantGains(NominalPlantModel(kind));
    ASSERT_TRUE(r.feasible) << ToString(kind) << ": " << r.message;
    EXPECT_GT(r.kp, 0.0);
    EXPECT_GT(r.ki, 0.0);
    // Independent check of the loop: |L(jω_gc)| = 1, 180° + arg L = 150° at ω_gc = 2π·0.25.
    const double wgc = 2.0 * kPi * 0.25;
    const std::complex<double> l =
        (r.kp + r.ki / std::complex<double>(0.0, wgc)) * NominalPlantModel(kind).FreqResponse(wgc);
    EXPECT_NEAR(std::abs(l), 1.0, 1e-9) << ToString(kind);
    EXPECT_NEAR(180.0 + std::arg(l) * 180.0 / kPi, 150.0, 1e-6) << ToString(kind);
  }
}

TEST(NominalModelsTest, ReducedWindModelIsTheMscLoopAndCloseToTheFullOneBelowNyquist) {
  // Nominal δ: the MSC loop is exactly 10/(s + 10).
  const TransferFunction red = ReducedAssetModel(AssetKind::kWt);
  for (double w : {0.1, 1.0, 10.0, 100.0}) {
    const std::complex<double> expected = 10.0 / (std::complex<double>(0.0, w) + 10.0);
    EXPECT_NEAR(std::abs(red.FreqResponse(w) - expected), 0.0, 1e-12) << w;
  }
  // Dropping the DC-voltage loop changes G_n by less than 0.005 up to π/T_s (T_s = 0.1 s).
  const TransferFunction full = NominalPlantModel(AssetKind::kWt);
  const TransferFunction dut = ReducedPlantModel(AssetKind::kWt);
  double worst = 0.0;
  for (double w : LogSpace(0.01, kPi / 0.1, 200)) worst = std::max(worst, std::abs(full.FreqResponse(w) - dut.FreqResponse(w)));
  EXPECT_LT(worst, 0.005);
  EXPECT_GT(worst, 0.0);
  EXPECT_NEAR(dut.DcGain(), 1.0, 1e-12);
  // PV and ES reduced models are the exact ones.
  EXPECT_EQ(ReducedPlantModel(AssetKind::kEs).order(), NominalPlantModel(AssetKind::kEs).order());
  EXPECT_NEAR(std::abs(ReducedPlantModel(AssetKind::kPv).FreqResponse(3.0) -
                       NominalPlantModel(AssetKind::kPv).FreqResponse(3.0)), 0.0, 1e-15);
}

TEST(NominalModelsTest, BadParametersThrowWithTheirNames) {
  NominalAssetParams p;
  p.setpoint_lag_s = -0.2;
  try {
    (void)NominalPlantModel(AssetKind::kPv, p);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("setpoint_lag_s"));
    EXPECT_THAT(e.what(), HasSubstr("-0.2"));
  }
  p = {};
  p.es_current_time_constant_s = 0.0;
  EXPECT_THROW((void)NominalAssetModel(AssetKind::kEs, p), std::invalid_argument);
  try {
    (void)ClosedLoopPlantModel(NominalPlantModel(AssetKind::kEs), -1.0, 1.0);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("kp"));
  }
  EXPECT_EQ(ParseAssetKind("pv"), AssetKind::kPv);
  EXPECT_THAT([] { (void)ParseAssetKind("hydro"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("hydro")));
}

}  // namespace
}  // namespace hpp
