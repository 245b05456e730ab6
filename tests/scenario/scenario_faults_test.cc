// Fault events of the scenario (SPEC §9): parsing, target resolution, link fault schedules.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/physics/wind/wind_turbine.h"
#include "core/scenario/operating_point.h"
#include "core/scenario/scenario.h"
#include "tests/scenario/four_wt_two_es.h"

namespace hpp {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::string kBase = FourWtTwoEsScenario("hpp: {p_ref_mw: 10}\n");

std::string WithEvents(const std::string& events, const std::string& extra = "") {
  return kBase + extra + "events:\n" + events;
}

Scenario Parse(const std::string& events, const std::string& extra = "") {
  return ParseScenario(WithEvents(events, extra), "f.yaml");
}

std::string ErrorOf(const std::string& events, const std::string& extra = "") {
  try {
    ParseScenario(WithEvents(events, extra), "f.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// ---- fc_malfunction / asset_trip targets ---------------------------------------------------

TEST(ScenarioFaultsTest, MalfunctionOfNamedAssets) {
  const Scenario dut = Parse("  - {at_s: 10, kind: fc_malfunction, assets: [es01, wt02], until_s: 20}\n");
  ASSERT_EQ(dut.faults.size(), 1u);
  const FaultSpec& f = dut.faults[0];
  EXPECT_EQ(f.kind(), FaultKind::kFcMalfunction);
  EXPECT_THAT(f.asset_ids(), ElementsAre(1002u, 3001u));
  EXPECT_EQ(f.at, SimTime::FromWholeSeconds(10));
  ASSERT_TRUE(f.until.has_value());
  EXPECT_EQ(*f.until, SimTime::FromWholeSeconds(20));
  EXPECT_FALSE(f.ActiveAt(SimTime::FromSeconds(9.99)));
  EXPECT_TRUE(f.ActiveAt(SimTime::FromWholeSeconds(10)));
  EXPECT_FALSE(f.ActiveAt(SimTime::FromWholeSeconds(20)));
  EXPECT_EQ(dut.FaultsOfAsset(1002).size(), 1u);
  EXPECT_TRUE(dut.FaultsOfAsset(1001).empty());
  EXPECT_TRUE(dut.events.empty());  // faults are not power-system events
}

TEST(ScenarioFaultsTest, FractionPicksRoundedCountOfThePlant) {
  struct Case {
    std::string plant;
    double fraction;
    std::size_t expected;
  };
  for (const Case& c : {Case{"wpp", 0.25, 1}, Case{"wpp", 0.5, 2}, Case{"wpp", 0.375, 2}, Case{"wpp", 0.3, 1},
                        Case{"wpp", 0.0, 0}, Case{"wpp", 1.0, 4}, Case{"ess", 0.5, 1}, Case{"all", 0.5, 3}}) {
    const std::string ev = "  - {at_s: 1, kind: fc_malfunction, plant: " + c.plant +
                           ", fraction: " + std::to_string(c.fraction) + "}\n";
    const Scenario dut = Parse(ev);
    const auto& ids = dut.faults.at(0).asset_ids();
    EXPECT_EQ(ids.size(), c.expected) << c.plant << " " << c.fraction;
    EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
    EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "duplicate asset";
    for (std::uint32_t id : ids) {
      if (c.plant == "wpp") {
        EXPECT_EQ(PlantOfAsset(id), PlantId::kWpp);
      }
      if (c.plant == "ess") {
        EXPECT_EQ(PlantOfAsset(id), PlantId::kEss);
      }
    }
    // Deterministic: the same file and seed pick the same assets.
    EXPECT_EQ(Parse(ev).faults.at(0).asset_ids(), ids);
  }
  // Without fraction: every asset of the plant.
  EXPECT_THAT(Parse("  - {at_s: 1, kind: asset_trip, plant: ess}\n").faults.at(0).asset_ids(),
              ElementsAre(3001u, 3002u));
}

TEST(ScenarioFaultsTest, FractionChoiceDependsOnTheSeed) {
  // Over 20 seeds, picking 2 of 4 WTs must not always give the same pair (a choice that ignored
  // the seed would).
  const std::string ev = "  - {at_s: 1, kind: fc_malfunction, plant: wpp, fraction: 0.5}\n";
  const auto first = Parse(ev, "seed: 1\n").faults.at(0).asset_ids();
  bool differs = false;
  for (int seed = 2; seed <= 20 && !differs; ++seed) {
    differs = Parse(ev, "seed: " + std::to_string(seed) + "\n").faults.at(0).asset_ids() != first;
  }
  EXPECT_TRUE(differs);
}

TEST(ScenarioFaultsTest, BadAssetTargetsAreRefusedWithField) {
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: fc_malfunction, assets: [wt09]}\n"),
              HasSubstr("events[0].assets: unknown asset 'wt09' (this scenario has wt01, wt02, wt03, wt04, es01, es02)"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: fc_malfunction}\n"),
              HasSubstr("events[0].assets: required: assets: [names] or plant:"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: fc_malfunction, assets: [wt01], plant: wpp}\n"),
              HasSubstr("events[0].plant: give either assets"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: fc_malfunction, assets: [wt01, wt01]}\n"), HasSubstr("listed twice"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: fc_malfunction, assets: [wt01], fraction: 0.5}\n"),
              HasSubstr("events[0].fraction: fraction goes with plant:"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: fc_malfunction, plant: wpp, fraction: 1.5}\n"),
              HasSubstr("events[0].fraction: expected a number in [0, 1]"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: asset_trip, plant: spp}\n"),
              HasSubstr("events[0].plant: plant 'spp' has no assets"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: asset_trip, plant: pv}\n"), HasSubstr("events[0].plant: expected one of"));
  EXPECT_THAT(ErrorOf("  - {at_s: 5, kind: asset_trip, assets: [es01], until_s: 5}\n"),
              HasSubstr("events[0].until_s: must be after at_s"));
  EXPECT_THAT(ErrorOf("  - {at_s: 5, kind: asset_trip, assets: [es01], until: 8}\n"),
              HasSubstr("events[0].until: unknown key"));
  EXPECT_THAT(ErrorOf("  - {at_s: 100, kind: asset_trip, assets: [es01]}\n"),
              HasSubstr("events[0].at_s: event lies at or after the end of the run"));
  // Times too large for the ns clock get a located error (not SimTime's own throw).
  EXPECT_THAT(ErrorOf("  - {at_s: 1e308, kind: asset_trip, assets: [es01]}\n"), HasSubstr("f.yaml:8:"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: asset_trip, assets: [es01], until_s: 1e300}\n"),
              HasSubstr("events[0].until_s: expected a number in [0, "));
  try {
    ParseScenario(kBase, "f.yaml", {"duration_s=1e308"});
    ADD_FAILURE() << "duration_s 1e308 accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("duration_s: expected a number in (0, "));
  }
  // Errors carry file and line.
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: fc_malfunction, assets: [wt09]}\n"), HasSubstr("f.yaml:8:"));
}

// ---- meters ------------------------------------------------------------------------------

TEST(ScenarioFaultsTest, MeterFreezeAndBias) {
  const Scenario dut = Parse(
      "  - {at_s: 10, kind: meter_freeze, meter: hpp, until_s: 15}\n"
      "  - {at_s: 20, kind: meter_bias, meter: wpp, p_mw: -1.5}\n"
      "  - {at_s: 30, kind: meter_bias, meter: ess, p_mw: 0.5, f_hz: 0.2, until_s: 40}\n");
  ASSERT_EQ(dut.faults.size(), 3u);
  EXPECT_EQ(dut.faults[0].kind(), FaultKind::kMeterFreeze);
  EXPECT_EQ(dut.faults[0].meter_id(), kHppId);
  EXPECT_EQ(dut.faults[1].kind(), FaultKind::kMeterBias);
  EXPECT_EQ(dut.faults[1].meter_id(), 1u);
  EXPECT_DOUBLE_EQ(dut.faults[1].As<MeterBiasFault>()->p_bias_mw, -1.5);
  EXPECT_DOUBLE_EQ(dut.faults[1].As<MeterBiasFault>()->f_bias_hz, 0.0);
  EXPECT_FALSE(dut.faults[1].until.has_value());
  EXPECT_EQ(dut.faults[2].meter_id(), 3u);
  EXPECT_DOUBLE_EQ(dut.faults[2].As<MeterBiasFault>()->f_bias_hz, 0.2);
  EXPECT_EQ(dut.FaultsOfMeter(kHppId).size(), 1u);
  EXPECT_EQ(dut.FaultsOfMeter(2).size(), 0u);
}

TEST(ScenarioFaultsTest, BadMeterFieldsAreRefused) {
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: meter_freeze, meter: poc}\n"),
              HasSubstr("events[0].meter: expected one of {hpp, wpp, spp, ess}"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: meter_freeze, meter: spp}\n"),
              HasSubstr("events[0].meter: plant 'spp' has no assets"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: meter_bias, meter: hpp}\n"), HasSubstr("events[0].p_mw"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: meter_bias, meter: hpp, p_mw: 1, f_hz: 60}\n"),
              HasSubstr("events[0].f_hz: expected a number in [-50, 50]"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: meter_freeze, meter: hpp, p_mw: 1}\n"),
              HasSubstr("events[0].p_mw: unknown key"));
}

// ---- environment ---------------------------------------------------------------------------

TEST(ScenarioFaultsTest, DropSeriesRampsAndSteps) {
  const std::vector<std::pair<double, double>> base{{0.0, 10.0}, {100.0, 20.0}};
  const WindSpeedSeries ramp(DropSeries(base, 50.0, 5.0, 10.0));
  EXPECT_NEAR(ramp.At(25.0), 12.5, 1e-12);  // untouched before at_s
  EXPECT_NEAR(ramp.At(50.0), 15.0, 1e-12);  // starts from the old value at at_s
  EXPECT_NEAR(ramp.At(55.0), 10.0, 1e-12);  // half way
  EXPECT_NEAR(ramp.At(60.0), 5.0, 1e-12);
  EXPECT_NEAR(ramp.At(90.0), 5.0, 1e-12);   // later points are gone
  const WindSpeedSeries step(DropSeries(base, 50.0, 5.0, 0.0));
  EXPECT_NEAR(step.At(49.99), 10.0 + 0.1 * 49.99, 1e-9);
  EXPECT_NEAR(step.At(50.0), 5.0, 1e-12);
  const WindSpeedSeries at_zero(DropSeries(base, 0.0, 3.0, 0.0));
  EXPECT_NEAR(at_zero.At(0.0), 3.0, 1e-12);
}

TEST(ScenarioFaultsTest, WindDropChangesOnlyTheChosenTurbines) {
  const Scenario dut = Parse("  - {at_s: 10, kind: wind_drop, assets: [wt02], to_m_s: 6, ramp_s: 4}\n",
                             "");
  ASSERT_EQ(dut.faults.size(), 1u);
  EXPECT_EQ(dut.faults[0].kind(), FaultKind::kWindDrop);
  const WindSpeedSeries hit(dut.AssetSpecOf(1002).wind_speed_m_s);
  const WindSpeedSeries other(dut.AssetSpecOf(1001).wind_speed_m_s);
  EXPECT_NEAR(hit.At(5.0), 12.0, 1e-12);  // default 12 m/s
  EXPECT_NEAR(hit.At(12.0), 9.0, 1e-12);
  EXPECT_NEAR(hit.At(20.0), 6.0, 1e-12);
  EXPECT_NEAR(other.At(20.0), 12.0, 1e-12);
  // A drop at t = 0 is already in the initial operating point.
  const OperatingPoint op = InitialOperatingPoint(Parse("  - {at_s: 0, kind: wind_drop, assets: [wt03], to_m_s: 7}\n"));
  const WindTurbine wt(dut.plant(PlantId::kWpp).assets.wt);
  EXPECT_NEAR(op.asset(1003).p_available_mw, wt.AvailablePowerMw(7.0), 1e-12);
  EXPECT_NEAR(op.asset(1001).p_available_mw, wt.AvailablePowerMw(12.0), 1e-12);
  // plant: wpp = every turbine.
  EXPECT_THAT(Parse("  - {at_s: 10, kind: wind_drop, plant: wpp, to_m_s: 6}\n").faults[0].asset_ids(),
              ElementsAre(1001u, 1002u, 1003u, 1004u));
}

TEST(ScenarioFaultsTest, IrradianceDropOnPv) {
  const std::string spp = "name: t\nduration_s: 100\nhpp: {p_ref_mw: 2}\nplants: {spp: {count: 2}}\nevents:\n";
  const Scenario dut = ParseScenario(spp + "  - {at_s: 10, kind: irradiance_drop, plant: spp, to_w_m2: 200, ramp_s: 2}\n", "f.yaml");
  const WindSpeedSeries s(dut.AssetSpecOf(2001).irradiance_w_m2);
  EXPECT_NEAR(s.At(11.0), 500.0, 1e-9);  // 800 -> 200 over 2 s
  EXPECT_NEAR(s.At(30.0), 200.0, 1e-9);
  auto error = [&](const std::string& ev) {
    try {
      ParseScenario(spp + ev, "f.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error("  - {at_s: 1, kind: irradiance_drop, plant: spp, to_w_m2: 2000}\n"),
              HasSubstr("events[0].to_w_m2: expected a number in [0, 1500]"));
  EXPECT_THAT(error("  - {at_s: 1, kind: irradiance_drop, plant: spp}\n"), HasSubstr("events[0].to_w_m2"));
  EXPECT_THAT(error("  - {at_s: 1, kind: irradiance_drop, plant: spp, to_w_m2: 1, ramp_s: -1}\n"),
              HasSubstr("events[0].ramp_s"));
  EXPECT_THAT(error("  - {at_s: 1, kind: irradiance_drop, plant: wpp, to_w_m2: 1}\n"),
              HasSubstr("events[0].plant: expected one of {spp}"));
}

TEST(ScenarioFaultsTest, BadWindDropFieldsAreRefused) {
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: wind_drop, assets: [es01], to_m_s: 5}\n"),
              HasSubstr("events[0].assets: asset 'es01' is not a wt"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: wind_drop, plant: wpp}\n"), HasSubstr("events[0].to_m_s"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: wind_drop, plant: wpp, to_m_s: -2}\n"),
              HasSubstr("events[0].to_m_s: expected a number >= 0"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: wind_drop, plant: wpp, to_m_s: 2, until_s: 5}\n"),
              HasSubstr("events[0].until_s: unknown key"));
}

// ---- links --------------------------------------------------------------------------------

constexpr std::int64_t kS = 1'000'000'000;

TEST(ScenarioFaultsTest, LinkOutageKeepsTheConfiguredModelAround) {
  const Scenario dut = Parse("  - {at_s: 10, kind: link_outage, link: plant->asset, until_s: 20}\n",
                             "links: {plant->asset: {delay_s: 0.05, outages: [{from_s: 50, to_s: 60}]}}\n");
  const auto& before = dut.links.Resolve("plant->asset", 1001, 5 * kS);
  const auto& during = dut.links.Resolve("plant->asset", 1001, 15 * kS);
  const auto& after = dut.links.Resolve("plant->asset", 1001, 25 * kS);
  for (const auto* m : {&before, &during, &after}) EXPECT_EQ(m->delay_ns, 50'000'000);
  EXPECT_TRUE(DecideLink(before, 1, 7, 5 * kS, 0).delivered);
  EXPECT_FALSE(DecideLink(during, 1, 7, 10 * kS, 0).delivered);
  EXPECT_FALSE(DecideLink(during, 1, 7, 20 * kS - 1, 0).delivered);
  EXPECT_TRUE(DecideLink(after, 1, 7, 20 * kS, 0).delivered);
  EXPECT_FALSE(DecideLink(after, 1, 7, 55 * kS, 0).delivered);  // the configured outage stays
  // Other classes untouched.
  EXPECT_TRUE(DecideLink(dut.links.Resolve("asset->plant", 1001, 15 * kS), 1, 7, 15 * kS, 0).delivered);
  EXPECT_THAT(ErrorOf("  - {at_s: 10, kind: link_outage, link: plant->asset}\n"),
              HasSubstr("events[0].until_s: required"));
}

TEST(ScenarioFaultsTest, LinkLossAndDelayAreStepsOfTheModel) {
  const Scenario dut = Parse(
      "  - {at_s: 10, kind: link_loss, link: hppc->plant, loss: 0.3, until_s: 20}\n"
      "  - {at_s: 30, kind: link_delay, link: plant->asset:1002, delay_s: 0.4}\n"
      "  - {at_s: 40, kind: link_delay, link: meter->hppc, uniform_delay_s: [0.1, 0.3], keep_order: true, until_s: 50}\n");
  EXPECT_DOUBLE_EQ(dut.links.Resolve("hppc->plant", 1, 5 * kS).loss_probability, 0.0);
  EXPECT_DOUBLE_EQ(dut.links.Resolve("hppc->plant", 1, 15 * kS).loss_probability, 0.3);
  EXPECT_DOUBLE_EQ(dut.links.Resolve("hppc->plant", 3, 15 * kS).loss_probability, 0.3);
  EXPECT_DOUBLE_EQ(dut.links.Resolve("hppc->plant", 1, 20 * kS).loss_probability, 0.0);
  EXPECT_EQ(dut.links.Resolve("plant->asset", 1002, 30 * kS - 1).delay_ns, 0);
  EXPECT_EQ(dut.links.Resolve("plant->asset", 1002, 30 * kS).delay_ns, 400'000'000);
  EXPECT_EQ(dut.links.Resolve("plant->asset", 1002, 99 * kS).delay_ns, 400'000'000);
  EXPECT_EQ(dut.links.Resolve("plant->asset", 1001, 35 * kS).delay_ns, 0);  // only the one link
  const auto& u = dut.links.Resolve("meter->hppc", 0, 45 * kS);
  EXPECT_EQ(u.delay_kind, DelayKind::kUniform);
  EXPECT_EQ(u.min_delay_ns, 100'000'000);
  EXPECT_EQ(u.max_delay_ns, 300'000'000);
  EXPECT_TRUE(u.keep_order);
  EXPECT_EQ(dut.links.Resolve("meter->hppc", 0, 50 * kS).delay_kind, DelayKind::kConstant);
  EXPECT_FALSE(dut.links.Resolve("meter->hppc", 0, 50 * kS).keep_order);
}

TEST(ScenarioFaultsTest, ClassFaultReachesSingleLinksConfiguredApart) {
  const Scenario dut = Parse("  - {at_s: 10, kind: link_loss, link: plant->asset, loss: 1, until_s: 20}\n",
                             "links: {plant->asset:1001: {delay_s: 0.2}}\n");
  const auto& m = dut.links.Resolve("plant->asset", 1001, 15 * kS);
  EXPECT_DOUBLE_EQ(m.loss_probability, 1.0);
  EXPECT_EQ(m.delay_ns, 200'000'000);
  EXPECT_DOUBLE_EQ(dut.links.Resolve("plant->asset", 1001, 25 * kS).loss_probability, 0.0);
  EXPECT_EQ(dut.links.Resolve("plant->asset", 1001, 25 * kS).delay_ns, 200'000'000);
  EXPECT_DOUBLE_EQ(dut.links.Resolve("plant->asset", 1003, 15 * kS).loss_probability, 1.0);
}

TEST(ScenarioFaultsTest, OverlappingLinkFaultsAreRefusedAdjacentOnesAccepted) {
  EXPECT_THAT(ErrorOf("  - {at_s: 10, kind: link_loss, link: plant->asset, loss: 0.5, until_s: 20}\n"
                      "  - {at_s: 15, kind: link_outage, link: plant->asset, until_s: 30}\n"),
              HasSubstr("events[1].at_s: link_outage on 'plant->asset' overlaps the link_loss on 'plant->asset' of events[0]"));
  EXPECT_THAT(ErrorOf("  - {at_s: 10, kind: link_delay, link: plant->asset, delay_s: 1}\n"
                      "  - {at_s: 50, kind: link_outage, link: plant->asset:1001, until_s: 60}\n"),
              HasSubstr("overlaps"));
  const Scenario ok = Parse("  - {at_s: 10, kind: link_loss, link: plant->asset, loss: 0.5, until_s: 20}\n"
                            "  - {at_s: 20, kind: link_delay, link: plant->asset, delay_s: 1, until_s: 30}\n"
                            "  - {at_s: 40, kind: link_outage, link: plant->asset:1001, until_s: 45}\n");
  EXPECT_DOUBLE_EQ(ok.links.Resolve("plant->asset", 1001, 20 * kS).loss_probability, 0.0);
  EXPECT_EQ(ok.links.Resolve("plant->asset", 1001, 20 * kS).delay_ns, kS);
  EXPECT_EQ(ok.links.Resolve("plant->asset", 1001, 30 * kS).delay_ns, 0);
  EXPECT_DOUBLE_EQ(ok.links.Resolve("plant->asset", 1001, 15 * kS).loss_probability, 0.5);
  EXPECT_FALSE(DecideLink(ok.links.Resolve("plant->asset", 1001, 42 * kS), 1, 7, 42 * kS, 0).delivered);
}

TEST(ScenarioFaultsTest, BadLinkFaultFieldsAreRefused) {
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_loss, link: plant->assets, loss: 0.1}\n"),
              HasSubstr("events[0].link: unknown link class 'plant->assets'"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_loss, link: plant->asset:wt01, loss: 0.1}\n"),
              HasSubstr("events[0].link: link key must be a non-negative integer"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_loss, link: plant->asset, loss: 1.1}\n"),
              HasSubstr("events[0].loss: expected a number in [0, 1]"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_loss, loss: 0.1}\n"), HasSubstr("events[0].link"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_delay, link: plant->asset}\n"),
              HasSubstr("events[0].delay_s: give exactly one of delay_s or uniform_delay_s"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_delay, link: plant->asset, delay_s: 1, uniform_delay_s: [0, 1]}\n"),
              HasSubstr("events[0].uniform_delay_s: give exactly one"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_delay, link: plant->asset, uniform_delay_s: [2, 1]}\n"),
              HasSubstr("events[0].uniform_delay_s: expected [T1, T2]"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_delay, link: plant->asset, delay_s: -1}\n"),
              HasSubstr("events[0].delay_s: expected a number in [0, "));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: link_outage, link: plant->asset, until_s: 0.5}\n"),
              HasSubstr("events[0].until_s: must be after at_s"));
}

// ---- kill / restart -------------------------------------------------------------------------

TEST(ScenarioFaultsTest, KillAndRestartAreStoredForTheLauncher) {
  const Scenario dut = Parse(
      "  - {at_s: 30, kind: restart, node: wpp}\n"
      "  - {at_s: 10, kind: kill, node: wpp}\n"
      "  - {at_s: 20, kind: kill, node: es02}\n"
      "  - {at_s: 25, kind: kill, node: hppc}\n");
  ASSERT_EQ(dut.process_faults.size(), 4u);  // in time order
  EXPECT_EQ(dut.process_faults[0].node_name, "wpp");
  EXPECT_EQ(dut.process_faults[0].kind, ProcessFault::Kind::kKill);
  EXPECT_EQ(dut.process_faults[0].node_id, 1u);
  EXPECT_EQ(dut.process_faults[1].node_id, 3002u);
  EXPECT_EQ(dut.process_faults[2].node_id, kHppcNodeId);
  EXPECT_EQ(dut.process_faults[3].kind, ProcessFault::Kind::kRestart);
  EXPECT_EQ(dut.process_faults[3].at, SimTime::FromWholeSeconds(30));
}

TEST(ScenarioFaultsTest, BadKillRestartIsRefused) {
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: kill, node: grid}\n"),
              HasSubstr("events[0].node: 'grid' cannot be killed or restarted"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: kill, node: recorder}\n"),
              HasSubstr("events[0].node: 'recorder' cannot be killed or restarted"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: kill, node: wt07}\n"), HasSubstr("events[0].node: unknown node 'wt07'"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: kill, node: spp}\n"), HasSubstr("events[0].node: plant 'spp' has no assets"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: restart, node: wt01}\n"),
              HasSubstr("events[0].node: restart of 'wt01' at 1 s needs an earlier kill"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: kill, node: wt01}\n  - {at_s: 2, kind: kill, node: wt01}\n"),
              HasSubstr("events[1].node: 'wt01' is killed again"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: kill, node: wt01}\n  - {at_s: 1, kind: restart, node: wt01}\n"),
              HasSubstr("events[1].at_s: restart of 'wt01' must come after its kill"));
  EXPECT_THAT(ErrorOf("  - {at_s: 1, kind: kill}\n"), HasSubstr("events[0].node"));
}

}  // namespace
}  // namespace hpp
