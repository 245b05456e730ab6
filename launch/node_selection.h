#pragma once
// A run split over several hosts (issue #15, "Across hosts"): each host's hpp_launch starts only
// the nodes of --nodes SELECTION and joins the run named by --run-id ID. Everything the
// launchers must agree on is derived from the scenario and the run id alone, so two launchers
// given the same scenario and id form one run:
//   - the DDS domain: FNV-1a (64 bit) of the id, modulo 233 (0..232, the range Fast DDS accepts),
//     unless --domain names one;
//   - the DDS partition: "hpp-run-" + id.
// Node names are the launcher's process names (LauncherNodeNames): "grid", "hppc", the plants
// ("WPP", "SPP", "ESS") and the assets ("wt01", "pv01", "es01", ...). A selection is a comma
// separated list of shell globs (fnmatch: * ? [..]), matched without regard to case, so
// "grid,hppc" and "wpp,wt*" are selections; every item must match at least one node.
// These functions are DDS-free; errors are hpp::ConfigError with a message for the user.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/scenario/scenario.h"

namespace hpp {

struct RunIdentity {
  std::string run_id;     // empty: a run of its own (no --run-id)
  int domain_id = 0;      // 0..232
  std::string partition;  // "hpp-run-<id>"
};

// 64-bit FNV-1a of `text` (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t Fnv1a64(const std::string& text);

// The domain and partition of the run `run_id`. The id: 1..64 characters of [A-Za-z0-9._-].
// `domain` (from --domain) overrides the derived domain; it must be in 0..232.
RunIdentity DeriveRunIdentity(const std::string& run_id, std::optional<int> domain);

// Every node process of the scenario in the launcher's start order: grid, hppc, the present
// plants, the assets.
std::vector<std::string> LauncherNodeNames(const Scenario& scenario);

// The names of `all` that `selection` selects (in the order of `all`). Throws ConfigError for
// an empty selection or item, an item that matches no node (the message lists the names), or
// "recorder" (there is no recorder process: every node writes its own record shard).
std::vector<std::string> SelectNodes(const std::string& selection, const std::vector<std::string>& all);

// What one launcher runs of a run (RunMultiProcess): all nodes (not split) or its selection.
struct LaunchPlacement {
  std::string partition;            // the run's DDS partition; empty: "hpp-run-<launcher pid>"
  bool split = false;               // --nodes given: other nodes run elsewhere
  std::vector<std::string> local;   // split: the nodes this launcher starts
  std::vector<std::string> remote;  // split: the others
  std::string transport = "both";   // --transport shm|udp|both (dds/dds_bus.h DdsTransport)
  std::string discovery_address;    // --discovery-server ADDRESS:PORT (a server started elsewhere)

  bool Runs(const std::string& node) const;
};

// --discovery-server: "on", "off", "auto", or the IPv4 address and port of a running Fast DDS
// discovery server ("10.211.0.1:11811"). Returns the value unchanged; throws ConfigError naming
// what was expected.
std::string CheckDiscoveryServerArg(const std::string& value);
inline bool IsDiscoveryAddress(const std::string& value) { return value != "on" && value != "off" && value != "auto"; }

}  // namespace hpp
