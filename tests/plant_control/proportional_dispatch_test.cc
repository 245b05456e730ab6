#include "core/plant_control/proportional_dispatch.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hpp {
namespace {

using ::testing::HasSubstr;

double SumSetpoints(const std::vector<AssetDispatch>& d) {
  double s = 0.0;
  for (const auto& a : d) s += a.p_setpoint_mw;
  return s;
}

TEST(ProportionalDispatchTest, ConservesEveryTotal) {
  const std::vector<PowerCapability> assets = {{1.3, 0.0}, {2.9, 0.0}, {0.7, 0.0}, {3.1, 0.0}};
  std::vector<AssetDispatch> out(assets.size());
  Reserve up{0.31, 0.77, 1.13};
  Reserve down{0.21, 0.5, 0.9};
  DispatchProportional(6.37, up, down, assets, out);
  double s_ffr = 0.0, s_fcr = 0.0, s_frr = 0.0, d_ffr = 0.0, d_fcr = 0.0, d_frr = 0.0;
  for (const auto& a : out) {
    s_ffr += a.reserve_up.ffr_mw;
    s_fcr += a.reserve_up.fcr_mw;
    s_frr += a.reserve_up.frr_mw;
    d_ffr += a.reserve_down.ffr_mw;
    d_fcr += a.reserve_down.fcr_mw;
    d_frr += a.reserve_down.frr_mw;
  }
  EXPECT_NEAR(SumSetpoints(out), 6.37, 1e-14);
  EXPECT_NEAR(s_ffr, 0.31, 1e-15);
  EXPECT_NEAR(s_fcr, 0.77, 1e-15);
  EXPECT_NEAR(s_frr, 1.13, 1e-15);
  EXPECT_NEAR(d_ffr, 0.21, 1e-15);
  EXPECT_NEAR(d_fcr, 0.5, 1e-15);
  EXPECT_NEAR(d_frr, 0.9, 1e-15);
}

TEST(ProportionalDispatchTest, SplitsInProportionToAvailablePower) {
  const std::vector<PowerCapability> assets = {{1.0, 0.0}, {3.0, 0.0}, {4.0, 0.0}};
  std::vector<AssetDispatch> out(3);
  DispatchProportional(4.0, Reserve{0.8, 1.6, 0.0}, Reserve{}, assets, out);
  EXPECT_NEAR(out[0].p_setpoint_mw, 0.5, 1e-15);
  EXPECT_NEAR(out[1].p_setpoint_mw, 1.5, 1e-15);
  EXPECT_NEAR(out[2].p_setpoint_mw, 2.0, 1e-15);
  EXPECT_NEAR(out[1].reserve_up.ffr_mw, 0.3, 1e-15);
  EXPECT_NEAR(out[2].reserve_up.fcr_mw, 0.8, 1e-15);
  EXPECT_EQ(out[0].reserve_down.fcr_mw, 0.0);
}

TEST(ProportionalDispatchTest, ZeroAvailabilitySplitsEquallyWithoutDividingByZero) {
  const std::vector<PowerCapability> assets = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
  std::vector<AssetDispatch> out(4);
  DispatchProportional(2.0, Reserve{0.4, 0.0, 0.0}, Reserve{}, assets, out);
  for (const auto& a : out) {
    EXPECT_TRUE(std::isfinite(a.p_setpoint_mw));
    EXPECT_NEAR(a.p_setpoint_mw, 0.5, 1e-15);
    EXPECT_NEAR(a.reserve_up.ffr_mw, 0.1, 1e-15);
  }
  // One asset with zero availability among others gets nothing.
  const std::vector<PowerCapability> mixed = {{0.0, 0.0}, {2.0, 0.0}, {-1.0, 0.0}};
  std::vector<AssetDispatch> out2(3);
  DispatchProportional(1.0, Reserve{}, Reserve{}, mixed, out2);
  EXPECT_EQ(out2[0].p_setpoint_mw, 0.0);
  EXPECT_EQ(out2[2].p_setpoint_mw, 0.0);  // a negative capability counts as 0
  EXPECT_NEAR(out2[1].p_setpoint_mw, 1.0, 1e-15);
}

TEST(ProportionalDispatchTest, EssChargingSplitsByChargeCapability) {
  // Discharge limits equal, charge limits 1 : 3 (e.g. one unit near its SOC maximum).
  const std::vector<PowerCapability> assets = {{2.0, 1.0}, {2.0, 3.0}};
  std::vector<AssetDispatch> out(2);
  DispatchProportional(-2.0, Reserve{}, Reserve{0.0, 1.2, 0.0}, assets, out);
  EXPECT_NEAR(out[0].p_setpoint_mw, -0.5, 1e-15);
  EXPECT_NEAR(out[1].p_setpoint_mw, -1.5, 1e-15);
  // Down reserve weights (A + C) = 3 : 5.
  EXPECT_NEAR(out[0].reserve_down.fcr_mw, 1.2 * 3.0 / 8.0, 1e-15);
  EXPECT_NEAR(out[1].reserve_down.fcr_mw, 1.2 * 5.0 / 8.0, 1e-15);
  // Discharging uses the discharge limits: equal split.
  DispatchProportional(2.0, Reserve{}, Reserve{}, assets, out);
  EXPECT_NEAR(out[0].p_setpoint_mw, 1.0, 1e-15);
  EXPECT_NEAR(out[1].p_setpoint_mw, 1.0, 1e-15);
}

TEST(ProportionalDispatchTest, RejectsMismatchedSizesAndNonFiniteInputs) {
  const std::vector<PowerCapability> assets = {{1.0, 0.0}, {1.0, 0.0}};
  std::vector<AssetDispatch> out(1);
  EXPECT_THAT([&] { DispatchProportional(1.0, Reserve{}, Reserve{}, assets, out); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("out.size()")));
  std::vector<AssetDispatch> out2(2);
  EXPECT_THAT([&] { DispatchProportional(NAN, Reserve{}, Reserve{}, assets, out2); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("u_mw")));
  // No assets: nothing to write, no throw.
  DispatchProportional(1.0, Reserve{}, Reserve{}, std::span<const PowerCapability>(),
                       std::span<AssetDispatch>());
}

}  // namespace
}  // namespace hpp
