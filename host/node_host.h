#pragma once
// Hosting nodes: the loop and start/stop policy written once (not in every main).
//
// RunNodeMain: the main() of every node executable. Common options (--scenario, --set,
// --domain, --partition, --log-level) plus the node's own ones; loads the scenario, builds the
// DDS bus, creates the node, waits for discovery, takes part in the lifecycle handshake
// (bus/lifecycle.h), then runs the node's ticks in lockstep (gated by its inputs) or in real
// time (paced by the wall clock), and reports DONE. The grid node is also the lifecycle master:
// it waits for every other node's READY before it publishes START.
// Exit codes: 0 done, 2 bad input (scenario/CLI), 3 run failure (discovery, missing input).

#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "bus/bus.h"
#include "core/scenario/operating_point.h"
#include "core/scenario/scenario.h"
#include "host/emulator_node.h"

namespace hpp {

struct NodeMainSpec {
  std::string executable;   // "asset_node"
  std::string description;  // --help text
  bool lifecycle_master = false;
  // Adds the node's own options to the app (called before parsing).
  std::function<void(CLI::App&)> add_options;
  // Builds the node after parsing; may throw ConfigError/std::invalid_argument for bad options.
  std::function<std::unique_ptr<EmulatorNode>(const Scenario&, const OperatingPoint&, Bus&)> make_node;
};

int RunNodeMain(int argc, char** argv, const NodeMainSpec& spec);

}  // namespace hpp
