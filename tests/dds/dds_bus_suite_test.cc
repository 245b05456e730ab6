// The lockstep suite (tests/bus/bus_suite.h) over the DDS bus: writer and reader in one
// participant, so the samples really go through Fast DDS (intra-process) and the gate waits for
// them. Each test gets its own domain id (hash of the test name) and a partition named after
// the test and the pid, so tests can run in parallel.
#include "dds/dds_bus.h"
#include "tests/bus/bus_suite.h"
#include "tests/dds/spawn.h"

namespace hpp::testing {
namespace {

std::unique_ptr<Bus> MakeDdsBus(BusConfig config) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  DdsBusOptions opt;
  opt.domain_id = 100 + static_cast<int>(HashLinkName(name) % 100);
  opt.participant_name = "suite";
  opt.partitions.push_back(UniquePartition(info->name()));
  return std::make_unique<DdsBus>(std::move(config), opt);
}

INSTANTIATE_TEST_SUITE_P(Dds, BusSuite, ::testing::Values(BusFlavour{"Dds", MakeDdsBus}), FlavourName);

}  // namespace
}  // namespace hpp::testing
