#include "core/control/fcr_droop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

// 10 MW asset, droop 4 %, 50 Hz, DB 0.1 Hz: slope = P_rated/(f_n·R) = 10/(50·0.04) = 5 MW/Hz.
FcrDroopParams Example() {
  FcrDroopParams p;
  p.f_nominal_hz = 50.0;
  p.deadband_hz = 0.1;
  p.droop_pu = 0.04;
  p.p_rated_mw = 10.0;
  p.reserve_up_mw = 2.0;
  p.reserve_down_mw = 1.0;
  return p;
}

TEST(FcrDroopTest, ZeroInsideDeadbandOnBothSides) {
  const FcrDroop dut(Example());
  for (double f : {49.9, 49.95, 50.0, 50.05, 50.1}) EXPECT_EQ(dut.Compute(f), 0.0) << f;
}

TEST(FcrDroopTest, LinearOutsideDeadbandWithClosedFormSlope) {
  const FcrDroop dut(Example());
  const double slope_mw_per_hz = 10.0 / (50.0 * 0.04);
  // Under-frequency: positive response, (|Δf| − DB)·slope.
  EXPECT_NEAR(dut.Compute(49.8), (0.2 - 0.1) * slope_mw_per_hz, 1e-9);
  EXPECT_NEAR(dut.Compute(49.6), (0.4 - 0.1) * slope_mw_per_hz, 1e-9);
  // Over-frequency: negative.
  EXPECT_NEAR(dut.Compute(50.25), -(0.25 - 0.1) * slope_mw_per_hz, 1e-9);
  // Continuous at the deadband edge (no jump).
  EXPECT_NEAR(dut.Compute(49.9 - 1e-6), 1e-6 * slope_mw_per_hz, 1e-9);
}

TEST(FcrDroopTest, ClampedAtUpAndDownReserves) {
  const FcrDroop dut(Example());
  EXPECT_DOUBLE_EQ(dut.Compute(49.0), 2.0);   // asks 4.5 MW, up reserve 2 MW
  EXPECT_DOUBLE_EQ(dut.Compute(45.0), 2.0);
  EXPECT_DOUBLE_EQ(dut.Compute(51.0), -1.0);  // asks −4.5 MW, down reserve 1 MW
}

TEST(FcrDroopTest, HelperDroopGivesFullReserveAt49p5Hz) {
  auto p = Example();
  p.droop_pu = FcrDroop::DroopForFullActivation(50.0, 0.1, 10.0, 2.0);  // default 49.5 Hz
  // Closed form: (50 − 0.1 − 49.5)·10/(50·2) = 0.04.
  EXPECT_NEAR(p.droop_pu, 0.04, 1e-12);
  const FcrDroop dut(p);
  EXPECT_NEAR(dut.Compute(49.5), 2.0, 1e-9);
  EXPECT_LT(dut.Compute(49.5 + 0.01), 2.0 - 1e-3);  // not yet full just above
  EXPECT_NEAR(FcrDroop::DroopForFullActivation(50.0, 0.1, 10.0, 2.0, 50.5), 0.04, 1e-12);
  EXPECT_THROW(FcrDroop::DroopForFullActivation(50.0, 0.1, 10.0, 2.0, 49.95),
               std::invalid_argument);
  EXPECT_THROW(FcrDroop::DroopForFullActivation(50.0, 0.1, 10.0, 0.0), std::invalid_argument);
}

void ExpectThrowNaming(const FcrDroopParams& p, const char* name, const char* value) {
  try {
    FcrDroop dut(p);
    FAIL() << "expected throw for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(name));
    EXPECT_THAT(e.what(), HasSubstr(value));
  }
}

TEST(FcrDroopTest, InvalidParamsThrowNamingParameterAndValue) {
  auto p = Example();
  p.deadband_hz = 50.0;
  ExpectThrowNaming(p, "deadband_hz", "50");
  p = Example();
  p.deadband_hz = -0.1;
  ExpectThrowNaming(p, "deadband_hz", "-0.1");
  p = Example();
  p.droop_pu = -0.05;
  ExpectThrowNaming(p, "droop_pu", "-0.05");
  p = Example();
  p.reserve_up_mw = -1.0;
  ExpectThrowNaming(p, "reserve_up_mw", "-1");
  p = Example();
  p.reserve_down_mw = -2.0;
  ExpectThrowNaming(p, "reserve_down_mw", "-2");
  p = Example();
  p.p_rated_mw = 0.0;
  ExpectThrowNaming(p, "p_rated_mw", "0");
}

}  // namespace
}  // namespace hpp
