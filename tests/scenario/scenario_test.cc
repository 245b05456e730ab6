#include "core/scenario/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace hpp {
namespace {

using ::testing::HasSubstr;

const std::string kMinimal =
    "name: t\n"
    "hpp: {p_ref_mw: 10}\n"
    "plants:\n"
    "  wpp: {count: 2}\n"
    "  ess: {count: 1}\n";

std::string ErrorOf(const std::string& text, std::vector<std::string> overrides = {}) {
  try {
    ParseScenario(text, "s.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, DefaultsFollowTheSpec) {
  const Scenario dut = ParseScenario(kMinimal, "s.yaml");
  EXPECT_EQ(dut.timing.base_step, SimTime::FromMilliseconds(10));
  EXPECT_EQ(dut.timing.asset_period, SimTime::FromMilliseconds(20));
  EXPECT_EQ(dut.timing.plant_period, SimTime::FromMilliseconds(100));
  EXPECT_EQ(dut.timing.hppc_period, SimTime::FromMilliseconds(100));
  EXPECT_DOUBLE_EQ(dut.grid.power_system.inertia_h_s, 4.0);
  EXPECT_DOUBLE_EQ(dut.fc.ffr_deadband_hz, 0.3);
  EXPECT_DOUBLE_EQ(dut.fc.fcr_deadband_hz, 0.1);
  EXPECT_EQ(dut.hpp.strategy, Strategy::kFrob);
  EXPECT_EQ(dut.plant(PlantId::kWpp).strategy, Strategy::kFrob);
  EXPECT_EQ(dut.hpp.architecture, Architecture::kDistributed);
}

TEST(ScenarioTest, AssetIdsAndNamesAreExpandedFromCounts) {
  const Scenario dut = ParseScenario(kMinimal, "s.yaml");
  const auto assets = dut.Assets();
  ASSERT_EQ(assets.size(), 3u);
  EXPECT_EQ(assets[0].id, 1001u);
  EXPECT_EQ(assets[0].name, "wt01");
  EXPECT_EQ(assets[1].id, 1002u);
  EXPECT_EQ(assets[2].id, 3001u);
  EXPECT_EQ(assets[2].name, "es01");
  EXPECT_EQ(PlantOfAsset(3001), PlantId::kEss);
  EXPECT_DOUBLE_EQ(dut.PlantRatingMw(PlantId::kWpp), 6.0);
  EXPECT_DOUBLE_EQ(dut.PlantRatingMw(PlantId::kEss), 5.0);
  EXPECT_FALSE(dut.plant(PlantId::kSpp).present());
}

TEST(ScenarioTest, ShippedSmallBenchmarkLoads) {
  const Scenario dut = LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml");
  EXPECT_EQ(dut.Assets().size(), 7u);
  EXPECT_EQ(dut.events.size(), 3u);
  EXPECT_EQ(dut.GridEvents().size(), 2u);  // load step and AGC; FRR goes to the HPPC
  EXPECT_EQ(dut.hpp.dispatch.up_priority[1].size(), 2u);
  EXPECT_DOUBLE_EQ(dut.hpp.dispatch.up_priority[1][0].cap_mw, 0.4);
}

TEST(ScenarioTest, OverridesApplyAndReachTheStruct) {
  const Scenario dut = ParseScenario(kMinimal, "s.yaml",
                                     {"hpp.strategy=none", "plants.wpp.count=5", "seed=42",
                                      "links.plant->asset.delay_s=0.5"});
  EXPECT_EQ(dut.hpp.strategy, Strategy::kNone);
  EXPECT_EQ(dut.plant(PlantId::kWpp).assets.count, 5);
  EXPECT_EQ(dut.seed, 42u);
  EXPECT_EQ(dut.links.Resolve("plant->asset", 1001, 0).delay_ns, 500'000'000);
  EXPECT_THAT(dut.resolved_yaml, HasSubstr("count: 5"));
}

TEST(ScenarioTest, SupervisionIsReadInBothModes) {
  const Scenario sc = ParseScenario(kMinimal + "supervision: {restart: on_crash, restart_delay_s: 2.5, max_restarts: 2}\n", "s.yaml");
  EXPECT_EQ(sc.supervision.restart, SupervisionSpec::Restart::kOnCrash);
  EXPECT_DOUBLE_EQ(sc.supervision.restart_delay_s, 2.5);
  EXPECT_EQ(sc.supervision.max_restarts, 2);
  EXPECT_EQ(ParseScenario(kMinimal, "s.yaml").supervision.restart, SupervisionSpec::Restart::kNever);
  const Scenario rt = ParseScenario(kMinimal + "time: {mode: realtime}\nsupervision: {restart: on_crash, restart_backoff: 2}\n", "s.yaml");
  EXPECT_EQ(rt.supervision.restart, SupervisionSpec::Restart::kOnCrash);
  EXPECT_DOUBLE_EQ(rt.supervision.restart_backoff, 2.0);
  EXPECT_THAT(ErrorOf(kMinimal + "supervision: {restart_backoff: 0.5}\n"), HasSubstr("supervision.restart_backoff"));
  EXPECT_THAT(ErrorOf(kMinimal + "supervision: {restart: always}\n"), HasSubstr("supervision.restart"));
  EXPECT_THAT(ErrorOf(kMinimal + "supervision: {restart_delay_s: 0}\n"), HasSubstr("supervision.restart_delay_s"));
  EXPECT_THAT(ErrorOf(kMinimal + "supervision: {max_restarts: 0}\n"), HasSubstr("supervision.max_restarts"));
}

// Restart n (0-based) of a node comes restart_delay_s x restart_backoff^n after its death,
// rounded up to the base step.
TEST(ScenarioTest, RestartTimesGrowByTheBackoffFactor) {
  SupervisionSpec sv;
  sv.restart_delay_s = 1.0;
  sv.restart_backoff = 2.0;
  const SimTime died = SimTime::FromMilliseconds(10'420);
  EXPECT_EQ(sv.RestartAt(died, 0, kDefaultBaseStep), SimTime::FromMilliseconds(11'420));
  EXPECT_EQ(sv.RestartAt(died, 1, kDefaultBaseStep), SimTime::FromMilliseconds(12'420));
  EXPECT_EQ(sv.RestartAt(died, 3, kDefaultBaseStep), SimTime::FromMilliseconds(18'420));
  sv.restart_delay_s = 0.0333;  // 33.3 ms: the next 10 ms step
  sv.restart_backoff = 1.0;
  EXPECT_EQ(sv.RestartAt(died, 2, kDefaultBaseStep), SimTime::FromMilliseconds(10'460));
}

// Both modes restart a crashed node by this one rule: never without on_crash, at most
// max_restarts times, and never at or after the run end.
TEST(ScenarioTest, CrashRestartFollowsTheSupervisionRule) {
  SupervisionSpec sv;
  sv.restart_delay_s = 2.0;
  sv.max_restarts = 2;
  const SimTime died = SimTime::FromMilliseconds(10'000);
  const SimTime end = SimTime::FromWholeSeconds(20);
  std::string why = "stale";
  EXPECT_FALSE(sv.CrashRestartAt(died, 0, kDefaultBaseStep, end, why).has_value());
  EXPECT_EQ(why, "");  // restart: never is no refusal
  sv.restart = SupervisionSpec::Restart::kOnCrash;
  EXPECT_EQ(sv.CrashRestartAt(died, 1, kDefaultBaseStep, end, why), SimTime::FromMilliseconds(12'000));
  EXPECT_EQ(why, "");
  EXPECT_FALSE(sv.CrashRestartAt(died, 2, kDefaultBaseStep, end, why).has_value());
  EXPECT_THAT(why, HasSubstr("max_restarts (2) reached"));
  EXPECT_FALSE(sv.CrashRestartAt(SimTime::FromMilliseconds(18'000), 0, kDefaultBaseStep, end, why).has_value());
  EXPECT_THAT(why, HasSubstr("at or after the run end"));
  EXPECT_EQ(sv.CrashRestartAt(SimTime::FromMilliseconds(17'990), 0, kDefaultBaseStep, end, why),
            SimTime::FromMilliseconds(19'990));
}

TEST(ScenarioTest, TypoedKeyIsRefusedWithLineAndHint) {
  const std::string msg = ErrorOf(kMinimal + "time: {plant_perod_s: 0.1}\n");
  EXPECT_THAT(msg, HasSubstr("s.yaml:6:"));
  EXPECT_THAT(msg, HasSubstr("time.plant_perod_s: unknown key"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'plant_period_s'"));
}

TEST(ScenarioTest, NonMultiplePeriodIsRefused) {
  EXPECT_THAT(ErrorOf(kMinimal + "time: {plant_period_s: 0.105}\n"),
              HasSubstr("time.plant_period_s: must be a whole multiple of time.base_step_s"));
}

TEST(ScenarioTest, DeadbandAtOrAboveNominalIsRefused) {
  EXPECT_THAT(ErrorOf(kMinimal + "fc: {fcr_deadband_hz: 50}\n"),
              HasSubstr("fc.fcr_deadband_hz: expected a number in [0, 50)"));
}

TEST(ScenarioTest, OutOfRangeValuesAreRefused) {
  EXPECT_THAT(ErrorOf(kMinimal + "grid: {inertia_h_s: -4}\n"), HasSubstr("grid.inertia_h_s"));
  EXPECT_THAT(ErrorOf(kMinimal, {"hpp.strategy=frobb"}), HasSubstr("expected one of {frob, open_loop, model_based, none}"));
  EXPECT_THAT(ErrorOf(kMinimal, {"plants.ess.es.initial_soc=1.5"}), HasSubstr("plants.ess.es.initial_soc"));
  EXPECT_THAT(ErrorOf(kMinimal, {"hpp.frob.omega_c_rad_s=40"}), HasSubstr("below pi/T_s"));
  EXPECT_THAT(ErrorOf(kMinimal, {"links.plant->assets.delay_s=1"}), HasSubstr("unknown link class 'plant->assets'"));
  EXPECT_THAT(ErrorOf(kMinimal, {"links.plant->asset.loss=2"}), HasSubstr("links.plant->asset.loss"));
}

TEST(ScenarioTest, EventsAreCheckedAgainstTheRun) {
  EXPECT_THAT(ErrorOf(kMinimal + "duration_s: 100\nevents: [{at_s: 150, kind: load_step, pu: 0.05}]\n"),
              HasSubstr("events[0].at_s: event lies at or after the end of the run"));
  EXPECT_THAT(ErrorOf(kMinimal + "events: [{at_s: 1, kind: loadstep}]\n"), HasSubstr("events[0].kind"));
}

TEST(ScenarioTest, MissingRequiredPartsAreNamed) {
  EXPECT_THAT(ErrorOf("name: t\nplants: {wpp: {count: 1}}\n"), HasSubstr("hpp: required section is missing"));
  EXPECT_THAT(ErrorOf("name: t\nhpp: {p_ref_mw: 1}\nplants: {}\n"), HasSubstr("the HPP has no assets"));
  EXPECT_THAT(ErrorOf("name: t\nhpp: {p_ref_mw: 1}\nplants: {wpp: {count: 1}}\n", {"plants.wpp.wt.t_cc_msc_s=-1"}),
              HasSubstr("t_cc_msc_s"));
}

}  // namespace
}  // namespace hpp

#include "core/scenario/operating_point.h"

namespace hpp {
namespace {

TEST(OperatingPointTest, SmallBenchmarkStartsBalancedWithReservesPlaced) {
  const Scenario sc = LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml");
  const OperatingPoint dut = InitialOperatingPoint(sc);
  ASSERT_EQ(dut.assets.size(), 7u);
  // Setpoints add up to the HPP reference (no shortfall on this plant).
  EXPECT_NEAR(dut.hpp.shortfall_mw, 0.0, 1e-9);
  EXPECT_NEAR(dut.p_hpp_mw, sc.hpp.p_ref_mw, 1e-9);
  // Reserves per asset add up to the plant's, and each plant's to the request.
  Reserve up_sum;
  for (const auto& a : dut.assets) {
    up_sum.ffr_mw += a.reserve_up.ffr_mw;
    up_sum.fcr_mw += a.reserve_up.fcr_mw;
    up_sum.frr_mw += a.reserve_up.frr_mw;
    EXPECT_LE(a.p_setpoint_mw + a.reserve_up.total_mw(), a.p_available_mw + 1e-9) << a.info.name;
  }
  EXPECT_NEAR(up_sum.ffr_mw, 0.8, 1e-12);
  EXPECT_NEAR(up_sum.fcr_mw, 0.8, 1e-12);
  EXPECT_NEAR(up_sum.frr_mw, 0.4, 1e-12);
  // The WTs at 12 m/s are at rated (3 MW) and run derated by their FCR + FRR share.
  const auto& wt = dut.asset(1001);
  EXPECT_NEAR(wt.p_available_mw, 3.0, 1e-9);
  EXPECT_NEAR(wt.p_setpoint_mw, 3.0 - (0.4 + 0.4) / 3.0, 1e-9);
}

TEST(OperatingPointTest, SplitConservesTotals) {
  const auto dut = SplitProportionally(10.0, {1.0, 3.0, 0.0});
  EXPECT_DOUBLE_EQ(dut[0] + dut[1] + dut[2], 10.0);
  EXPECT_DOUBLE_EQ(dut[1], 7.5);
  const auto equal = SplitProportionally(6.0, {0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(equal[2], 2.0);
}

// The `record:` section: compression on by default, a plain switch, per-topic decimation.
TEST(ScenarioRecordTest, CompressedByDefaultWithoutDecimation) {
  const Scenario dut = ParseScenario(kMinimal, "s.yaml");
  EXPECT_TRUE(dut.record.compress);
  EXPECT_EQ(dut.record.level, RecordSpec::kDefaultLevel);
  EXPECT_TRUE(dut.record.decimate.empty());
  EXPECT_EQ(dut.record.DecimationOf("asset_measurement"), 1u);
}

TEST(ScenarioRecordTest, PlainSwitchLevelAndDecimationAreRead) {
  const Scenario plain = ParseScenario(kMinimal + "record: {compress: false}\n", "s.yaml");
  EXPECT_FALSE(plain.record.compress);
  const Scenario dut = ParseScenario(
      kMinimal + "record: {level: 6, decimate: {asset_measurement: 5, grid_frequency: 1, plant_diagnostics: 2}}\n",
      "s.yaml");
  EXPECT_TRUE(dut.record.compress);
  EXPECT_EQ(dut.record.level, 6);
  EXPECT_EQ(dut.record.DecimationOf("asset_measurement"), 5u);
  EXPECT_EQ(dut.record.DecimationOf("plant_diagnostics"), 2u);
  EXPECT_EQ(dut.record.DecimationOf("grid_frequency"), 1u);  // k = 1: every sample
  EXPECT_EQ(dut.record.decimate.size(), 2u);
  // The command line switch of a run: --set record.compress=false.
  EXPECT_FALSE(ParseScenario(kMinimal, "s.yaml", {"record.compress=false"}).record.compress);
}

TEST(ScenarioRecordTest, BadRecordKeysGiveLocatedErrors) {
  EXPECT_THAT(ErrorOf(kMinimal + "record: {decimate: {asset_measurment: 5}}\n"),
              HasSubstr("s.yaml:6:39: record.decimate.asset_measurment: unknown record topic 'asset_measurment' "
                        "(topics: grid_frequency, meter_sample,"));
  EXPECT_THAT(ErrorOf(kMinimal + "record: {decimate: {asset_measurement: 0}}\n"),
              HasSubstr("s.yaml:6:40: record.decimate.asset_measurement:"));
  EXPECT_THAT(ErrorOf(kMinimal + "record: {decimate: {asset_measurement: 2.5}}\n"),
              HasSubstr("record.decimate.asset_measurement:"));
  EXPECT_THAT(ErrorOf(kMinimal + "record: {decimate: {asset_measurement: -3}}\n"),
              HasSubstr("record.decimate.asset_measurement:"));
  EXPECT_THAT(ErrorOf(kMinimal + "record: {decimate: 5}\n"), HasSubstr("s.yaml:6:20: record.decimate: expected a section"));
  EXPECT_THAT(ErrorOf(kMinimal + "record: {compress: maybe}\n"), HasSubstr("s.yaml:6:20: record.compress: expected true or false"));
  EXPECT_THAT(ErrorOf(kMinimal + "record: {compres: false}\n"), HasSubstr("record.compres"));
  EXPECT_THAT(ErrorOf(kMinimal + "record: {level: 12}\n"), HasSubstr("s.yaml:6:17: record.level: expected an integer in [1, 9]"));
  EXPECT_THAT(ErrorOf(kMinimal + "record: {compress: false, level: 3}\n"),
              HasSubstr("record.level: a gzip level needs record.compress: true"));
  EXPECT_THAT(ErrorOf(kMinimal, {"record.decimate.meter=2"}), HasSubstr("unknown record topic 'meter'"));
  EXPECT_THAT(ErrorOf(kMinimal, {"record.decimate.meter=2"}), HasSubstr("s.yaml (--set record.decimate.meter)"));
}

}  // namespace
}  // namespace hpp
