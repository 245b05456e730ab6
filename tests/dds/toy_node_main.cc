// One toy-loop node in its own process over DDS (helper of tests/dds and bench/bus_bench).
//   toy_node --role plant --domain 57 --partition run1 --seed 3 --end-ms 2000 --log plant.csv
// Joins the lifecycle handshake (member id = role number; master id 0), runs lockstep, exits 0 on
// success, 2 on a lockstep input timeout, 3 on a handshake timeout.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "bus/lifecycle.h"
#include "dds/dds_bus.h"
#include "dds/domain_id.h"
#include "bus/toy_loop.h"

int main(int argc, char** argv) {
  CLI::App app{"Toy-loop lockstep node over DDS (test and bench helper)"};
  std::string role_name, partition, log_path;
  std::optional<int> domain;
  std::uint64_t seed = 1;
  std::int64_t end_ms = 2000;
  int grace_ms = 5000;
  std::uint32_t key = 0, plants = 1;
  app.add_option("--role", role_name, "operator | controller | plant")->required();
  app.add_option("--domain", domain, "DDS domain id 0..232 (default: env HPP_DOMAIN_ID or 0)");
  app.add_option("--partition", partition, "DDS partition isolating this run");
  app.add_option("--seed", seed, "run seed of the link models");
  app.add_option("--end-ms", end_ms, "run end in ms of sim time (the master's START overrides)");
  app.add_option("--grace-ms", grace_ms, "wall-clock grace of the lockstep input wait");
  app.add_option("--log", log_path, "CSV log file")->required();
  app.add_option("--key", key, "plant key (plant role)");
  app.add_option("--plants", plants, "number of plants (controller role)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto role = hpp::toy::ParseRole(role_name);
    hpp::DdsBusOptions opt;
    opt.domain_id = hpp::ResolveDomainId(domain);
    opt.participant_name = "toy_" + role_name + (role == hpp::toy::Role::kPlant ? std::to_string(key) : "");
    if (!partition.empty()) opt.partitions.push_back(partition);
    hpp::DdsBus bus(hpp::toy::ToyBusConfig(seed), opt);
    std::FILE* log = std::fopen(log_path.c_str(), "w");
    if (log == nullptr) throw std::runtime_error("cannot write " + log_path);
    hpp::toy::ToyNode node(role, bus, log, std::chrono::milliseconds(grace_ms), key, plants);
    hpp::LifecycleMember member(bus, hpp::toy::MemberId(role, key), role_name);
    if (!bus.WaitForMatched(std::chrono::seconds(10))) return 3;
    member.AnnounceReady();
    const auto end = member.WaitForStart(std::chrono::seconds(20));
    if (!end) return 3;
    const auto result = hpp::RunLockstep(node, node.gate(), *end);
    std::fclose(log);
    bus.WaitForAcknowledgments(std::chrono::seconds(5));
    member.AnnounceDone(result.failure ? result.failure->ToString() : "");
    bus.WaitForAcknowledgments(std::chrono::seconds(5));
    return result.failure ? 2 : 0;
  } catch (const std::exception& e) {
    spdlog::error("toy_node: {}", e.what());
    return 1;
  }
}
