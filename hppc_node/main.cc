// hppc_node: the HPP controller (FROB, reserve dispatch, FRR), as its own process.
#include "host/node_host.h"
#include "hppc_node/hppc_node.h"

int main(int argc, char** argv) {
  hpp::NodeMainSpec spec;
  spec.executable = "hppc_node";
  spec.description =
      "HPP controller (paper Fig. 10/13): PI on the HPP PoC power with a MISO frequency response "
      "observer, reserve and energy dispatch over WPP/SPP/ESS, FRR from the operator's P_FRR_set.";
  spec.make_node = [](const hpp::Scenario& sc, const hpp::OperatingPoint& op, hpp::Bus& bus)
      -> std::unique_ptr<hpp::EmulatorNode> { return std::make_unique<hpp::HppcNode>(hpp::MakeHppcNodeParams(sc, op), bus); };
  return hpp::RunNodeMain(argc, argv, spec);
}
