// Which QoS each node asks for on each topic (SPEC R-D4): the references (plant -> asset,
// HPPC -> plant) are setpoints, which in real time are reliable + transient-local with the last
// sample per key (profile hpp_setpoint), so that a restarted node gets its last setpoint when it
// joins; every other data topic keeps the mode's default profile. The nodes are built on a bus
// that only records the endpoints they create.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "asset_node/asset_node.h"
#include "grid_node/grid_node.h"
#include "hppc_node/hppc_node.h"
#include "plant_node/plant_node.h"

namespace hpp {
namespace {

// Records the topic and options of every endpoint; sends and delivers nothing.
class EndpointSpy final : public Bus {
 public:
  explicit EndpointSpy(BusConfig config) : Bus(std::move(config)) {}
  bool WaitForMatched(std::chrono::milliseconds) override { return true; }
  bool WaitForAcknowledgments(std::chrono::milliseconds) override { return true; }

  struct Endpoint {
    std::string topic;
    bool writer;
    EndpointOptions options;
  };
  std::vector<Endpoint> endpoints;

 protected:
  std::unique_ptr<RawWriter> CreateRawWriter(const EndpointSpec& spec) override {
    endpoints.push_back({spec.topic, true, spec.options});
    return std::make_unique<NullRawWriter>();
  }
  void AttachReader(const EndpointSpec& spec, std::shared_ptr<ReaderBase>) override {
    endpoints.push_back({spec.topic, false, spec.options});
  }
};

bool IsReferenceTopic(const std::string& topic) {
  return topic.starts_with(std::string(kTopicAssetReference) + "/") ||
         topic.starts_with(std::string(kTopicPlantReference) + "/");
}

TEST(NodeQos, ReferencesAreSetpointsInRealTimeAndNothingElseIs) {
  const Scenario sc = LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml", {});
  const OperatingPoint op = InitialOperatingPoint(sc);
  EndpointSpy bus(MakeBusConfig(sc));
  const GridNodeParams grid_params = MakeGridNodeParams(sc, op);
  GridNode grid(grid_params, bus);
  HppcNode hppc(MakeHppcNodeParams(sc, op), bus);
  std::vector<std::unique_ptr<PlantNode>> plants;
  for (const PlantId p : grid_params.topology.plants) {
    plants.push_back(std::make_unique<PlantNode>(MakePlantNodeParams(sc, op, p), bus));
  }
  std::vector<std::unique_ptr<AssetNode>> assets;
  for (const auto& a : sc.Assets()) assets.push_back(std::make_unique<AssetNode>(MakeAssetNodeParams(sc, op, a.id), bus));

  // Every reference topic has its writer (plant or HPPC) and its reader (asset or plant), and
  // every one of those endpoints is a setpoint in real time.
  std::map<std::string, std::set<bool>> reference_sides;
  for (const auto& e : bus.endpoints) {
    if (IsReferenceTopic(e.topic)) {
      EXPECT_EQ(e.options.realtime_qos_profile, "hpp_setpoint") << e.topic << (e.writer ? " writer" : " reader");
      reference_sides[e.topic].insert(e.writer);
    } else {
      EXPECT_EQ(e.options.realtime_qos_profile, "") << e.topic << (e.writer ? " writer" : " reader");
    }
  }
  // One asset reference topic per asset, one plant reference topic per plant, both sides each.
  EXPECT_EQ(reference_sides.size(), sc.Assets().size() + grid_params.topology.plants.size());
  for (const auto& [topic, sides] : reference_sides) EXPECT_EQ(sides, (std::set<bool>{false, true})) << topic;
}

}  // namespace
}  // namespace hpp
