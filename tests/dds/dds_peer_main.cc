// Helper process of dds_test: echoes keyed samples. For every GridFrequency sample it receives
// (any key) it writes a MeterSample with the same key, stamp and f_hz back; exits after `count`
// echoes (0 on success, 1 on a timeout).
//   dds_peer --domain 150 --partition p --count 100
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>

#include "dds/dds_bus.h"
#include "idl/hpp_msgs.h"

int main(int argc, char** argv) {
  CLI::App app{"DDS echo peer (test helper)"};
  int domain = 0;
  std::string partition;
  int count = 0;
  app.add_option("--domain", domain)->required();
  app.add_option("--partition", partition);
  app.add_option("--count", count)->required();
  CLI11_PARSE(app, argc, argv);
  try {
    hpp::DdsBusOptions opt;
    opt.domain_id = domain;
    opt.participant_name = "dds_peer";
    if (!partition.empty()) opt.partitions.push_back(partition);
    hpp::BusConfig config;
    hpp::DdsBus bus(config, opt);
    hpp::EndpointOptions one;
    one.min_matched = 1;
    auto reader = bus.CreateReader<hpp::msg::GridFrequency>(hpp::kTopicGridFrequency, "grid->asset", one);
    auto writer = bus.CreateWriter<hpp::msg::MeterSample>(hpp::kTopicMeterSample, one);
    if (!bus.WaitForMatched(std::chrono::seconds(10))) return 1;
    int echoed = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    std::uint64_t seen = bus.signal().count();
    while (echoed < count) {
      for (const auto& item : reader->Take(hpp::SimTime::FromWholeSeconds(1'000'000))) {
        hpp::msg::MeterSample m;
        m.id(item.sample.id());
        m.f_hz(item.sample.f_hz());
        writer.Write(m, hpp::SimTime::FromNanoseconds(item.sample.stamp_ns()));
        ++echoed;
      }
      if (std::chrono::steady_clock::now() > deadline) return 1;
      seen = bus.signal().WaitChange(seen, std::chrono::steady_clock::now() + std::chrono::milliseconds(50));
    }
    bus.WaitForAcknowledgments(std::chrono::seconds(5));
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("dds_peer: {}", e.what());
    return 1;
  }
}
