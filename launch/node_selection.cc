#include "launch/node_selection.h"

#include <arpa/inet.h>
#include <fnmatch.h>
#include <netinet/in.h>

#include <algorithm>

#include "core/plant_control/reserve_dispatch.h"
#include "host/topology.h"

namespace hpp {

std::uint64_t Fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

RunIdentity DeriveRunIdentity(const std::string& run_id, std::optional<int> domain) {
  if (run_id.empty() || run_id.size() > 64) {
    throw ConfigError("--run-id: 1 to 64 characters expected, got " + std::to_string(run_id.size()));
  }
  for (const char c : run_id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok) {
      throw ConfigError("--run-id '" + run_id + "': only letters, digits, '.', '_' and '-' are allowed (got '" +
                        std::string(1, c) + "')");
    }
  }
  constexpr int kDomains = 233;  // 0..232: Fast DDS derives the UDP ports from the domain id
  RunIdentity r;
  r.run_id = run_id;
  r.domain_id = static_cast<int>(Fnv1a64(run_id) % kDomains);
  if (domain) {
    if (*domain < 0 || *domain >= kDomains) {
      throw ConfigError("--domain must be in 0..232, got " + std::to_string(*domain));
    }
    r.domain_id = *domain;
  }
  r.partition = "hpp-run-" + run_id;
  return r;
}

std::vector<std::string> LauncherNodeNames(const Scenario& scenario) {
  std::vector<std::string> names = {"grid", "hppc"};
  const Topology topo(scenario);
  for (PlantId p : topo.plants) names.emplace_back(PlantName(p));
  for (const auto& a : scenario.Assets()) names.push_back(a.name);
  return names;
}

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

}  // namespace

std::vector<std::string> SelectNodes(const std::string& selection, const std::vector<std::string>& all) {
  if (Trim(selection).empty()) throw ConfigError("--nodes: empty selection (node names or globs, comma separated)");
  std::vector<bool> chosen(all.size(), false);
  std::size_t start = 0;
  while (start <= selection.size()) {
    const std::size_t comma = std::min(selection.find(',', start), selection.size());
    const std::string item = Trim(selection.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) throw ConfigError("--nodes '" + selection + "': an empty item (two commas, or a comma at an end)");
    std::string lower = item;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower == "recorder") {
      throw ConfigError("--nodes: there is no recorder process: every node writes its own record shard, and the "
                        "record is merged where the grid runs (hpp_merge); drop 'recorder'");
    }
    bool matched = false;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (::fnmatch(item.c_str(), all[i].c_str(), FNM_CASEFOLD) == 0) {
        chosen[i] = true;
        matched = true;
      }
    }
    if (!matched) {
      throw ConfigError("--nodes: '" + item + "' matches no node of the scenario (nodes: " + Joined(all) + ")");
    }
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (chosen[i]) out.push_back(all[i]);
  }
  return out;
}

bool LaunchPlacement::Runs(const std::string& node) const {
  return !split || std::find(local.begin(), local.end(), node) != local.end();
}

std::string CheckDiscoveryServerArg(const std::string& value) {
  if (!IsDiscoveryAddress(value)) return value;
  const std::string expected = "--discovery-server: on, off, auto or IPV4:PORT of a running server expected, got '" +
                               value + "'";
  const auto colon = value.rfind(':');
  if (colon == std::string::npos) throw ConfigError(expected);
  in_addr addr{};
  if (::inet_pton(AF_INET, value.substr(0, colon).c_str(), &addr) != 1) throw ConfigError(expected);
  const std::string port = value.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) < 1 || std::stoi(port) > 65535) {
    throw ConfigError(expected + " (port 1..65535)");
  }
  return value;
}

}  // namespace hpp
