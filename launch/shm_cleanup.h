#pragma once
// Removal of Fast DDS shared-memory files that nobody owns any more (issue #12: no
// shared-memory file of a run outlives it).
//
// Fast DDS 2.9 keeps each shared-memory segment as /dev/shm/fastrtps_<16 hex> and each port as
// /dev/shm/fastrtps_port<N> (plus its semaphore sem.fastrtps_port<N>_mutex). Beside each sits a
// lock file "<name>_el" that the owning process holds with flock() while it lives, so the kernel
// releases it when the process dies, however it dies. A file whose lock can be taken is a
// zombie of a dead process: removing it cannot disturb a live participant (this is the rule of
// `fastdds shm clean`). A participant deleted cleanly removes its own files; what is left
// after a run comes from processes that were killed.
#include <chrono>
#include <string>
#include <utility>

namespace hpp {

struct ShmCleanupResult {
  int segments = 0;   // zombie segments removed
  int ports = 0;      // zombie ports removed
  int in_use = 0;     // segments and ports still locked by a live process (left alone)
};

// Scans `dir` (default /dev/shm) and removes every zombie segment and port with its lock and
// semaphore files, if its lock file is older than `min_age` (a process of another run may be
// creating one right now). Never throws; files that vanish meanwhile are ignored.
//
// `own_ports` [first, last]: the port numbers of the run that just ended (Fast DDS numbers the
// shared-memory ports of domain d like its UDP ports, 7400 + 250 d + ...). A port of that range
// whose lock file is gone is removed too: participants that leave while a killed peer still
// maps their port leave the port file and its semaphore behind without a lock file. Such a port
// above the domain's own 250 (a large run's last participants spill into the next domain's
// numbers) may belong to a participant of a run on that domain that is taking it right now, so
// it is removed only once older than 1 s.
ShmCleanupResult RemoveZombieShmFiles(const std::string& dir = "/dev/shm",
                                      std::chrono::seconds min_age = std::chrono::seconds(10),
                                      std::pair<int, int> own_ports = {-1, -2});

// Ports of DDS domain `domain` (Fast DDS: 7400 + 250 domain up to the next domain's).
std::pair<int, int> DomainPortRange(int domain);

// Ports that `participants` participants of domain `domain` can take: participant id p listens
// on 7400 + 250 domain + 10 + 2 p (metatraffic) and + 11 + 2 p (user data), so from the 120th
// participant on they lie in the next domain's range. At least DomainPortRange(domain).
std::pair<int, int> RunPortRange(int domain, int participants);

}  // namespace hpp
