#include "launch/shm_cleanup.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <vector>

namespace hpp {
namespace {

// True when some live process holds the lock on `path` (flock, as Fast DDS takes it).
bool Locked(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // gone: nobody holds it
  const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);  // closing releases a lock this call took
  return locked;
}

}  // namespace

ShmCleanupResult RemoveZombieShmFiles(const std::string& dir, std::chrono::seconds min_age, std::pair<int, int> own_ports) {
  namespace fs = std::filesystem;
  static const std::regex segment_lock("fastrtps_[0-9a-f]{16}_el");
  static const std::regex port_lock("fastrtps_port[0-9]{1,5}_el");
  ShmCleanupResult r;
  std::vector<std::string> locks;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) locks.push_back(e.path().filename().string());
  for (const auto& name : locks) {
    const bool segment = std::regex_match(name, segment_lock);
    const bool port = !segment && std::regex_match(name, port_lock);
    if (!segment && !port) continue;
    const std::string base = name.substr(0, name.size() - 3);
    // A file created a moment ago may belong to a process of another run that has not taken its
    // lock yet: only files older than min_age count as zombies.
    const auto written = fs::last_write_time(dir + "/" + name, ec);
    if (ec || fs::file_time_type::clock::now() - written < min_age) continue;
    if (Locked(dir + "/" + name)) {
      ++r.in_use;
      continue;
    }
    fs::remove(dir + "/" + base, ec);
    fs::remove(dir + "/" + name, ec);
    if (port) fs::remove(dir + "/sem." + base + "_mutex", ec);
    ++(segment ? r.segments : r.ports);
  }
  // Ports of the run's own domain left without a lock file.
  static const std::regex port_file("fastrtps_port([0-9]{1,5})");
  for (const auto& name : locks) {
    std::smatch m;
    if (!std::regex_match(name, m, port_file)) continue;
    const int number = std::stoi(m[1].str());
    if (number < own_ports.first || number > own_ports.second || fs::exists(dir + "/" + name + "_el", ec)) continue;
    if (number > own_ports.first + 249) {
      // A live port gets its lock file within microseconds of its creation: 1 s is ample.
      const auto written = fs::last_write_time(dir + "/" + name, ec);
      if (ec || fs::file_time_type::clock::now() - written < std::chrono::seconds(1)) continue;
    }
    fs::remove(dir + "/" + name, ec);
    fs::remove(dir + "/sem." + name + "_mutex", ec);
    ++r.ports;
  }
  return r;
}

std::pair<int, int> DomainPortRange(int domain) { return {7400 + 250 * domain, 7400 + 250 * (domain + 1) - 1}; }

std::pair<int, int> RunPortRange(int domain, int participants) {
  const auto [first, last] = DomainPortRange(domain);
  return {first, std::max(last, first + 11 + 2 * (participants - 1))};
}

}  // namespace hpp
