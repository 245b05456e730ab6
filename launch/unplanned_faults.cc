#include "launch/unplanned_faults.h"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace hpp {

nlohmann::json ToJson(const UnplannedFault& f) {
  nlohmann::json j = {{"node", f.node},
                      {"kind", f.kind},
                      {"how", f.how},
                      {"pid", f.pid},
                      {"detected_wall_s", f.detected_wall_s},
                      {"sim_at_detection_s", f.sim_at_detection_s},
                      {"effect", f.effect}};
  j["died_at_s"] = f.died_at ? nlohmann::json(f.died_at->seconds()) : nlohmann::json(nullptr);
  if (f.kind == "freeze") j["frozen_for_s"] = f.frozen_for_s;
  if (f.restarted_at) j["restarted_at_s"] = f.restarted_at->seconds();
  return j;
}

Scenario WriteAndLoadScenario(const std::string& path, const std::string& header, const std::string& yaml) {
  std::ofstream(path) << header << yaml << "\n";
  return LoadScenario(path, {});
}

SimTime DeathStamp(const NodeSchedule& schedule, std::optional<std::int64_t> highest_stamp_ns, SimTime from) {
  if (!highest_stamp_ns) return schedule.NextTickAtOrAfter(from);
  return schedule.NextTickAtOrAfter(SimTime::FromNanoseconds(*highest_stamp_ns + 1));
}

namespace {
std::string AddNodeEvent(const std::string& yaml, const char* kind, const std::string& node, SimTime at) {
  YAML::Node root = YAML::Load(yaml);
  YAML::Node event(YAML::NodeType::Map);
  // Whole nanoseconds, as SimTime holds them (FromSeconds rounds to the nearest ns).
  const std::string at_text = fmt::format("{}.{:09}", at.ns() / 1'000'000'000, at.ns() % 1'000'000'000);
  event["at_s"] = YAML::Load(at_text);
  event["kind"] = kind;
  // Scenario node names are lower case (the plant processes are named WPP, SPP, ESS).
  std::string name = node;
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  event["node"] = name;
  event.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Node events = root["events"];
  if (!events || events.IsNull()) {
    root["events"] = YAML::Node(YAML::NodeType::Sequence);
    events = root["events"];
  }
  events.push_back(event);
  YAML::Emitter out;
  out << root;
  return out.c_str();
}
}  // namespace

std::string AddKillEvent(const std::string& yaml, const std::string& node, SimTime at) {
  return AddNodeEvent(yaml, "kill", node, at);
}

std::string AddRestartEvent(const std::string& yaml, const std::string& node, SimTime at) {
  return AddNodeEvent(yaml, "restart", node, at);
}

char ProcessState(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(in, text)) return 0;
  // "pid (comm) S ...": comm may hold spaces and parentheses, the state follows the last ')'.
  const auto close = text.rfind(')');
  if (close == std::string::npos || close + 2 >= text.size()) return 0;
  return text[close + 2];
}

}  // namespace hpp
