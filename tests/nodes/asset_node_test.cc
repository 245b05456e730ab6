#include "asset_node/asset_node.h"
#include "tests/nodes/asset_reference_testing.h"

#include <gtest/gtest.h>

#include "bus/in_process_bus.h"
#include "host/topology.h"

namespace hpp {
namespace {

// An asset node on the in-process bus, fed by a test "plant" and "grid": its terminal power
// follows a new reference (visible one base step after it is written) and its FCR answers a
// frequency below the deadband with the droop closed form.
TEST(AssetNodeTest, FollowsReferenceAndAnswersFrequency) {
  const Scenario sc = LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml");
  const OperatingPoint op = InitialOperatingPoint(sc);
  InProcessBus bus(MakeBusConfig(sc));
  auto ref_out = bus.CreateWriter<msg::AssetReference>(AssetReferenceTopic(3001));
  auto f_out = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto meas_in = bus.CreateReader<msg::AssetMeasurement>(AssetMeasurementTopic(PlantId::kEss), "asset->plant");
  auto diag_in = bus.CreateReader<msg::AssetDiagnostics>(kTopicAssetDiagnostics, "recorder");
  AssetNode dut(MakeAssetNodeParams(sc, op, 3001), bus);
  const AssetOperatingPoint& a = op.asset(3001);
  double f_hz = 50.0;
  double p_last = 0.0, p_d_last = 0.0;
  for (int k = 0; k < 300; ++k) {  // 6 s of 20 ms ticks
    const SimTime t = SimTime::FromMilliseconds(20 * k);
    if (k % 5 == 0) {  // plant at 100 ms
      msg::AssetReference r = test_support::ReferenceOf(a, k >= 50 ? 1.0 : 0.0);
      ref_out.Write(r, t);
    }
    if (k == 200) f_hz = 49.8;  // inside the FFR deadband, outside the FCR one
    msg::GridFrequency f;
    f.id(kHppId);
    f.f_hz(f_hz);
    f_out.Write(f, t);
    dut.Tick(t);
    for (const auto& m : meas_in->Take(t + kDefaultBaseStep)) p_last = m.sample.p_mw();
    for (const auto& d : diag_in->Take(t + kDefaultBaseStep)) p_d_last = d.sample.p_d_mw();
    if (k == 190) {
      EXPECT_NEAR(p_last, a.p_setpoint_mw + 1.0, 0.01) << "setpoint step not followed";
    }
  }
  // FCR: -(0.2 - 0.1)/(50 R) * P_rated, R such that the reserve is full at 49.5 Hz.
  const double expected_fcr = a.reserve_up.fcr_mw * (0.2 - 0.1) / (0.5 - 0.1);
  EXPECT_NEAR(p_d_last, expected_fcr, 1e-3);
  EXPECT_NEAR(p_last, a.p_setpoint_mw + 1.0 + expected_fcr, 0.02);
}

}  // namespace
}  // namespace hpp
