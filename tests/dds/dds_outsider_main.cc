// A participant from outside a run (issue #15 tests): joins the run's domain and partition
// (a wildcard like "hpp-run-*" matches any run), with or without a DDS Security identity, and
//   * reads the plant's topics (best effort, no deadline: it matches every writer) and counts
//     what it receives;
//   * optionally forges samples: --forge-asset-reference ID writes AssetReference samples for
//     asset ID with p_ref --forge-p-mw on hpp/asset_reference/ID; --junk adds what a careless
//     or hostile peer sends (NaN, a key nobody produces, a stamp past any run end).
// It prints "ready" once its endpoints exist (a test starts its run then), and at the end one
// JSON line (the only line if it could not join): {"participant": bool, "writer": "created"|"refused"|"none",
// "received": {topic: count}, "readers_refused": n, "written": n}.
// Exit 0 whatever it saw (the test judges), 1 on a bad command line.
//   dds_outsider --domain 201 --partition 'hpp-run-*' --listen-s 20 --forge-asset-reference 3001
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "bus/lifecycle.h"
#include "dds/dds_bus.h"
#include "host/topology.h"
#include "idl/hpp_msgs.h"

namespace {

using namespace std::chrono_literals;

hpp::EndpointOptions Listening() {
  hpp::EndpointOptions o;
  o.qos_profile = "hpp_diagnostics";  // best effort, no deadline: compatible with every writer
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS participant from outside a run (test helper)"};
  int domain = 0;
  std::string partition, keystore, identity;
  double listen_s = 10.0, forge_p_mw = -1.0;
  std::optional<std::uint32_t> forge_id;
  bool junk = false, realtime = false, wait_for_grid = false;
  app.add_option("--domain", domain)->required();
  app.add_option("--partition", partition);
  app.add_option("--secure", keystore, "keystore (dds/security_files.h); without it: no identity");
  app.add_option("--identity", identity, "with --secure: the identity to use");
  app.add_option("--listen-s", listen_s);
  app.add_option("--forge-asset-reference", forge_id);
  app.add_option("--forge-p-mw", forge_p_mw);
  app.add_flag("--junk", junk);
  app.add_flag("--realtime", realtime, "the run is in real time (writer QoS of that mode)");
  app.add_flag("--wait-for-grid", wait_for_grid,
               "with --secure: wait (up to 60 s) until the grid's frequency writer is matched, creating the "
               "participant anew if a security handshake is stuck (as a node does), then listen");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  hpp::DdsBusOptions opt;
  opt.domain_id = domain;
  opt.participant_name = "outsider";
  if (!partition.empty()) opt.partitions.push_back(partition);
  if (!keystore.empty()) opt.security = hpp::KeystoreIdentity(keystore, identity);
  hpp::BusConfig config;
  config.mode = realtime ? hpp::TimeMode::kRealTime : hpp::TimeMode::kLockstep;
  std::unique_ptr<hpp::DdsBus> bus;
  try {
    bus = std::make_unique<hpp::DdsBus>(config, opt);
  } catch (const std::exception& e) {
    spdlog::warn("outsider: {}", e.what());
    std::printf("{\"participant\": false, \"writer\": \"none\", \"received\": {}, \"readers_refused\": 0, \"written\": 0}\n");
    return 0;
  }
  // What a stranger would read first: frequency, operator commands, plant measurements, the
  // meters, the ESS assets' measurements and the reference of es01.
  std::map<std::string, std::shared_ptr<hpp::ReaderBase>> readers;
  auto listen = [&]<class T>(const std::string& topic) {
    try {
      readers[topic] = bus->CreateReader<T>(topic, "outsider", Listening());
    } catch (const std::exception& e) {
      spdlog::warn("outsider: reader on {} refused: {}", topic, e.what());
    }
  };
  if (wait_for_grid) {
    // A reader that must match the grid: WaitForMatched (below) then repairs a stuck handshake
    // (Fast DDS 2.9.1 now and then never finishes one; README "Secured run").
    hpp::EndpointOptions o = Listening();
    o.min_matched = 1;
    readers[hpp::kTopicGridFrequency] = bus->CreateReader<hpp::msg::GridFrequency>(hpp::kTopicGridFrequency, "outsider", o);
  } else {
    listen.operator()<hpp::msg::GridFrequency>(hpp::kTopicGridFrequency);
  }
  listen.operator()<hpp::msg::OperatorCommand>(hpp::kTopicOperatorCommand);
  listen.operator()<hpp::msg::PlantMeasurement>(hpp::kTopicPlantMeasurement);
  listen.operator()<hpp::msg::MeterSample>(hpp::MeterSampleTopic(hpp::kHppId));
  listen.operator()<hpp::msg::AssetMeasurement>(hpp::AssetMeasurementTopic(hpp::PlantId::kEss));
  // (Not the topic it forges: its own reader would count its own samples.)
  if (!forge_id) listen.operator()<hpp::msg::AssetReference>(hpp::AssetReferenceTopic(3001));

  std::optional<hpp::Writer<hpp::msg::AssetReference>> forged;
  std::string writer_state = "none";
  if (forge_id) {
    try {
      // With the QoS of the plant's own reference writer, so that the asset's reader matches it.
      forged.emplace(bus->CreateWriter<hpp::msg::AssetReference>(hpp::AssetReferenceTopic(*forge_id), hpp::Setpoints({})));
      writer_state = "created";
    } catch (const std::exception& e) {
      writer_state = "refused";
      spdlog::warn("outsider: writer refused: {}", e.what());
    }
  }
  // Every endpoint exists: a test may start the run now (it waits for this line).
  std::printf("ready\n");
  std::fflush(stdout);
  if (wait_for_grid && !bus->WaitForMatched(std::chrono::seconds(60))) {
    spdlog::warn("outsider: the grid's frequency writer never matched");
  }
  std::uint64_t written = 0;
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t k = 0;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(listen_s)) {
    if (forged) {
      // Stamps a plausible lockstep tick every 100 ms of sim time, up to 60 s, ahead of the run.
      hpp::msg::AssetReference m;
      m.id(*forge_id);
      m.p_ref_mw(forge_p_mw);
      forged->Write(m, hpp::SimTime::FromNanoseconds(100'000'000 * (k % 600) + 20'000'000));
      ++written;
      if (junk) {
        m.p_ref_mw(std::numeric_limits<double>::quiet_NaN());
        forged->Write(m, hpp::SimTime::FromNanoseconds(100'000'000 * (k % 600) + 30'000'000));
        m.p_ref_mw(0.5);
        m.id(9999);  // a key nobody produces
        forged->Write(m, hpp::SimTime::FromNanoseconds(100'000'000 * (k % 600) + 40'000'000));
        m.id(*forge_id);
        forged->Write(m, hpp::SimTime::FromWholeSeconds(1'000'000));  // past any run end
        written += 3;
      }
    }
    ++k;
    std::this_thread::sleep_for(100ms);
  }
  std::printf("{\"participant\": true, \"writer\": \"%s\", \"received\": {", writer_state.c_str());
  bool first = true;
  for (const auto& [topic, r] : readers) {
    std::printf("%s\"%s\": %llu", first ? "" : ", ", topic.c_str(), static_cast<unsigned long long>(r->arrived_count()));
    first = false;
  }
  std::printf("}, \"readers_refused\": %zu, \"written\": %llu}\n", (forge_id ? 5 : 6) - readers.size(),
              static_cast<unsigned long long>(written));
  std::fflush(stdout);
  return 0;
}
