#include "asset_node/asset_device.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/control/asset_controller.h"

namespace hpp {
namespace {

Scenario Small() { return LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml"); }

// Every device kind, driven through its asset controller, settles at a new setpoint within a
// few time constants of C_A1 (0.1 s) plus the device lags, and starts in steady state.
class AssetDeviceTest : public ::testing::TestWithParam<PlantId> {};

TEST_P(AssetDeviceTest, FollowsSetpointStepThroughController) {
  const Scenario sc = Small();
  const PlantId plant = GetParam();
  const AssetGroupSpec& g = sc.plant(plant).assets;
  AssetDevice dut(AssetKindOf(plant), g);
  const double p0 = 0.5 * g.rated_mw, p1 = 0.8 * g.rated_mw;
  dut.Initialise(p0);
  EXPECT_NEAR(dut.output().p_mw, p0, 1e-3 * g.rated_mw);
  AssetControllerParams cp = g.controller;
  cp.fc.p_rated_mw = g.rated_mw;
  const AssetController controller(cp);
  AssetControllerState cs;
  controller.Reset(cs, p0);
  const double dt = 1e-3;
  for (int k = 0; k < 2000; ++k) {  // 2 s
    AssetControllerInput in;
    in.setpoint_mw = p1;
    in.setpoint_received = k == 0;
    in.f_hz = 50.0;
    in.p_available_mw = dut.output().p_available_mw;
    const auto out = controller.Step(cs, in, dt);
    dut.Step(out.p_order_mw, k * dt, dt);
  }
  EXPECT_NEAR(dut.output().p_mw, std::min(p1, dut.output().p_available_mw), 0.01 * g.rated_mw);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, AssetDeviceTest, ::testing::Values(PlantId::kWpp, PlantId::kSpp, PlantId::kEss));

}  // namespace
}  // namespace hpp
