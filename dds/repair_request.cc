#include "dds/repair_request.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>

namespace hpp {
namespace {

std::atomic<int> g_requests{0};
extern "C" void OnRebuildRequest(int) { g_requests.fetch_add(1, std::memory_order_relaxed); }

// Field 22 of /proc/PID/stat, "" when unreadable. The command name (field 2) may hold spaces and
// parentheses, so the fields are counted from the last ')'.
std::string StartTime(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto paren = stat.rfind(')');
  if (paren == std::string::npos) return "";
  std::istringstream fields(stat.substr(paren + 1));
  std::string field;
  for (int k = 3; fields >> field; ++k) {
    if (k == 22) return field;
  }
  return "";
}

}  // namespace

std::string ThisProcessToken() { return std::to_string(::getpid()) + ":" + StartTime(::getpid()); }

const std::string& BootId() {
  static const std::string id = [] {
    std::ifstream in("/proc/sys/kernel/random/boot_id");
    std::string line;
    std::getline(in, line);
    return line;
  }();
  return id;
}

int SignalablePid(const std::string& token, const std::string& boot_id) {
  const auto colon = token.find(':');
  if (colon == std::string::npos || colon + 1 == token.size() || boot_id.empty() || boot_id != BootId()) return 0;
  int pid = 0;
  try {
    std::size_t used = 0;
    pid = std::stoi(token.substr(0, colon), &used);
    if (used != colon) return 0;
  } catch (const std::exception&) {
    return 0;
  }
  if (pid <= 1) return 0;
  return StartTime(pid) == token.substr(colon + 1) ? pid : 0;
}

void InstallRebuildRequestHandler() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa {};
    sa.sa_handler = OnRebuildRequest;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(SIGUSR1, &sa, nullptr);
  });
}

int RebuildRequestCount() { return g_requests.load(std::memory_order_relaxed); }

}  // namespace hpp
