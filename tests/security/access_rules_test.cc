// The permissions of a secured run follow the control hierarchy (issue #15): for every topic,
// who may write it and who may read it, derived from the grants of the small plant.
#include "security/access_rules.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "bus/bus.h"
#include "host/topology.h"

namespace hpp {
namespace {

Scenario Small(std::vector<std::string> sets = {}) {
  return LoadScenario(std::string(HPP_SOURCE_DIR) + "/launch/benchmark_wpp_ess_small.yaml", sets);
}

// topic -> identities, for publish and subscribe.
struct Who {
  std::map<std::string, std::set<std::string>> writers, readers;
};
Who Invert(const std::vector<TopicGrant>& grants) {
  Who w;
  for (const auto& g : grants) {
    for (const auto& t : g.publish) w.writers[t].insert(g.identity);
    for (const auto& t : g.subscribe) w.readers[t].insert(g.identity);
  }
  return w;
}

TEST(AccessRules, FollowTheControlHierarchy) {
  const Scenario sc = Small();
  const auto grants = TopicGrants(sc);
  const Who who = Invert(grants);
  const auto assets = sc.Assets();
  ASSERT_EQ(grants.size(), 2 + 3 + assets.size() + 1) << "grid, hppc, wpp, spp, ess, the assets, the monitor";
  using Set = std::set<std::string>;
  for (const auto& a : assets) {
    const std::string plant = PlantName(a.plant);
    EXPECT_EQ(who.writers.at(AssetReferenceTopic(a.id)), Set{plant}) << a.name << ": only its plant sets it";
    EXPECT_EQ(who.readers.at(AssetReferenceTopic(a.id)), Set{a.name}) << a.name << ": only it reads its reference";
  }
  for (PlantId p : {PlantId::kWpp, PlantId::kSpp, PlantId::kEss}) {
    EXPECT_EQ(who.writers.at(PlantReferenceTopic(p)), Set{"hppc"});
    EXPECT_EQ(who.readers.at(PlantReferenceTopic(p)), Set{PlantName(p)});
    EXPECT_EQ(who.writers.at(MeterSampleTopic(PlantEntityId(p))), Set{"grid"});
    Set own;
    for (const auto& a : assets) {
      if (a.plant == p) own.insert(a.name);
    }
    EXPECT_EQ(who.writers.at(AssetMeasurementTopic(p)), own) << "only the plant's assets measure it";
    EXPECT_EQ(who.readers.at(AssetMeasurementTopic(p)), Set{PlantName(p)});
  }
  Set all_assets;
  for (const auto& a : assets) all_assets.insert(a.name);
  EXPECT_EQ(who.writers.at(kTopicAssetOutput), all_assets) << "every asset, and only assets, write their output";
  EXPECT_EQ(who.readers.at(kTopicAssetOutput), Set{"grid"});
  EXPECT_EQ(who.writers.at(kTopicGridFrequency), Set{"grid"});
  EXPECT_EQ(who.writers.at(kTopicOperatorCommand), Set{"grid"});
  EXPECT_EQ(who.writers.at(MeterSampleTopic(kHppId)), Set{"grid"});
  EXPECT_EQ(who.writers.at(kTopicPlantMeasurement), (Set{"WPP", "SPP", "ESS"}));
  // The monitor reads everything and writes nothing.
  const TopicGrant& monitor = grants.back();
  EXPECT_EQ(monitor.identity, "monitor");
  EXPECT_TRUE(monitor.publish.empty());
  EXPECT_EQ(monitor.subscribe, std::vector<std::string>{"hpp/*"});
  // Nothing beyond the topics the nodes use: every written topic but diagnostics has a reader.
  for (const auto& [topic, writers] : who.writers) {
    if (topic == kTopicAssetDiagnostics || topic == kTopicPlantDiagnostics) continue;
    EXPECT_TRUE(who.readers.count(topic)) << topic << " is written but nobody may read it";
  }
}

TEST(AccessRules, APlantWithoutAssetsHasNoIdentity) {
  const auto grants = TopicGrants(Small({"plants.spp.count=0"}));
  EXPECT_EQ(grants.size(), TopicGrants(Small()).size() - 3) << "no SPP controller, no PV assets";
  for (const auto& g : grants) {
    EXPECT_NE(g.identity, PlantName(PlantId::kSpp));
    EXPECT_EQ(std::count(g.publish.begin(), g.publish.end(), PlantReferenceTopic(PlantId::kSpp)), 0) << g.identity;
  }
}

}  // namespace
}  // namespace hpp
