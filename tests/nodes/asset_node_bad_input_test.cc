// An asset node fed NaN setpoints and NaN/Inf frequency samples (SPEC §9): the reader rejects
// and counts them, the node keeps finite outputs and holds its last valid inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "asset_node/asset_node.h"
#include "tests/nodes/asset_reference_testing.h"
#include "bus/in_process_bus.h"
#include "host/topology.h"

namespace hpp {
namespace {

TEST(AssetNodeBadInput, NanSetpointsAndFrequenciesAreRejectedAndTheLastValidValuesHeld) {
  const Scenario sc = LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml");
  const OperatingPoint op = InitialOperatingPoint(sc);
  InProcessBus bus(MakeBusConfig(sc));
  auto ref_out = bus.CreateWriter<msg::AssetReference>(AssetReferenceTopic(3001));
  auto f_out = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto meas_in = bus.CreateReader<msg::AssetMeasurement>(AssetMeasurementTopic(PlantId::kEss), "recorder");
  AssetNode dut(MakeAssetNodeParams(sc, op, 3001), bus);
  const AssetOperatingPoint& a = op.asset(3001);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  int bad_refs = 0, bad_freqs = 0;
  double p_last = 0.0;
  bool all_finite = true;
  for (int k = 0; k < 300; ++k) {  // 6 s of 20 ms ticks
    const SimTime t = SimTime::FromMilliseconds(20 * k);
    if (k % 5 == 0) {  // plant at 100 ms: a valid step to +1 MW, then NaN setpoints from 2 s on
      msg::AssetReference r = test_support::ReferenceOf(a, 1.0);
      if (k >= 100) r.p_ref_mw(nan);
      ref_out.Write(r, t);
      if (k >= 100) ++bad_refs;
    }
    msg::GridFrequency f;
    f.id(kHppId);
    // From 3 s on every frequency sample is NaN or Inf: without the checks the FCR droop of
    // the asset would integrate it.
    f.f_hz(k >= 150 ? (k % 2 == 0 ? nan : inf) : 50.0);
    if (k >= 150) ++bad_freqs;
    f_out.Write(f, t);
    dut.Tick(t);
    for (const auto& m : meas_in->TakeArrivedRaw()) {
      all_finite = all_finite && std::isfinite(m.p_mw()) && std::isfinite(m.f_hz()) && std::isfinite(m.soc_pu());
      p_last = m.p_mw();
    }
  }
  EXPECT_TRUE(all_finite) << "the node's outputs stay finite";
  EXPECT_NEAR(p_last, a.p_setpoint_mw + 1.0, 0.02) << "the last valid setpoint is held, frequency 50 Hz held";
  const BusStats stats = bus.Stats();
  EXPECT_EQ(stats.topics.at(kTopicAssetReference).rejected, static_cast<std::uint64_t>(bad_refs));
  EXPECT_EQ(stats.topics.at(kTopicGridFrequency).rejected, static_cast<std::uint64_t>(bad_freqs));
}

}  // namespace
}  // namespace hpp
