// Scenario faults executed by the nodes (SPEC §9), in process: asset nodes (malfunction, trip,
// wind/irradiance drop), the grid node (meter freeze/bias), the links (outage, loss burst, delay
// step) and the fallbacks of the asset and plant controllers without new references.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "asset_node/asset_node.h"
#include "tests/nodes/asset_reference_testing.h"
#include "bus/in_process_bus.h"
#include "grid_node/grid_node.h"
#include "host/topology.h"
#include "plant_node/plant_node.h"

namespace hpp {
namespace {

// The small benchmark, 60 s, with only the given events (the shipped ones lie after 60 s).
Scenario Small(const std::vector<std::string>& overrides) {
  std::vector<std::string> all = {"duration_s=60", "events=[]"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml", all);
}

SimTime Ms(std::int64_t ms) { return SimTime::FromMilliseconds(ms); }

using test_support::ReferenceOf;

// All asset nodes of a scenario on one bus, driven by a test plant (references every 100 ms)
// and a test grid (frequency every 20 ms). Keeps the latest measurement and diagnostics.
struct AssetRig {
  explicit AssetRig(const Scenario& s)
      : sc(s),
        op(InitialOperatingPoint(sc)),
        bus(MakeBusConfig(sc)),
        ref_out(bus, [](std::uint32_t id) { return AssetReferenceTopic(id); }),
        f_out(bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency)),
        meas_in(bus, "asset->plant"),
        diag_in(bus.CreateReader<msg::AssetDiagnostics>(kTopicAssetDiagnostics, "recorder")) {
    for (const auto& a : sc.Assets()) nodes.push_back(std::make_unique<AssetNode>(MakeAssetNodeParams(sc, op, a.id), bus));
  }
  // One 20 ms tick at t.
  void Tick(SimTime t, double f_hz, double offset_mw = 0.0) {
    if (t.ns() % Ms(100).ns() == 0) {
      for (const auto& a : op.assets) {
        msg::AssetReference r = ReferenceOf(a, offset_mw);
        ref_out.Write(r, t);
      }
    }
    msg::GridFrequency f;
    f.id(kHppId);
    f.f_hz(f_hz);
    f_out.Write(f, t);
    for (auto& n : nodes) n->Tick(t);
    for (const auto& m : meas_in.Take(t + kDefaultBaseStep)) meas[m.sample.id()] = m.sample;
    for (const auto& d : diag_in->Take(t + kDefaultBaseStep)) diag[d.sample.id()] = d.sample;
  }
  // Ticks from `from` (inclusive) to `to` (exclusive).
  void Run(SimTime from, SimTime to, double f_hz, double offset_mw = 0.0) {
    for (SimTime t = from; t < to; t = t + Ms(20)) Tick(t, f_hz, offset_mw);
  }

  Scenario sc;
  OperatingPoint op;
  InProcessBus bus;
  test_support::RoutedWriter<msg::AssetReference> ref_out;
  Writer<msg::GridFrequency> f_out;
  test_support::AllAssetMeasurements meas_in;
  std::shared_ptr<Reader<msg::AssetDiagnostics>> diag_in;
  std::vector<std::unique_ptr<AssetNode>> nodes;
  std::map<std::uint32_t, msg::AssetMeasurement> meas;
  std::map<std::uint32_t, msg::AssetDiagnostics> diag;
};

// FCR of an asset at f (between the FCR deadband and full activation at 49.5 Hz).
double FcrAt(const AssetOperatingPoint& a, double f_hz) { return a.reserve_up.fcr_mw * (50.0 - f_hz - 0.1) / (0.5 - 0.1); }

// ---- asset faults -----------------------------------------------------------------------------

TEST(NodeFaultsTest, MalfunctionSilencesExactlyTheChosenAssets) {
  // round(0.5 * 7) = 4 of the 7 assets of the HPP, from 2 s to 4 s.
  AssetRig rig(Small({"events=[{at_s: 2, kind: fc_malfunction, plant: all, fraction: 0.5, until_s: 4}]"}));
  const std::vector<std::uint32_t> chosen = rig.sc.faults.at(0).asset_ids();
  ASSERT_EQ(chosen.size(), 4u);
  auto is_chosen = [&](std::uint32_t id) { return std::find(chosen.begin(), chosen.end(), id) != chosen.end(); };
  const double f = 49.8;
  rig.Run(kZeroTime, Ms(3000), f);
  int checked_live = 0;
  for (const auto& a : rig.op.assets) {
    const auto& d = rig.diag.at(a.info.id);
    EXPECT_EQ(d.malfunction(), is_chosen(a.info.id)) << a.info.name;
    if (is_chosen(a.info.id)) {
      EXPECT_EQ(d.p_d_mw(), 0.0) << a.info.name;
      EXPECT_EQ(d.p_fcr_mw(), 0.0) << a.info.name;
      // The asset delivers its setpoint only (the plant is not told).
      EXPECT_NEAR(rig.meas.at(a.info.id).p_mw(), a.p_setpoint_mw, 0.01) << a.info.name;
    } else if (a.reserve_up.fcr_mw > 0.0) {
      EXPECT_NEAR(d.p_d_mw(), FcrAt(a, f), 1e-3) << a.info.name;
      ++checked_live;
    }
  }
  EXPECT_GE(checked_live, 1);  // at most the two PVs (no FCR reserve) are left out
  // After until_s the FC is back on every asset.
  rig.Run(Ms(3000), Ms(4500), f);
  for (const auto& a : rig.op.assets) {
    EXPECT_FALSE(rig.diag.at(a.info.id).malfunction()) << a.info.name;
    if (a.reserve_up.fcr_mw > 0.0) {
      EXPECT_NEAR(rig.diag.at(a.info.id).p_d_mw(), FcrAt(a, f), 1e-3) << a.info.name;
    }
  }
}

TEST(NodeFaultsTest, TripDisconnectsAndReconnects) {
  AssetRig rig(Small({"events=[{at_s: 2, kind: asset_trip, assets: [wt01, es02], until_s: 4}]"}));
  const double f = 49.8;
  rig.Run(kZeroTime, Ms(2000), f);
  for (std::uint32_t id : {1001u, 3002u}) EXPECT_GT(rig.meas.at(id).p_mw(), 0.5);
  rig.Run(Ms(2000), Ms(3000), f);
  for (std::uint32_t id : {1001u, 3002u}) {
    const auto& m = rig.meas.at(id);
    EXPECT_EQ(m.p_mw(), 0.0);
    EXPECT_EQ(m.p_available_mw(), 0.0);
    EXPECT_EQ(m.p_min_mw(), 0.0);
    EXPECT_EQ(m.status(), msg::ASSET_STATUS_TRIPPED);
    EXPECT_EQ(rig.diag.at(id).p_d_mw(), 0.0);
  }
  EXPECT_NE(rig.meas.at(1002).status(), msg::ASSET_STATUS_TRIPPED);  // others untouched
  EXPECT_GT(rig.meas.at(1002).p_mw(), 0.5);
  // Reconnected at 4 s: back to setpoint + FCR within 3 s.
  // Reconnected at 4 s from zero order: the battery is back at setpoint + FCR within 3 s; the
  // WT's converter picks up at once but its rotor, which idled at zero order (pitched out),
  // sags while the pitch comes back, so it takes longer.
  rig.Run(Ms(3000), Ms(4000), f);
  rig.Run(Ms(4000), Ms(5000), f);
  EXPECT_GT(rig.meas.at(1001).p_mw(), 0.6 * rig.op.asset(1001).p_setpoint_mw);
  rig.Run(Ms(5000), Ms(7000), f);
  const AssetOperatingPoint& es = rig.op.asset(3002);
  EXPECT_NE(rig.meas.at(3002).status(), msg::ASSET_STATUS_TRIPPED);
  EXPECT_NEAR(rig.meas.at(3002).p_mw(), es.p_setpoint_mw + FcrAt(es, f), 0.01 * es.info.rated_mw);
  rig.Run(Ms(7000), Ms(25000), f);
  const AssetOperatingPoint& wt = rig.op.asset(1001);
  EXPECT_NE(rig.meas.at(1001).status(), msg::ASSET_STATUS_TRIPPED);
  EXPECT_NEAR(rig.meas.at(1001).p_mw(), wt.p_setpoint_mw + FcrAt(wt, f), 0.03 * wt.info.rated_mw);
}

TEST(NodeFaultsTest, WindAndIrradianceDropsLowerAvailablePower) {
  AssetRig rig(Small({"events=[{at_s: 1, kind: wind_drop, assets: [wt02], to_m_s: 7, ramp_s: 1},"
                      " {at_s: 1, kind: irradiance_drop, plant: spp, to_w_m2: 200}]"}));
  rig.Run(kZeroTime, Ms(1000), 50.0);
  const double wt_avail_0 = rig.meas.at(1002).p_available_mw();
  const double pv_avail_0 = rig.meas.at(2001).p_available_mw();
  rig.Run(Ms(1000), Ms(8000), 50.0);
  const WindTurbine wt(rig.sc.plant(PlantId::kWpp).assets.wt);
  const PvBlock pv(rig.sc.plant(PlantId::kSpp).assets.pv);
  const double wt_expected = wt.AvailablePowerMw(7.0);
  const double pv_expected = pv.StaticAvailablePowerMw(200.0, rig.sc.plant(PlantId::kSpp).assets.ambient_c);
  ASSERT_LT(wt_expected, 0.8 * wt_avail_0);
  ASSERT_LT(pv_expected, 0.5 * pv_avail_0);
  EXPECT_NEAR(rig.meas.at(1002).p_available_mw(), wt_expected, 0.02 * wt_avail_0);
  EXPECT_NEAR(rig.meas.at(2001).p_available_mw(), pv_expected, 0.02 * pv_avail_0);
  EXPECT_NEAR(rig.meas.at(2002).p_available_mw(), pv_expected, 0.02 * pv_avail_0);
  // Output follows the lower available power; the other WTs keep theirs.
  EXPECT_LE(rig.meas.at(1002).p_mw(), wt_expected + 0.02 * wt_avail_0);
  EXPECT_NEAR(rig.meas.at(1001).p_available_mw(), wt_avail_0, 1e-6);
}

// ---- meters ----------------------------------------------------------------------------------

// A grid node alone on a bus (no asset samples: it keeps the operating-point powers) and the
// meter samples it publishes, per meter id, over `ticks` exchange periods.
std::map<std::uint32_t, std::vector<msg::MeterSample>> MeterSeries(const Scenario& sc, int ticks) {
  const OperatingPoint op = InitialOperatingPoint(sc);
  InProcessBus bus(MakeBusConfig(sc));
  std::vector<std::shared_ptr<Reader<msg::MeterSample>>> ins;
  for (std::uint32_t id : {kHppId, 1u, 2u, 3u}) ins.push_back(bus.CreateReader<msg::MeterSample>(MeterSampleTopic(id), "meter->hppc"));
  GridNode dut(MakeGridNodeParams(sc, op), bus);
  std::map<std::uint32_t, std::vector<msg::MeterSample>> out;
  for (int k = 0; k < ticks; ++k) {
    const SimTime t = Ms(20 * k);
    dut.Tick(t);
    for (auto& in : ins) {
      for (const auto& s : in->Take(t + kDefaultBaseStep)) out[s.sample.id()].push_back(s.sample);
    }
  }
  return out;
}

// Every grid tick's meter samples reach their readers only with time.plant_inputs every_tick.
constexpr const char* kEveryTick = "time.plant_inputs=every_tick";

TEST(NodeFaultsTest, MeterFreezeHoldsAndBiasShiftsTheSample) {
  const int ticks = 200;  // 4 s
  const auto ref = MeterSeries(Small({kEveryTick}), ticks);
  const auto dut = MeterSeries(Small({kEveryTick, "events=[{at_s: 1, kind: meter_freeze, meter: hpp, until_s: 2},"
                                      " {at_s: 1.5, kind: meter_bias, meter: wpp, p_mw: 1.5, f_hz: -0.2, until_s: 3}]"}),
                               ticks);
  ASSERT_EQ(dut.at(0).size(), static_cast<std::size_t>(ticks));
  for (int k = 0; k < ticks; ++k) {
    const auto& h = dut.at(0)[static_cast<std::size_t>(k)];
    const auto& h_ref = ref.at(0)[static_cast<std::size_t>(k)];
    if (k >= 50 && k < 100) {  // frozen at the 0.98 s sample
      EXPECT_EQ(h.p_mw(), ref.at(0)[49].p_mw()) << k;
      EXPECT_EQ(h.f_hz(), ref.at(0)[49].f_hz()) << k;
    } else {  // live (the noise stream ran on underneath)
      EXPECT_EQ(h.p_mw(), h_ref.p_mw()) << k;
    }
    const auto& w = dut.at(1)[static_cast<std::size_t>(k)];
    const auto& w_ref = ref.at(1)[static_cast<std::size_t>(k)];
    const bool biased = k >= 75 && k < 150;
    EXPECT_NEAR(w.p_mw() - w_ref.p_mw(), biased ? 1.5 : 0.0, 1e-9) << k;
    EXPECT_NEAR(w.f_hz() - w_ref.f_hz(), biased ? -0.2 : 0.0, 1e-9) << k;
  }
  // The noise really varies (so "frozen" is a real test).
  EXPECT_NE(ref.at(0)[60].p_mw(), ref.at(0)[49].p_mw());
}

// time.plant_inputs newest (the default): the grid sends each meter's reader only the samples it
// can use at its ticks. The plants and the HPPC tick every 0.1 s, the grid every 0.02 s; with no
// delay a reader's tick T uses the sample of T - 0.02 s, so the samples of the ticks 4, 9, 14, ...
// are sent, and they are the every-tick samples of those ticks.
TEST(NodeFaultsTest, TheGridSendsMeterSamplesAtTheirReadersPeriods) {
  const int ticks = 200;  // 4 s
  const Scenario sc = Small({});
  ASSERT_EQ(sc.timing.plant_period, Ms(100));
  ASSERT_EQ(sc.timing.hppc_period, Ms(100));
  const auto every = MeterSeries(Small({kEveryTick}), ticks);
  const auto newest = MeterSeries(sc, ticks);
  ASSERT_EQ(newest.size(), every.size());
  for (const auto& [id, samples] : newest) {
    ASSERT_EQ(samples.size(), static_cast<std::size_t>(ticks / 5)) << "meter " << id;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const std::size_t k = 5 * i + 4;
      EXPECT_EQ(samples[i].stamp_ns(), Ms(20 * static_cast<std::int64_t>(k)).ns()) << "meter " << id << ", " << i;
      EXPECT_EQ(samples[i].p_mw(), every.at(id)[k].p_mw()) << "meter " << id << ", " << i;
      EXPECT_EQ(samples[i].f_hz(), every.at(id)[k].f_hz()) << "meter " << id << ", " << i;
    }
  }
}

// ---- links and fallbacks -----------------------------------------------------------------------

TEST(NodeFaultsTest, PlantToAssetOutageHoldsTheSetpointAndKeepsFcr) {
  // References raise the setpoint by 0.5 MW from 1 s and by 1 MW from 2.5 s; the link is out
  // for samples stamped in [2, 4): the asset holds +0.5 MW (and FCR) until the first sample after.
  AssetRig rig(Small({"events=[{at_s: 2, kind: link_outage, link: plant->asset, until_s: 4}]"}));
  auto spy = rig.bus.CreateReader<msg::AssetReference>(AssetReferenceTopic(3001), "plant->asset");
  const AssetOperatingPoint& a = rig.op.asset(3001);
  ASSERT_EQ(rig.sc.plant(PlantId::kEss).assets.controller.setpoint_timeout_s, 0.0);  // hold forever
  int delivered_in_window = 0, delivered_after = 0;
  double p_at_3_9 = 0.0, p_d_at_3_9 = 0.0;
  for (int k = 0; k < 300; ++k) {  // 6 s
    const SimTime t = Ms(20 * k);
    const double offset = t >= Ms(2500) ? 1.0 : t >= Ms(1000) ? 0.5 : 0.0;
    rig.Tick(t, t >= Ms(3000) ? 49.8 : 50.0, offset);
    for (const auto& r : spy->Take(t + kDefaultBaseStep)) {
      if (r.sample.id() != 3001) continue;
      if (r.sample.stamp_ns() >= Ms(2000).ns() && r.sample.stamp_ns() < Ms(4000).ns()) ++delivered_in_window;
      if (r.sample.stamp_ns() >= Ms(4000).ns()) ++delivered_after;
    }
    if (k == 195) {  // 3.9 s
      p_at_3_9 = rig.meas.at(3001).p_mw();
      p_d_at_3_9 = rig.diag.at(3001).p_d_mw();
    }
  }
  EXPECT_EQ(delivered_in_window, 0);
  EXPECT_EQ(delivered_after, 20);  // 4.0 .. 5.9 s at 100 ms
  EXPECT_NEAR(p_d_at_3_9, FcrAt(a, 49.8), 1e-3);  // FCR kept inside the outage
  EXPECT_NEAR(p_at_3_9, a.p_setpoint_mw + 0.5 + FcrAt(a, 49.8), 0.02);
  EXPECT_NEAR(rig.meas.at(3001).p_mw(), a.p_setpoint_mw + 1.0 + FcrAt(a, 49.8), 0.02);
}

TEST(NodeFaultsTest, LossBurstDropsAboutItsShare) {
  const Scenario sc = Small({"events=[{at_s: 10, kind: link_loss, link: plant->asset, loss: 0.3, until_s: 50}]"});
  InProcessBus bus(MakeBusConfig(sc));
  auto out = bus.CreateWriter<msg::AssetReference>(kTopicAssetReference);
  auto in = bus.CreateReader<msg::AssetReference>(kTopicAssetReference, "plant->asset");
  int sent_burst = 0, got_burst = 0, sent_other = 0, got_other = 0;
  for (int k = 0; k < 600; ++k) {  // 60 s at 100 ms, all 7 assets
    const SimTime t = Ms(100 * k);
    const bool burst = t >= SimTime::FromWholeSeconds(10) && t < SimTime::FromWholeSeconds(50);
    for (const auto& a : sc.Assets()) {
      msg::AssetReference r;
      r.id(a.id);
      out.Write(r, t);
      (burst ? sent_burst : sent_other)++;
    }
    for (const auto& r : in->Take(t + kDefaultBaseStep)) {
      const bool in_burst = r.sample.stamp_ns() >= 10 * 1'000'000'000LL && r.sample.stamp_ns() < 50 * 1'000'000'000LL;
      (in_burst ? got_burst : got_other)++;
    }
  }
  ASSERT_EQ(sent_burst, 2800);
  const double lost = 1.0 - static_cast<double>(got_burst) / sent_burst;
  EXPECT_NEAR(lost, 0.3, 0.035);  // 4 sigma of a binomial share over 2800 samples
  EXPECT_EQ(got_other, sent_other);
}

TEST(NodeFaultsTest, DelayStepDelaysByItsAmount) {
  const Scenario sc = Small({"events=[{at_s: 2, kind: link_delay, link: asset->plant, delay_s: 0.3, until_s: 4}]"});
  InProcessBus bus(MakeBusConfig(sc));
  auto out = bus.CreateWriter<msg::AssetMeasurement>(kTopicAssetMeasurement);
  auto in = bus.CreateReader<msg::AssetMeasurement>(kTopicAssetMeasurement, "asset->plant");
  std::map<std::int64_t, std::int64_t> seen_at;  // stamp -> first tick it was visible
  for (int k = 0; k < 600; ++k) {  // 6 s of 10 ms ticks, a sample every 20 ms
    const SimTime t = Ms(10 * k);
    if (k % 2 == 0) {
      msg::AssetMeasurement m;
      m.id(1001);
      m.f_hz(50.0);
      out.Write(m, t);
    }
    for (const auto& m : in->Take(t)) seen_at.emplace(m.sample.stamp_ns(), t.ns());
  }
  auto lag_ms = [&](std::int64_t stamp_ms) { return (seen_at.at(Ms(stamp_ms).ns()) - Ms(stamp_ms).ns()) / 1'000'000; };
  EXPECT_EQ(lag_ms(1000), 10);   // base step only
  EXPECT_EQ(lag_ms(1980), 10);
  EXPECT_EQ(lag_ms(2000), 310);  // + 0.3 s from the step on (by stamp)
  EXPECT_EQ(lag_ms(3980), 310);
  EXPECT_EQ(lag_ms(4000), 10);   // back after until_s
}

TEST(NodeFaultsTest, PlantHoldsTheLastHppcReferenceDuringAnOutage) {
  const Scenario sc = Small({"events=[{at_s: 1, kind: link_outage, link: hppc->plant, until_s: 3}]"});
  const OperatingPoint op = InitialOperatingPoint(sc);
  InProcessBus bus(MakeBusConfig(sc));
  auto ref_out = bus.CreateWriter<msg::PlantReference>(PlantReferenceTopic(PlantId::kEss));
  auto diag_in = bus.CreateReader<msg::PlantDiagnostics>(kTopicPlantDiagnostics, "recorder");
  PlantNode dut(MakePlantNodeParams(sc, op, PlantId::kEss), bus);
  const msg::PlantReference base = InitialPlantReference(sc, op, PlantId::kEss);
  std::map<std::int64_t, double> p_ref_at;  // tick ms -> reference the controller used
  for (int k = 0; k < 50; ++k) {  // 5 s at 100 ms
    const SimTime t = Ms(100 * k);
    msg::PlantReference r = base;
    r.p_ref_mw(base.p_ref_mw() + (t >= Ms(500) ? 0.2 : 0.0) + (t >= Ms(2000) ? 0.3 : 0.0));
    ref_out.Write(r, t);
    dut.Tick(t);
    for (const auto& d : diag_in->Take(t + kDefaultBaseStep)) p_ref_at[d.sample.stamp_ns() / 1'000'000] = d.sample.p_ref_mw();
  }
  // A reference written at t is used at the next tick (t + 100 ms).
  EXPECT_NEAR(p_ref_at.at(800), base.p_ref_mw() + 0.2, 1e-9);
  EXPECT_NEAR(p_ref_at.at(2500), base.p_ref_mw() + 0.2, 1e-9);  // held: 2.0 .. 2.9 s samples lost
  EXPECT_NEAR(p_ref_at.at(3000), base.p_ref_mw() + 0.2, 1e-9);
  EXPECT_NEAR(p_ref_at.at(3100), base.p_ref_mw() + 0.5, 1e-9);  // the 3.0 s sample arrives
}

}  // namespace
}  // namespace hpp
