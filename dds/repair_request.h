#pragma once
// A secured participant's request to a peer process on this host: "create your participant
// anew" (SIGUSR1). Why the side that sees a stuck handshake asks the other: dds/dds_bus.cc. The
// peer announces a token (its pid and the process's start time) and the host's boot id; the
// pid is signalled only if it runs on this host and still has that start time, so a recycled
// pid is never signalled. No DDS here.

#include <string>

namespace hpp {

// Participant property names under which the token and the boot id are announced.
inline constexpr const char* kRepairTokenProperty = "hpp.repair.pid";
inline constexpr const char* kRepairBootIdProperty = "hpp.repair.boot_id";

// "pid:start time" of this process (start time: field 22 of /proc/self/stat).
std::string ThisProcessToken();
// The kernel's boot id (/proc/sys/kernel/random/boot_id): equal for every process of one host,
// network namespaces included.
const std::string& BootId();
// The pid a peer's token names, if that process runs on this host (boot_id) and has the
// token's start time now; else 0.
int SignalablePid(const std::string& token, const std::string& boot_id);

// Installs the SIGUSR1 handler (once per process), which only counts the requests.
void InstallRebuildRequestHandler();
// Requests received so far (async-signal-safe counter).
int RebuildRequestCount();

}  // namespace hpp
