// The "nordic" and "stability" blocks of summary.json: from plain series (NordicSummary,
// StabilitySummary) and end to end from a recorder fed with synthetic samples (ComputeSummary).
#include "launch/run_summary.h"
#include "tests/metrics/series_sampling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "bus/in_process_bus.h"
#include "launch/recorder.h"

namespace hpp {
namespace {

using hpp::test_support::Sample;

// Frequency: 50 Hz, from 150 s down at 0.1 Hz/s to 49.6 Hz (49.9 Hz at 151 s, 49.7 Hz at 153 s),
// back to 50 Hz from 400 s.
double Frequency(double t) {
  if (t >= 400.0) return std::min(50.0, 49.6 + 0.1 * (t - 400.0));
  return std::max(49.6, 50.0 - 0.1 * std::max(0.0, t - 150.0));
}
// FFR trapezoid of the 0.4 MW reserve from 153.05 s: 90 % at 153.95 s (0.95 s after 49.7 Hz),
// support 0.1 + 5 + 0.5 = 5.6 s, fall 20 %/s.
double Ffr(double t) {
  const double x = t - 153.05;
  if (x <= 0) return 0.0;
  if (x < 1.0) return 0.4 * x;
  if (x < 6.0) return 0.4;
  if (x < 11.0) return 0.4 * (1.0 - (x - 6.0) / 5.0);
  return 0.0;
}
// FCR: first order (tau 2 s) from 151 s to the droop at 49.6 Hz: 0.4 * 0.75 = 0.3 MW.
constexpr double kTau = 2.0;
double Fcr(double t) { return t <= 151.0 ? 0.0 : 0.3 * (1.0 - std::exp(-(t - 151.0) / kTau)); }
// Activated FRR: ramp to 0.2 MW over 100 s from 400 s (within 1 % at 99 s).
double Frr(double t) { return std::clamp((t - 400.0) / 100.0, 0.0, 1.0) * 0.2; }
double Wave(double t) { return std::sin(2.0 * std::numbers::pi * t / 5.0); }

TEST(RunSummaryNordicTest, BlocksFromSeries) {
  NordicInputs in;
  in.f_hz = Sample(0, 600, 0.02, Frequency);
  in.ffr_truth_mw = Sample(0, 600, 0.02, Ffr);
  in.fcr_truth_mw = Sample(0, 600, 0.02, Fcr);
  in.frr_truth_mw = Sample(0, 600, 0.1, Frr);
  in.poc_response_mw = Sample(0, 600, 0.02, [](double t) { return Ffr(t) + Fcr(t); });
  in.ffr_reserve_mw = 0.4;
  in.fcr_reserve_mw = 0.4;
  in.frr_requests = {{400.0, 0.2}};
  const nlohmann::json dut = NordicSummary(in);

  const auto& ffr = dut["ffr"]["ground_truth"];
  EXPECT_TRUE(ffr["applicable"].get<bool>());
  EXPECT_NEAR(ffr["activation_time_s"]["measured"].get<double>(), 0.95, 1e-9);
  EXPECT_DOUBLE_EQ(ffr["activation_time_s"]["limit"].get<double>(), 1.0);  // f_min 49.6 Hz
  EXPECT_NEAR(ffr["support_duration_s"]["measured"].get<double>(), 5.6, 1e-9);
  EXPECT_NEAR(ffr["deactivation_rate_pct_per_s"]["measured"].get<double>(), 20.0, 1e-6);
  EXPECT_TRUE(ffr["pass"].get<bool>());
  // PoC: FFR + FCR reach 90 % of the FFR reserve no later than the FFR alone.
  const auto& ffr_poc = dut["ffr"]["poc"];
  EXPECT_TRUE(ffr_poc["pass"].get<bool>());
  EXPECT_LE(ffr_poc["activation_time_s"]["measured"].get<double>(), 0.95 + 1e-9);
  EXPECT_FALSE(ffr_poc.contains("deactivation_rate_pct_per_s"));

  const auto& fcr = dut["fcr_d"]["ground_truth"];
  EXPECT_NEAR(fcr["expected_mw"].get<double>(), 0.3, 1e-9);
  EXPECT_NEAR(fcr["t50_s"]["measured"].get<double>(), kTau * std::log(2.0), 1e-3);
  EXPECT_NEAR(fcr["t100_s"]["measured"].get<double>(), kTau * std::log(20.0), 1e-3);
  EXPECT_TRUE(fcr["pass"].get<bool>());
  EXPECT_FALSE(dut["fcr_d"]["poc"]["applicable"].get<bool>());  // FFR was active

  ASSERT_EQ(dut["afrr"]["ground_truth"].size(), 1u);
  const auto& frr = dut["afrr"]["ground_truth"][0]["full_activation_s"];
  EXPECT_NEAR(frr["measured"].get<double>(), 99.0, 1e-6);
  EXPECT_TRUE(frr["pass"].get<bool>());
  EXPECT_TRUE(dut["pass"].get<bool>());
}

TEST(RunSummaryNordicTest, SlowFcrFailsTheRunAndNotApplicableIsNull) {
  NordicInputs in;
  in.f_hz = Sample(0, 600, 0.02, Frequency);
  in.ffr_truth_mw = Sample(0, 600, 0.02, [](double) { return 0.0; });
  in.fcr_truth_mw = Sample(0, 600, 0.02, [](double t) { return t <= 151.0 ? 0.0 : 0.3 * (1.0 - std::exp(-(t - 151.0) / 12.0)); });
  in.poc_response_mw = in.fcr_truth_mw;
  in.ffr_reserve_mw = 0.0;  // no FFR reserve: FFR not applicable
  in.fcr_reserve_mw = 0.4;
  const nlohmann::json dut = NordicSummary(in);
  EXPECT_FALSE(dut["ffr"]["ground_truth"]["applicable"].get<bool>());
  EXPECT_TRUE(dut["ffr"]["ground_truth"]["activation_time_s"]["measured"].is_null());
  EXPECT_FALSE(dut["fcr_d"]["ground_truth"]["t50_s"]["pass"].get<bool>());  // 8.3 s
  EXPECT_FALSE(dut["fcr_d"]["ground_truth"]["pass"].get<bool>());
  EXPECT_TRUE(dut["fcr_d"]["poc"]["applicable"].get<bool>());  // FFR idle: PoC measured too
  EXPECT_FALSE(dut["pass"].get<bool>());
}

TEST(RunSummaryStabilityTest, VerdictPerSignal) {
  std::vector<StabilityInput> signals;
  signals.push_back({"HPP", Sample(0, 600, 0.01, [](double t) { return 18.0 + 0.001 * t; }), 20.0});
  signals.push_back({"WPP", Sample(0, 600, 0.01, [](double t) { return 8.0 + std::exp(0.02 * (t - 600.0)) * Wave(t); }), 10.0});
  signals.push_back({"ESS", Sample(0, 600, 0.01, [](double t) { return 0.5 * Wave(t); }), 10.0});
  const nlohmann::json dut = StabilitySummary(signals, 400.0);
  EXPECT_EQ(dut["HPP"]["verdict"], "stable");
  EXPECT_EQ(dut["WPP"]["verdict"], "unstable");
  EXPECT_NEAR(dut["WPP"]["growth_ratio"].get<double>(), std::exp(0.4), 0.01);
  EXPECT_EQ(dut["ESS"]["verdict"], "oscillating");
  EXPECT_NEAR(dut["ESS"]["dominant_period_s"].get<double>(), 5.0, 0.01);
  EXPECT_DOUBLE_EQ(dut["ESS"]["amplitude_floor_mw"].get<double>(), 0.1);  // 1 % of 10 MW
}

// End to end: synthetic samples through an in-process bus into the recorder, then
// ComputeSummary on the small ESS-only benchmark (events at 150 s and 400 s).
TEST(RunSummaryTest, ComputeSummaryHasNordicAndStabilityBlocks) {
  const Scenario sc = LoadScenario(std::string(HPP_SOURCE_DIR) + "/launch/benchmark_ess_only_small.yaml");
  ASSERT_DOUBLE_EQ(sc.fc.ffr_deadband_hz, 0.3);
  ASSERT_DOUBLE_EQ(sc.fc.fcr_deadband_hz, 0.1);
  ASSERT_DOUBLE_EQ(sc.fc.fcr_full_activation_hz, 49.5);
  const auto es = sc.AssetsOf(PlantId::kEss);
  ASSERT_EQ(es.size(), 2u);
  InProcessBus bus(BusConfig{});
  Recorder rec(sc, bus);
  auto w_f = bus.CreateWriter<msg::GridFrequency>(kTopicGridFrequency);
  auto w_meter = bus.CreateWriter<msg::MeterSample>(kTopicMeterSample);
  auto w_op = bus.CreateWriter<msg::OperatorCommand>(kTopicOperatorCommand);
  auto w_ad = bus.CreateWriter<msg::AssetDiagnostics>(kTopicAssetDiagnostics);
  auto w_pd = bus.CreateWriter<msg::PlantDiagnostics>(kTopicPlantDiagnostics);
  auto w_pr = bus.CreateWriter<msg::PlantReference>(kTopicPlantReference);
  const double wpp_mw = 8.0;
  for (std::int64_t k = 0; k < 30000; ++k) {  // 20 ms ticks over 600 s
    const SimTime stamp = SimTime::FromMilliseconds(20 * k);
    const double t = stamp.seconds();
    msg::GridFrequency f;
    f.id(kHppId);
    f.f_hz(Frequency(t));
    w_f.Write(f, stamp);
    const double ess_mw = Ffr(t) + Fcr(t);
    const double wpp = wpp_mw + 0.5 * std::exp(0.02 * (t - 600.0)) * Wave(t);  // growing
    for (const auto& [id, p] : std::vector<std::pair<std::uint32_t, double>>{
             {kHppId, 18.0 + ess_mw + (wpp - wpp_mw)}, {1, wpp}, {2, 4.0}, {3, ess_mw}}) {
      msg::MeterSample m;
      m.id(id);
      m.p_mw(p);
      w_meter.Write(m, stamp);
    }
    for (const auto& a : es) {
      msg::AssetDiagnostics d;
      d.id(a.id);
      d.p_ffr_mw(0.5 * Ffr(t));
      d.p_fcr_mw(0.5 * Fcr(t));
      d.p_d_mw(d.p_ffr_mw() + d.p_fcr_mw());
      w_ad.Write(d, stamp);
    }
    if (k % 5 == 0) {  // 100 ms: HPPC, operator, plant references
      msg::PlantDiagnostics pd;
      pd.id(kHppId);
      pd.p_frr_mw(Frr(t));
      w_pd.Write(pd, stamp);
      msg::OperatorCommand op;
      op.id(kHppId);
      op.p_frr_set_mw(t >= 400.0 ? 0.2 : 0.0);
      w_op.Write(op, stamp);
      for (std::uint32_t plant = 1; plant <= 3; ++plant) {
        msg::PlantReference pr;
        pr.id(plant);
        pr.reserve_up().ffr_mw(plant == 3 ? 0.4 : 0.0);
        pr.reserve_up().fcr_mw(plant == 3 ? 0.4 : 0.0);
        w_pr.Write(pr, stamp);
      }
    }
  }
  rec.SortAll();
  const nlohmann::json dut = ComputeSummary(sc, rec, rec.Check());

  ASSERT_TRUE(dut.contains("nordic")) << dut.dump(2);
  ASSERT_FALSE(dut["nordic"].contains("error")) << dut["nordic"].dump(2);
  const auto& n = dut["nordic"];
  EXPECT_DOUBLE_EQ(n["reserves_mw"]["ffr"].get<double>(), 0.4);
  EXPECT_NEAR(n["ffr"]["ground_truth"]["activation_time_s"]["measured"].get<double>(), 0.95, 1e-9);
  EXPECT_NEAR(n["ffr"]["ground_truth"]["support_duration_s"]["measured"].get<double>(), 5.6, 1e-9);
  EXPECT_TRUE(n["ffr"]["ground_truth"]["pass"].get<bool>());
  EXPECT_TRUE(n["ffr"]["poc"]["applicable"].get<bool>());
  EXPECT_NEAR(n["fcr_d"]["ground_truth"]["t50_s"]["measured"].get<double>(), kTau * std::log(2.0), 1e-3);
  ASSERT_EQ(n["afrr"]["ground_truth"].size(), 1u);
  EXPECT_NEAR(n["afrr"]["ground_truth"][0]["request_t_s"].get<double>(), 400.0, 1e-9);
  EXPECT_NEAR(n["afrr"]["ground_truth"][0]["full_activation_s"]["measured"].get<double>(), 99.0, 1e-6);
  EXPECT_TRUE(n["pass"].get<bool>());

  ASSERT_TRUE(dut.contains("stability"));
  const auto& s = dut["stability"];
  ASSERT_FALSE(s.contains("error")) << s.dump(2);
  EXPECT_EQ(s["WPP"]["verdict"], "unstable");
  EXPECT_EQ(s["SPP"]["verdict"], "stable");
  EXPECT_EQ(s["ESS"]["verdict"], "stable");
  EXPECT_EQ(s["HPP"]["verdict"], "unstable");  // carries the WPP oscillation
  EXPECT_TRUE(dut["definitions"].contains("nordic.ffr"));
  EXPECT_TRUE(dut["definitions"].contains("stability"));
  // Existing fields keep their meaning.
  EXPECT_NEAR(dut["nadir_hz"].get<double>(), 49.6, 1e-9);
}

}  // namespace
}  // namespace hpp
