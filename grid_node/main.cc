// grid_node: single-bus power system, PoC meters and system-operator events; the lockstep time
// master of a run.
#include "grid_node/grid_node.h"
#include "host/node_host.h"

int main(int argc, char** argv) {
  hpp::NodeMainSpec spec;
  spec.executable = "grid_node";
  spec.description =
      "Single-bus power system (swing, reheat steam, hydro, AGC), PoC meters of the plants and "
      "the HPP, system-operator events (load step, AGC start, P_FRR_set); lockstep time master.";
  spec.lifecycle_master = true;
  spec.make_node = [](const hpp::Scenario& sc, const hpp::OperatingPoint& op, hpp::Bus& bus)
      -> std::unique_ptr<hpp::EmulatorNode> { return std::make_unique<hpp::GridNode>(hpp::MakeGridNodeParams(sc, op), bus); };
  return hpp::RunNodeMain(argc, argv, spec);
}
