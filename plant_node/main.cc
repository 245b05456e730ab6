// plant_node: one plant controller (WPP, SPP or ESS) with FROB and dispatch, as its own process.
#include <string>

#include "host/node_host.h"
#include "plant_node/plant_node.h"

int main(int argc, char** argv) {
  std::string plant;
  hpp::NodeMainSpec spec;
  spec.executable = "plant_node";
  spec.description =
      "Plant controller (paper Fig. 9/11): PI on the plant PoC power with a frequency response "
      "observer (FROB) or another compensation strategy, and dispatch to its assets.";
  spec.add_options = [&](CLI::App& app) {
    app.add_option("--plant", plant, "which plant")->required()->check(CLI::IsMember({"WPP", "SPP", "ESS"}));
  };
  spec.make_node = [&](const hpp::Scenario& sc, const hpp::OperatingPoint& op, hpp::Bus& bus)
      -> std::unique_ptr<hpp::EmulatorNode> {
    const hpp::PlantId id = plant == "WPP" ? hpp::PlantId::kWpp : plant == "SPP" ? hpp::PlantId::kSpp : hpp::PlantId::kEss;
    return std::make_unique<hpp::PlantNode>(hpp::MakePlantNodeParams(sc, op, id), bus);
  };
  return hpp::RunNodeMain(argc, argv, spec);
}
