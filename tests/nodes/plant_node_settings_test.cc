// Run-time FC settings at the plant node: a new HPPC reference whose FC settings differ in any
// field the assets' frequency controllers use must rebuild the model-based estimator's copies of
// them (plant_node.cc, "settings changed"). The FFR timing alone was once forgotten.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bus/in_process_bus.h"
#include "host/topology.h"
#include "plant_node/plant_node.h"

namespace hpp {
namespace {

SimTime Ms(std::int64_t ms) { return SimTime::FromMilliseconds(ms); }

Scenario Small() {
  return LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml", {"duration_s=60", "events=[]"});
}

// Which FFR timing the test plant's HPPC sends, and from when.
struct TimingRun {
  FfrTiming first;
  FfrTiming later;
  SimTime change_at = Ms(3000);  // the later timing is written from this tick on
  SimTime f_low_from = kZeroTime;  // the PoC frequency is f_low from here (nominal before)
};

constexpr double kFLowHz = 49.5;  // below f_n − DB_FFR = 49.7 Hz: the FFR shot fires

// The ESS plant node alone on a bus, fed a PoC meter sample and an HPPC reference every 100 ms;
// returns the model-based estimate ŷ_d,model of each tick (ms -> MW) from its diagnostics.
std::map<std::int64_t, double> EstimateOf(const TimingRun& run) {
  const Scenario sc = Small();
  const OperatingPoint op = InitialOperatingPoint(sc);
  InProcessBus bus(MakeBusConfig(sc));
  const PlantId plant = PlantId::kEss;
  auto ref_out = bus.CreateWriter<msg::PlantReference>(PlantReferenceTopic(plant));
  auto meter_out = bus.CreateWriter<msg::MeterSample>(MeterSampleTopic(PlantEntityId(plant)));
  auto diag_in = bus.CreateReader<msg::PlantDiagnostics>(kTopicPlantDiagnostics, "recorder");
  PlantNode dut(MakePlantNodeParams(sc, op, plant), bus);
  const msg::PlantReference base = InitialPlantReference(sc, op, plant);
  EXPECT_GT(base.reserve_up().ffr_mw(), 0.0);  // the ESS holds the FFR reserve (else nothing to see)
  std::map<std::int64_t, double> y;
  for (SimTime t = kZeroTime; t < Ms(8000); t = t + Ms(100)) {
    msg::PlantReference r = base;
    const FfrTiming& timing = t >= run.change_at ? run.later : run.first;
    msg::FfrTiming m;
    m.rise_s(timing.rise_s);
    m.duration_s(timing.duration_s);
    m.fall_s(timing.fall_s);
    r.t_ffr(m);
    ref_out.Write(r, t);
    msg::MeterSample s;
    s.id(PlantEntityId(plant));
    s.p_mw(op.hpp.plant[static_cast<std::size_t>(plant)].p_ref_mw);
    s.f_hz(t >= run.f_low_from ? kFLowHz : sc.grid.power_system.f_nominal_hz);
    meter_out.Write(s, t);
    dut.Tick(t);
    for (const auto& d : diag_in->Take(t + kDefaultBaseStep)) y[d.sample.stamp_ns() / 1'000'000] = d.sample.y_d_model_mw();
  }
  return y;
}

TEST(PlantNodeSettings, AnFfrTimingChangeAloneRebuildsTheModelBasedEstimator) {
  const FfrTiming slow{2.0, 10.0, 5.0};
  const FfrTiming fast{0.5, 1.5, 0.5};
  // A: the FFR shot runs with the slow timing, the HPPC switches to the fast one at 3 s.
  const auto changed = EstimateOf({slow, fast});
  // B: the slow timing throughout.
  const auto kept = EstimateOf({slow, slow});
  // C: the fast timing throughout, the frequency drops only when A's estimator is rebuilt.
  const TimingRun fresh_run{fast, fast, Ms(3000), Ms(3100)};
  const auto fresh = EstimateOf(fresh_run);

  // Before the change the two runs agree, and the shot is well under way (the estimate is not 0).
  for (std::int64_t ms = 0; ms <= 3000; ms += 100) EXPECT_EQ(changed.at(ms), kept.at(ms)) << ms;
  ASSERT_GT(std::abs(kept.at(3000)), 0.1);

  // A sample written at t is seen at the next tick. The reference written at 3.0 s is taken at
  // the 3.1 s tick and the rebuilt estimator (FFR armed, dynamics at rest) steps first at 3.2 s.
  // From then on A is an estimator built fresh with the fast timing: exactly C, whose estimator
  // sat at rest at f_n until the meter sample written at 3.1 s, seen at 3.2 s too.
  int differs_from_kept = 0;
  for (std::int64_t ms = 3200; ms < 8000; ms += 100) {
    EXPECT_DOUBLE_EQ(changed.at(ms), fresh.at(ms)) << ms;
    differs_from_kept += changed.at(ms) != kept.at(ms);
  }
  // And that is visible: with the old timing kept (the bug) A would equal B.
  EXPECT_GT(differs_from_kept, 40);
}

}  // namespace
}  // namespace hpp
