#include "security/access_rules.h"

#include <algorithm>

#include "bus/bus.h"
#include "bus/lifecycle.h"
#include "dds/security_files.h"
#include "host/topology.h"

namespace hpp {
namespace {

void SortUnique(std::vector<std::string>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

TopicGrant Node(std::string name, std::vector<std::string> publish, std::vector<std::string> subscribe) {
  publish.push_back(kTopicLifecycleUp);
  subscribe.push_back(kTopicLifecycleUp);
  subscribe.push_back(kTopicLifecycleDown);
  SortUnique(publish);
  SortUnique(subscribe);
  return {std::move(name), std::move(publish), std::move(subscribe)};
}

}  // namespace

std::vector<TopicGrant> TopicGrants(const Scenario& sc) {
  const Topology topo(sc);
  const auto assets = sc.Assets();
  std::vector<TopicGrant> grants;

  std::vector<std::string> grid_pub{kTopicGridFrequency, kTopicOperatorCommand, MeterSampleTopic(kHppId),
                                    kTopicLifecycleDown};
  const std::vector<std::string> grid_sub{kTopicAssetOutput};
  for (PlantId p : topo.plants) grid_pub.push_back(MeterSampleTopic(PlantEntityId(p)));
  grants.push_back(Node("grid", grid_pub, grid_sub));

  std::vector<std::string> hppc_pub{kTopicPlantDiagnostics};
  for (PlantId p : topo.plants) hppc_pub.push_back(PlantReferenceTopic(p));
  grants.push_back(Node("hppc", hppc_pub, {MeterSampleTopic(kHppId), kTopicPlantMeasurement, kTopicOperatorCommand}));

  for (PlantId p : topo.plants) {
    std::vector<std::string> pub{kTopicPlantMeasurement, kTopicPlantDiagnostics};
    for (const auto& a : assets) {
      if (a.plant == p) pub.push_back(AssetReferenceTopic(a.id));
    }
    grants.push_back(Node(PlantName(p), pub,
                          {MeterSampleTopic(PlantEntityId(p)), AssetMeasurementTopic(p), PlantReferenceTopic(p)}));
  }
  for (const auto& a : assets) {
    grants.push_back(Node(a.name, {AssetMeasurementTopic(a.plant), kTopicAssetOutput, kTopicAssetDiagnostics},
                          {kTopicGridFrequency, AssetReferenceTopic(a.id)}));
  }
  grants.push_back({kMonitorIdentity, {}, {"hpp/*"}});
  return grants;
}

}  // namespace hpp
