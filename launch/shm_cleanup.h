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

namespace hpp {

struct ShmCleanupResult {
  int segments = 0;   // zombie segments removed
  int ports = 0;      // zombie ports removed
  int in_use = 0;     // segments and ports still locked by a live process (left alone)
};

// Scans `dir` (default /dev/shm) and removes every zombie segment and port with its lock and
// semaphore files, if its lock file is older than `min_age` (a process of another run may be
// creating one right now). Never throws; files that vanish meanwhile are ignored.
ShmCleanupResult RemoveZombieShmFiles(const std::string& dir = "/dev/shm",
                                      std::chrono::seconds min_age = std::chrono::seconds(10));

}  // namespace hpp
