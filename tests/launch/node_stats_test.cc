// Merging the per-node statistics files into the summary block: histograms merge bin by bin
// (percentiles of all samples), counts add up per topic, overruns are listed per node, a node
// without a file is listed under stats_missing.
#include "launch/node_stats.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace hpp {
namespace {

NodeRunStats Node(const std::string& name, std::int64_t overruns, std::int64_t latency_ms, int samples) {
  NodeRunStats n;
  n.node = name;
  n.mode = "realtime";
  n.ticks = 100;
  n.overruns = overruns;
  n.max_start_late_ns = overruns * 1'000'000;
  n.bus.topics["hpp/grid_frequency"] = {static_cast<std::uint64_t>(samples), 2, 1, 0};
  for (int i = 0; i < samples; ++i) {
    n.bus.links["grid->asset"].latency.Add(latency_ms * 1'000'000);
    n.bus.links["grid->asset"].injected_delay.Add(50'000'000);
  }
  return n;
}

TEST(NodeStats, SummaryMergesHistogramsAndCounts) {
  // 30 samples at 10 ms and 70 at 60 ms: p50 = 60 ms, p99 = 60 ms, mean = 45 ms, max 60 ms.
  const auto dut = SummarizeNodeStats({Node("wt1", 3, 10, 30), Node("wt2", 0, 60, 70)}, {"pv1"});
  const auto& l = dut.at("latency_ms").at("grid->asset");
  const double bound = LatencyHistogram::RelativeErrorBound();
  EXPECT_EQ(l.at("count").get<int>(), 100);
  EXPECT_NEAR(l.at("p50").get<double>(), 60.0, 60.0 * bound);
  EXPECT_NEAR(l.at("p99").get<double>(), 60.0, 60.0 * bound);
  EXPECT_DOUBLE_EQ(l.at("max").get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(l.at("mean").get<double>(), 45.0);
  EXPECT_DOUBLE_EQ(l.at("injected_mean").get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(l.at("injected_max").get<double>(), 50.0);
  EXPECT_EQ(dut.at("rejected_samples").at("hpp/grid_frequency").get<int>(), 4);
  EXPECT_EQ(dut.at("rejected_samples").at("total").get<int>(), 4);
  EXPECT_EQ(dut.at("dropped_samples").at("hpp/grid_frequency").get<int>(), 2);
  EXPECT_EQ(dut.at("overruns").at("wt1").get<int>(), 3);
  EXPECT_EQ(dut.at("overruns").at("wt2").get<int>(), 0);
  EXPECT_DOUBLE_EQ(dut.at("worst_start_lateness_ms").at("wt1").get<double>(), 3.0);
  EXPECT_EQ(dut.at("stats_missing"), nlohmann::json::array({"pv1"}));
}

TEST(NodeStats, FilesAreReadAndAMissingOrBrokenFileIsListed) {
  const std::string dir = ::testing::TempDir() + "node_stats_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir + "/wt1.stats.json") << ToJson(Node("wt1", 1, 10, 5)).dump();
    std::ofstream(dir + "/wt2.stats.json") << ToJson(Node("wt2", 2, 20, 5)).dump();
    std::ofstream(dir + "/hppc.stats.json") << "{\"node\": \"hppc\"";  // truncated
  }
  std::filesystem::remove(dir + "/pv1.stats.json");
  const auto dut = MergeNodeStatsFiles({{"wt1", dir + "/wt1.stats.json"},
                                        {"wt2", dir + "/wt2.stats.json"},
                                        {"hppc", dir + "/hppc.stats.json"},
                                        {"pv1", dir + "/pv1.stats.json"}});
  EXPECT_EQ(dut.at("stats_missing"), nlohmann::json::array({"hppc", "pv1"}));
  EXPECT_EQ(dut.at("latency_ms").at("grid->asset").at("count").get<int>(), 10);
  EXPECT_EQ(dut.at("overruns").size(), 2u);
  nlohmann::json summary = {{"complete", true}, {"overruns", "old"}};
  AddToSummary(summary, dut);
  EXPECT_TRUE(summary.at("complete").get<bool>());
  EXPECT_EQ(summary.at("overruns").at("wt2").get<int>(), 2);
}

}  // namespace
}  // namespace hpp
