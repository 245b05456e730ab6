// Input checks of received samples: per message type a good sample passes, NaN / Inf / an
// out-of-range value is rejected naming the field; the lockstep stamp rules.
#include "bus/sample_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace hpp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

msg::ReserveVector Reserves(double ffr, double fcr, double frr) {
  msg::ReserveVector r;
  r.ffr_mw(ffr);
  r.fcr_mw(fcr);
  r.frr_mw(frr);
  return r;
}

msg::FfrTiming Timing() {
  msg::FfrTiming t;
  t.rise_s(0.5);
  t.duration_s(5.0);
  t.fall_s(5.0);
  return t;
}

msg::PlantReference GoodPlantReference() {
  msg::PlantReference m;
  m.id(1);
  m.stamp_ns(100);
  m.p_ref_mw(20.0);
  m.reserve_up(Reserves(1.0, 2.0, 3.0));
  m.reserve_down(Reserves(1.0, 2.0, 0.0));
  m.t_ffr(Timing());
  m.db_ffr_hz(0.3);
  m.db_fcr_hz(0.1);
  m.r_fcr_pu(0.04);
  m.p_offset_mw(-1.0);
  return m;
}

msg::AssetReference GoodAssetReference() {
  msg::AssetReference m;
  m.id(3001);
  m.p_ref_mw(-5.0);  // a charging battery
  m.reserve_up(Reserves(1.0, 2.0, 0.0));
  m.t_ffr(Timing());
  m.db_ffr_hz(0.3);
  m.db_fcr_hz(0.1);
  m.r_fcr_pu(0.0);  // not set: the asset keeps its own droop
  return m;
}

msg::AssetMeasurement GoodAssetMeasurement() {
  msg::AssetMeasurement m;
  m.p_mw(3.0);
  m.p_available_mw(4.0);
  m.p_min_mw(-4.0);
  m.soc_pu(0.5);
  m.status(msg::ASSET_STATUS_LIMITED);
  m.f_hz(49.9);
  return m;
}

msg::PlantMeasurement GoodPlantMeasurement() {
  msg::PlantMeasurement m;
  m.p_mw(30.0);
  m.p_available_mw(35.0);
  m.reserve_capability_up(Reserves(1.0, 1.0, 1.0));
  m.y_d_hat_mw(-0.5);
  return m;
}

msg::MeterSample GoodMeter() {
  msg::MeterSample m;
  m.p_mw(30.0);
  m.f_hz(50.02);
  return m;
}

msg::GridFrequency GoodFrequency() {
  msg::GridFrequency m;
  m.f_hz(50.0);
  return m;
}

void ExpectRejected(const SampleCheck& c, RejectReason reason, const std::string& field) {
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.reason, reason) << ToString(c.reason);
  EXPECT_EQ(std::string(c.field), field);
}

TEST(SampleValidation, GoodSamplesOfEveryTypePass) {
  EXPECT_TRUE(ValidateSample(GoodPlantReference()).ok());
  EXPECT_TRUE(ValidateSample(GoodAssetReference()).ok());
  EXPECT_TRUE(ValidateSample(GoodAssetMeasurement()).ok());
  EXPECT_TRUE(ValidateSample(GoodPlantMeasurement()).ok());
  EXPECT_TRUE(ValidateSample(GoodMeter()).ok());
  EXPECT_TRUE(ValidateSample(GoodFrequency()).ok());
  EXPECT_TRUE(ValidateSample(msg::OperatorCommand{}).ok());
  EXPECT_TRUE(ValidateSample(msg::AssetDiagnostics{}).ok());
  EXPECT_TRUE(ValidateSample(msg::PlantDiagnostics{}).ok());
  EXPECT_TRUE(ValidateSample(msg::Lifecycle{}).ok());
}

TEST(SampleValidation, PlantReference) {
  auto m = GoodPlantReference();
  m.p_ref_mw(kNaN);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "p_ref_mw");
  m = GoodPlantReference();
  m.reserve_down(Reserves(0.0, -kInf, 0.0));
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "reserve_down.fcr_mw");
  m = GoodPlantReference();
  m.reserve_up(Reserves(0.0, 0.0, -1.0));
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "reserve_up.frr_mw");
  m = GoodPlantReference();
  m.db_fcr_hz(5.0);  // the upper bound is exclusive
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "db_fcr_hz");
  m = GoodPlantReference();
  m.r_fcr_pu(-0.05);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "r_fcr_pu");
  m = GoodPlantReference();
  m.p_offset_mw(2e5);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "p_offset_mw");
  m = GoodPlantReference();
  msg::FfrTiming t = Timing();
  t.duration_s(-1.0);
  m.t_ffr(t);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "t_ffr.duration_s");
  m = GoodPlantReference();
  m.stamp_ns(-10);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "stamp_ns");
}

TEST(SampleValidation, AssetReference) {
  auto m = GoodAssetReference();
  m.p_ref_mw(kInf);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "p_ref_mw");
  m = GoodAssetReference();
  m.db_ffr_hz(-0.1);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "db_ffr_hz");
  m = GoodAssetReference();
  m.r_fcr_pu(kNaN);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "r_fcr_pu");
  m = GoodAssetReference();
  msg::FfrTiming t = Timing();
  t.rise_s(kNaN);
  m.t_ffr(t);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "t_ffr.rise_s");
}

TEST(SampleValidation, AssetMeasurement) {
  auto m = GoodAssetMeasurement();
  m.p_mw(kNaN);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "p_mw");
  m = GoodAssetMeasurement();
  m.soc_pu(1.0001);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "soc_pu");
  m = GoodAssetMeasurement();
  m.soc_pu(-0.01);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "soc_pu");
  m = GoodAssetMeasurement();
  m.f_hz(0.0);  // a meter that never measured
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "f_hz");
  m = GoodAssetMeasurement();
  m.status(static_cast<msg::AssetStatus>(17));
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "status");
  m = GoodAssetMeasurement();
  m.p_setpoint_mw(kNaN);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "p_setpoint_mw");
  m = GoodAssetMeasurement();
  m.soc_pu(0.0);
  EXPECT_TRUE(ValidateSample(m).ok()) << "the SOC bounds are inclusive";
  m.soc_pu(1.0);
  EXPECT_TRUE(ValidateSample(m).ok()) << "the SOC bounds are inclusive";
}

TEST(SampleValidation, PlantMeasurement) {
  auto m = GoodPlantMeasurement();
  m.y_d_hat_mw(-kInf);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "y_d_hat_mw");
  m = GoodPlantMeasurement();
  m.reserve_capability_down(Reserves(-2.0, 0.0, 0.0));
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "reserve_capability_down.ffr_mw");
  m = GoodPlantMeasurement();
  m.p_available_mw(-1.5e5);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "p_available_mw");
  m = GoodPlantMeasurement();
  m.p_ref_mw(kInf);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "p_ref_mw");
}

TEST(SampleValidation, MeterAndGridFrequency) {
  auto m = GoodMeter();
  m.f_hz(kNaN);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "f_hz");
  m = GoodMeter();
  m.f_hz(39.99);
  ExpectRejected(ValidateSample(m), RejectReason::kOutOfRange, "f_hz");
  m = GoodMeter();
  m.p_mw(kInf);
  ExpectRejected(ValidateSample(m), RejectReason::kNonFinite, "p_mw");
  auto f = GoodFrequency();
  f.f_hz(kInf);
  ExpectRejected(ValidateSample(f), RejectReason::kNonFinite, "f_hz");
  f.f_hz(70.01);
  ExpectRejected(ValidateSample(f), RejectReason::kOutOfRange, "f_hz");
  f.f_hz(kSampleBounds.f_min_hz);
  EXPECT_TRUE(ValidateSample(f).ok());
  f.f_hz(60.0);
  EXPECT_TRUE(ValidateSample(f).ok()) << "60 Hz systems are plausible";
}

TEST(SampleValidation, OperatorDiagnosticsAndLifecycle) {
  msg::OperatorCommand op;
  op.p_frr_set_mw(kNaN);
  ExpectRejected(ValidateSample(op), RejectReason::kNonFinite, "p_frr_set_mw");
  op.p_frr_set_mw(-1e6);
  ExpectRejected(ValidateSample(op), RejectReason::kOutOfRange, "p_frr_set_mw");
  msg::AssetDiagnostics ad;
  ad.p_fcr_mw(kInf);
  ExpectRejected(ValidateSample(ad), RejectReason::kNonFinite, "p_fcr_mw");
  msg::PlantDiagnostics pd;
  pd.frob_estimate_mw(kNaN);
  ExpectRejected(ValidateSample(pd), RejectReason::kNonFinite, "frob_estimate_mw");
  pd = msg::PlantDiagnostics{};
  pd.u_mw(3e5);
  ExpectRejected(ValidateSample(pd), RejectReason::kOutOfRange, "u_mw");
  msg::Lifecycle lc;
  lc.kind(static_cast<msg::LifecycleKind>(9));
  ExpectRejected(ValidateSample(lc), RejectReason::kOutOfRange, "kind");
  lc.kind(msg::LIFECYCLE_START);
  lc.run_end_ns(-1);
  ExpectRejected(ValidateSample(lc), RejectReason::kOutOfRange, "run_end_ns");
}

TEST(SampleValidation, TheRejectionCarriesTheBadValue) {
  auto m = GoodMeter();
  m.f_hz(123.5);
  EXPECT_DOUBLE_EQ(ValidateSample(m).value, 123.5);
  m.f_hz(kNaN);
  EXPECT_TRUE(std::isnan(ValidateSample(m).value));
}

TEST(SampleValidation, LockstepStampRules) {
  constexpr std::int64_t kEnd = 1'000'000'000;
  EXPECT_TRUE(CheckStamp(0, std::nullopt, kEnd).ok());
  EXPECT_TRUE(CheckStamp(20, 10, kEnd).ok());
  EXPECT_EQ(CheckStamp(kEnd, std::nullopt, kEnd).reason, RejectReason::kStampPastEnd);
  EXPECT_EQ(CheckStamp(kEnd + 5, 10, kEnd).reason, RejectReason::kStampPastEnd);
  EXPECT_EQ(CheckStamp(10, 10, kEnd).reason, RejectReason::kStampNotIncreasing) << "duplicate";
  EXPECT_EQ(CheckStamp(5, 10, kEnd).reason, RejectReason::kStampNotIncreasing) << "replay of an old stamp";
  EXPECT_TRUE(CheckStamp(kEnd - 1, kEnd - 2, kEnd).ok());
  EXPECT_TRUE(CheckStamp(std::numeric_limits<std::int64_t>::max() - 1, 0, std::numeric_limits<std::int64_t>::max()).ok())
      << "an unknown run end checks nothing";
  EXPECT_FALSE(kStampIsTickTime<msg::Lifecycle>);
  EXPECT_TRUE(kStampIsTickTime<msg::MeterSample>);
}

}  // namespace
}  // namespace hpp
