#include "core/link/link_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "core/link/counter_random.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(CounterRandom, DrawsAreUniformAndDependOnEveryInput) {
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double u = DrawUniform01(1, 2, static_cast<std::uint64_t>(i), DrawStream::kDelay);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(sum2 / n - mean * mean, 1.0 / 12.0, 0.005);
  const double base = DrawUniform01(1, 2, 3, DrawStream::kDelay);
  EXPECT_NE(base, DrawUniform01(9, 2, 3, DrawStream::kDelay));
  EXPECT_NE(base, DrawUniform01(1, 9, 3, DrawStream::kDelay));
  EXPECT_NE(base, DrawUniform01(1, 2, 9, DrawStream::kDelay));
  EXPECT_NE(base, DrawUniform01(1, 2, 3, DrawStream::kLoss));
  EXPECT_EQ(base, DrawUniform01(1, 2, 3, DrawStream::kDelay));
  EXPECT_NE(HashLinkName("plant->asset:1"), HashLinkName("plant->asset:2"));
}

TEST(LinkModel, ConstantDelayAndNoLossByDefault) {
  LinkModelParams dut;
  dut.delay_ns = 123;
  for (std::uint64_t s = 0; s < 50; ++s) {
    const auto d = DecideLink(dut, 1, 77, static_cast<std::int64_t>(s) * 10, s);
    EXPECT_TRUE(d.delivered);
    EXPECT_EQ(d.delay_ns, 123);
  }
}

TEST(LinkModel, UniformDelayStaysInRangeAndCoversIt) {
  LinkModelParams dut;
  dut.delay_kind = DelayKind::kUniform;
  dut.min_delay_ns = 1'000'000;
  dut.max_delay_ns = 3'000'000;
  std::int64_t lo = INT64_MAX, hi = INT64_MIN;
  double sum = 0;
  const int n = 5000;
  for (int s = 0; s < n; ++s) {
    const auto d = DecideLink(dut, 5, 99, 0, static_cast<std::uint64_t>(s));
    ASSERT_TRUE(d.delivered);
    lo = std::min(lo, d.delay_ns);
    hi = std::max(hi, d.delay_ns);
    sum += static_cast<double>(d.delay_ns);
  }
  EXPECT_GE(lo, 1'000'000);
  EXPECT_LT(hi, 3'000'000);
  EXPECT_LT(lo, 1'010'000);
  EXPECT_GT(hi, 2'990'000);
  EXPECT_NEAR(sum / n, 2e6, 4 * 2e6 / std::sqrt(12.0 * n));
}

TEST(LinkModel, OutageWindowIsHalfOpen) {
  LinkModelParams dut;
  dut.outages.push_back({100, 200});
  EXPECT_TRUE(DecideLink(dut, 1, 1, 99, 0).delivered);
  EXPECT_FALSE(DecideLink(dut, 1, 1, 100, 1).delivered);
  EXPECT_FALSE(DecideLink(dut, 1, 1, 199, 2).delivered);
  EXPECT_TRUE(DecideLink(dut, 1, 1, 200, 3).delivered);
}

TEST(LinkModel, TraceIsAZeroOrderHoldOfTheStamp) {
  LinkModelParams dut;
  dut.delay_kind = DelayKind::kTrace;
  dut.trace = {{100, 5}, {200, 7}};
  EXPECT_EQ(DecideLink(dut, 1, 1, 0, 0).delay_ns, 5);
  EXPECT_EQ(DecideLink(dut, 1, 1, 150, 0).delay_ns, 5);
  EXPECT_EQ(DecideLink(dut, 1, 1, 200, 0).delay_ns, 7);
  EXPECT_EQ(DecideLink(dut, 1, 1, 1000, 0).delay_ns, 7);
}

TEST(LinkModel, KeepOrderNeverLetsASampleOvertake) {
  LinkModelParams dut;
  dut.keep_order = true;
  LinkOrderState state;
  EXPECT_EQ(ApplyKeepOrder(dut, state, 50), 50);
  EXPECT_EQ(ApplyKeepOrder(dut, state, 30), 50);
  EXPECT_EQ(ApplyKeepOrder(dut, state, 70), 70);
  dut.keep_order = false;
  EXPECT_EQ(ApplyKeepOrder(dut, state, 30), 30);
}

TEST(LinkModel, BadParametersThrowNamingTheField) {
  auto expect_throw = [](const LinkModelParams& p, const std::string& field) {
    try {
      p.Validate();
      ADD_FAILURE() << "expected a throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(field));
    }
  };
  LinkModelParams p;
  p.delay_ns = -1;
  expect_throw(p, "delay_ns");
  p = {};
  p.loss_probability = 1.5;
  expect_throw(p, "loss_probability");
  p = {};
  p.loss_probability = std::nan("");
  expect_throw(p, "loss_probability");
  p = {};
  p.delay_kind = DelayKind::kUniform;
  p.min_delay_ns = 10;
  p.max_delay_ns = 5;
  expect_throw(p, "max_delay_ns");
  p = {};
  p.outages.push_back({10, 10});
  expect_throw(p, "outage");
  p = {};
  p.delay_kind = DelayKind::kTrace;
  expect_throw(p, "trace");
}

TEST(LinkTable, ResolvesSingleLinkThenClassThenDefaultAndFollowsScheduledSteps) {
  LinkTable dut;
  LinkModelParams a, b, c;
  a.delay_ns = 1;
  b.delay_ns = 2;
  c.delay_ns = 3;
  dut.Set("plant->asset", a);
  dut.Set("plant->asset", b, SimTime::FromWholeSeconds(10));
  dut.Set("plant->asset:7", c, SimTime::FromWholeSeconds(5));
  EXPECT_EQ(dut.Resolve("plant->asset", 1, 0).delay_ns, 1);
  EXPECT_EQ(dut.Resolve("plant->asset", 1, SimTime::FromWholeSeconds(10).ns()).delay_ns, 2);
  EXPECT_EQ(dut.Resolve("plant->asset", 7, 0).delay_ns, 1) << "override starts at 5 s";
  EXPECT_EQ(dut.Resolve("plant->asset", 7, SimTime::FromWholeSeconds(6).ns()).delay_ns, 3);
  EXPECT_EQ(dut.Resolve("asset->plant", 7, 0).delay_ns, 0) << "default: no delay";
  EXPECT_THAT([&] { dut.Set("bogus->x", a); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("bogus->x")));
  EXPECT_THAT([&] { dut.Set("plant->asset:wt", a); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("key")));
  LinkModelParams bad;
  bad.loss_probability = -0.1;
  EXPECT_THAT([&] { dut.Set("plant->asset:3", bad); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("plant->asset:3")));
}

TEST(DelayTrace, LoadsBothHeaderFormats) {
  const auto ns = LoadDelayTrace(WriteTemp("trace_ns.csv", "stamp_ns,delay_ns\n0,1000\n# comment\n500,2000\n"));
  ASSERT_EQ(ns.size(), 2u);
  EXPECT_EQ(ns[1].stamp_ns, 500);
  EXPECT_EQ(ns[1].delay_ns, 2000);
  const auto s = LoadDelayTrace(WriteTemp("trace_s.csv", "t_s,delay_s\n0.0,0.1\n1.5,0.25\n"));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].stamp_ns, 1'500'000'000);
  EXPECT_EQ(s[1].delay_ns, 250'000'000);
}

TEST(DelayTrace, ErrorsNameTheFileAndLine) {
  const auto bad_num = WriteTemp("trace_bad.csv", "t_s,delay_s\n0,0.1\n1,abc\n");
  EXPECT_THAT([&] { LoadDelayTrace(bad_num); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("trace_bad.csv:3")));
  const auto bad_order = WriteTemp("trace_order.csv", "stamp_ns,delay_ns\n5,1\n5,2\n");
  EXPECT_THAT([&] { LoadDelayTrace(bad_order); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr(":3")));
  const auto bad_header = WriteTemp("trace_header.csv", "a,b\n");
  EXPECT_THAT([&] { LoadDelayTrace(bad_header); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("header")));
  EXPECT_THROW(LoadDelayTrace("/nonexistent/trace.csv"), std::invalid_argument);
}

TEST(LinkTable, FixedModelOnlyWhenOneModelHoldsForTheWholeRun) {
  LinkModelParams a;
  a.delay_ns = 250'000'000;
  LinkModelParams b;
  b.delay_ns = 10'000'000;
  LinkTable dut;
  EXPECT_EQ(dut.FixedModel("asset->plant", 3)->delay_ns, 0);  // nothing set: the default
  dut.Set("asset->plant", a);
  EXPECT_EQ(dut.FixedModel("asset->plant", 3)->delay_ns, 250'000'000);
  dut.Set("asset->plant:4", b);
  EXPECT_EQ(dut.FixedModel("asset->plant", 4)->delay_ns, 10'000'000);  // the single link wins
  dut.Set("asset->plant:5", b, SimTime::FromWholeSeconds(1));          // class before 1 s, then b
  EXPECT_FALSE(dut.FixedModel("asset->plant", 5).has_value());
  dut.Set("asset->plant", b, SimTime::FromWholeSeconds(2));            // a delay step on the class
  EXPECT_FALSE(dut.FixedModel("asset->plant", 3).has_value());
  EXPECT_EQ(dut.FixedModel("asset->plant", 4)->delay_ns, 10'000'000);
}

}  // namespace
}  // namespace hpp
