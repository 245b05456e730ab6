// asset_node: one asset controller (WT, PV or ES) with its device physics, as its own process.
#include <cstdint>
#include <string>

#include "asset_node/asset_node.h"
#include "host/node_host.h"

int main(int argc, char** argv) {
  std::uint32_t id = 0;
  std::string kind;
  hpp::NodeMainSpec spec;
  spec.executable = "asset_node";
  spec.description =
      "Asset controller (paper Fig. 8: FFR + FCR from the local frequency, C_A1, C_A2) with its "
      "device physics (Type 4 WT, PV block or battery); one process per asset.";
  spec.add_options = [&](CLI::App& app) {
    app.add_option("--id", id, "asset id: WT 1001.., PV 2001.., ES 3001.. (see the scenario)")->required();
    app.add_option("--kind", kind, "device kind; must match the id's plant")
        ->check(CLI::IsMember({"wt", "pv", "es"}));
  };
  spec.make_node = [&](const hpp::Scenario& sc, const hpp::OperatingPoint& op, hpp::Bus& bus)
      -> std::unique_ptr<hpp::EmulatorNode> {
    return std::make_unique<hpp::AssetNode>(hpp::MakeAssetNodeParams(sc, op, id, kind), bus);
  };
  return hpp::RunNodeMain(argc, argv, spec);
}
