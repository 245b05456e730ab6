#pragma once
// Who may write and read which topic in a secured run (DDS Security permissions, issue #15). The
// grants follow the control hierarchy and the routing of host/topology.h, and nothing more:
//   grid     writes grid frequency, operator commands, every meter topic, lifecycle down (it is
//            the lifecycle master); reads every plant's asset measurements
//   hppc     writes the plant references of the present plants; reads the HPP meter, plant
//            measurements, operator commands
//   plant X  writes the asset references of X's assets only, plant measurements; reads X's meter,
//            X's asset measurements, X's plant reference
//   asset    writes X's asset measurements; reads grid frequency and its own asset reference
//   every node: its diagnostics topic (if it has one), lifecycle up (write and read: rejoin
//            announcements travel member to member) and lifecycle down (read)
//   monitor  reads every topic (hpp/*), writes none (tools outside the control loop)
// Topic names are exact (no wildcards) except the monitor's.

#include <string>
#include <vector>

#include "core/scenario/scenario.h"

namespace hpp {

struct TopicGrant {
  std::string identity;                // node name or "monitor" (dds/security_files.h)
  std::vector<std::string> publish;    // sorted, unique
  std::vector<std::string> subscribe;  // sorted, unique
};

// Every node of the scenario (grid, hppc, the present plants, every asset), then the monitor.
std::vector<TopicGrant> TopicGrants(const Scenario& scenario);

}  // namespace hpp
