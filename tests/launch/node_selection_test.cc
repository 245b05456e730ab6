// Split runs over hosts (launch/node_selection.h): node selection with globs, the run id's domain
// and partition, the discovery-server argument.
#include "launch/node_selection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "core/config/config_node.h"
#include "tests/launch/config_error_of.h"

namespace hpp {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::vector<std::string> kNodes = {"grid", "hppc", "WPP", "SPP", "ESS", "wt01", "wt02", "wt03",
                                         "pv01", "pv02", "es01", "es02"};


TEST(SelectNodes, NamesAndGlobsInLauncherOrder) {
  EXPECT_THAT(SelectNodes("hppc,grid", kNodes), ElementsAre("grid", "hppc"));
  EXPECT_THAT(SelectNodes("wpp,wt*", kNodes), ElementsAre("WPP", "wt01", "wt02", "wt03"));
  EXPECT_THAT(SelectNodes(" es0[12] , ?PP", kNodes), ElementsAre("WPP", "SPP", "es01", "es02"));
  EXPECT_THAT(SelectNodes("wt0?,wt01", kNodes), ElementsAre("wt01", "wt02", "wt03"));  // overlaps once
  EXPECT_EQ(SelectNodes("*", kNodes), kNodes);
}

TEST(SelectNodes, TwoHostsCoverThePlantOnce) {
  const auto a = SelectNodes("grid,hppc,ESS,es*,SPP,pv*", kNodes);
  const auto b = SelectNodes("wpp,wt*", kNodes);
  std::multiset<std::string> both(a.begin(), a.end());
  both.insert(b.begin(), b.end());
  EXPECT_EQ(both, std::multiset<std::string>(kNodes.begin(), kNodes.end()));
}

TEST(SelectNodes, RefusesBadSelections) {
  EXPECT_THAT(ConfigErrorOf([] { SelectNodes("", kNodes); }), HasSubstr("empty selection"));
  EXPECT_THAT(ConfigErrorOf([] { SelectNodes("  ", kNodes); }), HasSubstr("empty selection"));
  EXPECT_THAT(ConfigErrorOf([] { SelectNodes("grid,,hppc", kNodes); }), HasSubstr("empty item"));
  EXPECT_THAT(ConfigErrorOf([] { SelectNodes("grid,", kNodes); }), HasSubstr("empty item"));
  EXPECT_THAT(ConfigErrorOf([] { SelectNodes("grid,wt9*", kNodes); }), HasSubstr("'wt9*' matches no node"));
  EXPECT_THAT(ConfigErrorOf([] { SelectNodes("gird", kNodes); }), HasSubstr("nodes: grid,hppc,WPP"));
  EXPECT_THAT(ConfigErrorOf([] { SelectNodes("grid,recorder", kNodes); }), HasSubstr("no recorder process"));
}

TEST(RunIdentity, DeterministicDomainAndPartition) {
  const RunIdentity a = DeriveRunIdentity("plant-7", std::nullopt);
  const RunIdentity b = DeriveRunIdentity("plant-7", std::nullopt);
  EXPECT_EQ(a.domain_id, b.domain_id);
  EXPECT_EQ(a.partition, "hpp-run-plant-7");
  EXPECT_EQ(a.domain_id, static_cast<int>(Fnv1a64("plant-7") % 233));
  // FNV-1a reference values (the published test vectors of the 64-bit variant).
  EXPECT_EQ(Fnv1a64(""), 14695981039346656037ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(DeriveRunIdentity("plant-7", 17).domain_id, 17);
  EXPECT_EQ(DeriveRunIdentity("plant-7", 232).domain_id, 232);
  // Every derived domain is one Fast DDS accepts, and the ids spread over the range.
  std::set<int> seen;
  for (int i = 0; i < 2000; ++i) {
    const int d = DeriveRunIdentity("run" + std::to_string(i), std::nullopt).domain_id;
    ASSERT_GE(d, 0);
    ASSERT_LE(d, 232);
    seen.insert(d);
  }
  EXPECT_GT(seen.size(), 200u);
}

TEST(RunIdentity, RefusesBadIdsAndDomains) {
  EXPECT_THAT(ConfigErrorOf([] { DeriveRunIdentity("", std::nullopt); }), HasSubstr("1 to 64 characters"));
  EXPECT_THAT(ConfigErrorOf([] { DeriveRunIdentity(std::string(65, 'x'), std::nullopt); }), HasSubstr("1 to 64"));
  EXPECT_THAT(ConfigErrorOf([] { DeriveRunIdentity("a b", std::nullopt); }), HasSubstr("got ' '"));
  EXPECT_THAT(ConfigErrorOf([] { DeriveRunIdentity("hpp-*", std::nullopt); }), HasSubstr("got '*'"));
  EXPECT_THAT(ConfigErrorOf([] { DeriveRunIdentity("ok", 233); }), HasSubstr("0..232, got 233"));
  EXPECT_THAT(ConfigErrorOf([] { DeriveRunIdentity("ok", -1); }), HasSubstr("0..232, got -1"));
}

TEST(DiscoveryServerArg, ModesAndAddresses) {
  for (const char* ok : {"on", "off", "auto", "10.211.0.1:11811", "127.0.0.1:1", "192.168.1.2:65535"}) {
    EXPECT_EQ(CheckDiscoveryServerArg(ok), ok);
  }
  EXPECT_FALSE(IsDiscoveryAddress("auto"));
  EXPECT_TRUE(IsDiscoveryAddress("10.211.0.1:11811"));
  for (const char* bad : {"yes", "10.211.0.1", "10.211.0.1:", "10.211.0.1:0", "10.211.0.1:70000", "host:11811",
                          "10.211.0.300:11811", "10.211.0.1:11a"}) {
    EXPECT_THAT(ConfigErrorOf([&] { CheckDiscoveryServerArg(bad); }), HasSubstr("IPV4:PORT")) << bad;
  }
}

TEST(LaunchPlacement, RunsAllUnlessSplit) {
  LaunchPlacement p;
  EXPECT_TRUE(p.Runs("wt01"));
  p.split = true;
  p.local = {"grid", "hppc"};
  EXPECT_TRUE(p.Runs("grid"));
  EXPECT_FALSE(p.Runs("wt01"));
}

}  // namespace
}  // namespace hpp
