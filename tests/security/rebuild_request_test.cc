// A secured participant that a peer asks to rebuild (SIGUSR1, dds/dds_bus.cc: the requester of a
// stuck handshake cannot see it, the replier can) creates itself anew while its endpoints still
// wait for matching, and ignores the request once they are matched.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "bus/reader.h"
#include "dds/dds_bus.h"
#include "dds/security_files.h"
#include "bus/message_traits.h"
#include "security/keystore.h"
#include "tests/dds/spawn.h"

namespace hpp {
namespace {

using namespace std::chrono_literals;

constexpr const char* kTopic = "hpp/repair_test";

std::string Keystore() {
  const auto dir = std::filesystem::temp_directory_path() / ("hpp_rebuild_request_" + std::to_string(::getpid()));
  KeystoreOptions o;
  o.dir = dir.string();
  o.overwrite = true;
  InitKeystore({TopicGrant{"a", {kTopic}, {kTopic}}}, o);
  return o.dir;
}

DdsBusOptions Secured(const std::string& keystore, const std::string& test) {
  DdsBusOptions opt;
  opt.domain_id = 219;
  opt.participant_name = "rebuild_request_test";
  opt.partitions.push_back(testing::UniquePartition(test));
  opt.security = KeystoreIdentity(keystore, "a");
  return opt;
}

// A secured real-time bus of identity "a" with a keystore of its own, removed at the end.
class RebuildRequest : public ::testing::Test {
 protected:
  void SetUp() override {
    keystore_ = Keystore();
    config_.mode = TimeMode::kRealTime;
  }
  void TearDown() override { std::filesystem::remove_all(keystore_); }
  DdsBus Bus(const std::string& test) { return DdsBus(config_, Secured(keystore_, test)); }

 private:
  std::string keystore_;
  BusConfig config_;
};

TEST_F(RebuildRequest, AWaitingSecuredParticipantIsCreatedAnewOnAPeersRequest) {
  DdsBus dut = Bus("waiting");
  EndpointOptions o;
  o.min_matched = 1;  // a writer that never comes
  auto r = dut.CreateReader<msg::MeterSample>(kTopic, "meter->plant", o);
  std::thread peer([] {
    std::this_thread::sleep_for(500ms);
    ::kill(::getpid(), SIGUSR1);  // what a stuck peer sends
  });
  EXPECT_FALSE(dut.WaitForMatched(3s));
  peer.join();
  EXPECT_EQ(dut.discovery_restarts(), 1);
}

TEST_F(RebuildRequest, AMatchedParticipantIgnoresTheRequest) {
  DdsBus dut = Bus("matched");
  EndpointOptions o;
  o.min_matched = 1;
  auto w = dut.CreateWriter<msg::MeterSample>(kTopic, o);
  auto r = dut.CreateReader<msg::MeterSample>(kTopic, "meter->plant", o);
  ASSERT_TRUE(dut.WaitForMatched(10s));  // its own writer and reader
  ::kill(::getpid(), SIGUSR1);
  EXPECT_TRUE(dut.WaitForMatched(1s));
  EXPECT_EQ(dut.discovery_restarts(), 0);
}

}  // namespace
}  // namespace hpp
