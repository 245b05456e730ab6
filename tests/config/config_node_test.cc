#include "core/config/config_node.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace hpp {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

// Runs `f` and returns the ConfigError message (empty if nothing was thrown).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kScenario =
    "grid:\n"
    "  inertia_s: 4\n"
    "  damping_pu: 0.5\n"
    "plant:\n"
    "  wt_count: 20\n"
    "  strategy: frob\n"
    "events:\n"
    "  - at_s: 150\n"
    "    load_step_pu: 0.05\n";

TEST(ConfigNodeTest, ReadsTypedValuesAndNestedSections) {
  const auto dut = ConfigNode::LoadString(kScenario, "s.yaml");
  const auto grid = dut.Child("grid");
  EXPECT_DOUBLE_EQ(grid.Number("inertia_s", Range::Positive()), 4.0);
  EXPECT_DOUBLE_EQ(grid.Number("damping_pu", Range::NonNegative()), 0.5);
  EXPECT_DOUBLE_EQ(grid.Number("f_nominal_hz", 50.0, Range::Positive()), 50.0);  // default
  const auto plant = dut.Child("plant");
  EXPECT_EQ(plant.Integer("wt_count", 0, 1000), 20);
  EXPECT_EQ(plant.Choice("strategy", {"frob", "open_loop", "model_based", "none"}), "frob");
  const auto events = dut.Sequence("events");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_DOUBLE_EQ(events[0].Number("at_s"), 150.0);
  EXPECT_DOUBLE_EQ(events[0].Number("load_step_pu"), 0.05);
  EXPECT_NO_THROW(dut.Finish());
}

TEST(ConfigNodeTest, ADuplicateKeyIsLocatedAtItsSecondOccurrence) {
  const std::string err = ErrorOf([] { ConfigNode::LoadString("name: d\nduration_s: 40\nduration_s: 600\n", "s.yaml"); });
  EXPECT_THAT(err, HasSubstr("s.yaml:3:1: duration_s: key given twice in one map (first at line 2)"));
  // Nested maps and maps inside lists are checked too; equal keys in different maps are fine.
  EXPECT_THAT(ErrorOf([] { ConfigNode::LoadString("a:\n  x: 1\n  x: 2\n", "n.yaml"); }), HasSubstr("n.yaml:3:3: x: key given twice"));
  EXPECT_THAT(ErrorOf([] { ConfigNode::LoadString("l:\n  - {k: 1, k: 2}\n", "l.yaml"); }), HasSubstr("l.yaml:2:12: k: key given twice"));
  EXPECT_EQ(ErrorOf([] { ConfigNode::LoadString("a: {x: 1}\nb: {x: 2}\n", "ok.yaml"); }), "");
}

TEST(ConfigNodeTest, AFileAboveTheSizeCapIsRefusedBeforeParsing) {
  const std::string path = ::testing::TempDir() + "/hpp_big_scenario.yaml";
  {
    std::ofstream f(path);
    f << "name: big\nseries: [";
    for (std::uintmax_t n = 0; n < ConfigNode::kMaxFileBytes / 8 + 1; ++n) f << "1.0, 2.0, ";
    f << "0]\n";
  }
  EXPECT_THAT(ErrorOf([&] { ConfigNode::LoadFile(path); }), HasSubstr("a scenario may have at most 1024 KiB"));
  EXPECT_THAT(ErrorOf([] { ConfigNode::LoadFile(::testing::TempDir()); }), HasSubstr("is a directory, expected a YAML file"));
  std::remove(path.c_str());
}

TEST(ConfigNodeTest, OutOfRangeNamesFileLineFieldAndValue) {
  const auto dut = ConfigNode::LoadString("grid:\n  inertia_s: -4\n", "bad.yaml");
  const std::string msg = ErrorOf([&] { dut.Child("grid").Number("inertia_s", Range::Positive()); });
  EXPECT_THAT(msg, HasSubstr("bad.yaml:2:"));
  EXPECT_THAT(msg, HasSubstr("grid.inertia_s"));
  EXPECT_THAT(msg, HasSubstr("> 0"));
  EXPECT_THAT(msg, HasSubstr("-4"));
}

TEST(ConfigNodeTest, UnknownKeyIsReportedWithHint) {
  const auto dut = ConfigNode::LoadString("grid:\n  inertia_s: 4\n  dampng_pu: 0.5\n", "t.yaml");
  const auto grid = dut.Child("grid");
  grid.Number("inertia_s");
  grid.Number("damping_pu", 0.5);
  const std::string msg = ErrorOf([&] { dut.Finish(); });
  EXPECT_THAT(msg, HasSubstr("t.yaml:3:3"));
  EXPECT_THAT(msg, HasSubstr("grid.dampng_pu: unknown key"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'damping_pu'"));
}

TEST(ConfigNodeTest, MissingRequiredKeyPointsAtItsTypo) {
  const auto dut = ConfigNode::LoadString("hpp:\n  p_ref_mv: 16\n", "t.yaml");
  EXPECT_THAT(ErrorOf([&] { dut.Child("hpp").Number("p_ref_mw"); }),
              HasSubstr("hpp.p_ref_mw: required number is missing (expected finite) (this section has 'p_ref_mv' at line 2: a typo?)"));
}

TEST(ConfigNodeTest, UnknownKeyInsideSequenceItem) {
  const auto dut = ConfigNode::LoadString("events:\n  - at_s: 1\n    lod_step_pu: 0.1\n", "e.yaml");
  for (const auto& ev : dut.Sequence("events")) {
    ev.Number("at_s");
    ev.Number("load_step_pu", 0.0);
  }
  EXPECT_THAT(ErrorOf([&] { dut.Finish(); }), HasSubstr("events[0].lod_step_pu: unknown key"));
}

TEST(ConfigNodeTest, UnreadTopLevelSectionIsUnknown) {
  const auto dut = ConfigNode::LoadString("grid: {}\nextra:\n  a: 1\n", "u.yaml");
  dut.OptionalChild("grid");
  EXPECT_THAT(ErrorOf([&] { dut.Finish(); }), HasSubstr("extra: unknown key"));
}

TEST(ConfigNodeTest, MalformedYamlGivesLine) {
  const std::string msg =
      ErrorOf([] { ConfigNode::LoadString("grid:\n  a: [1, 2\n  b: 3\n", "m.yaml"); });
  EXPECT_THAT(msg, HasSubstr("m.yaml:"));
  EXPECT_THAT(msg, HasSubstr("malformed YAML"));
}

TEST(ConfigNodeTest, MissingFileIsAnError) {
  EXPECT_THAT(ErrorOf([] { ConfigNode::LoadFile("/nonexistent/x.yaml"); }),
              HasSubstr("/nonexistent/x.yaml: cannot open file"));
}

TEST(ConfigNodeTest, WrongTypesAreRefused) {
  const auto dut = ConfigNode::LoadString(
      "a: hello\nb: .nan\nc: 3.5\nd: maybe\ne: [1, x]\nf: 7\n", "w.yaml");
  EXPECT_THAT(ErrorOf([&] { dut.Number("a"); }), HasSubstr("expected a finite number, got 'hello'"));
  EXPECT_THAT(ErrorOf([&] { dut.Number("b"); }), HasSubstr("expected a finite number"));
  EXPECT_THAT(ErrorOf([&] { dut.Integer("c", 0, 10); }), HasSubstr("expected an integer"));
  EXPECT_THAT(ErrorOf([&] { dut.Bool("d"); }), HasSubstr("expected true or false"));
  EXPECT_THAT(ErrorOf([&] { dut.Numbers("e"); }), HasSubstr("e[1]"));
  EXPECT_THAT(ErrorOf([&] { dut.Integer("f", 0, 5); }), HasSubstr("in [0, 5], got 7"));
  EXPECT_THAT(ErrorOf([&] { dut.Choice("a", {"x", "y"}); }), HasSubstr("one of {x, y}"));
  EXPECT_THAT(ErrorOf([&] { dut.Number("missing"); }), HasSubstr("missing: required number"));
}

TEST(ConfigNodeTest, OverridesReplaceCreateAndAreLocated) {
  auto dut = ConfigNode::LoadString(kScenario, "s.yaml");
  dut.ApplyOverride("grid.inertia_s=6");
  dut.ApplyOverride("links.plant->asset.delay_s=0.5");
  EXPECT_DOUBLE_EQ(dut.Child("grid").Number("inertia_s"), 6.0);
  EXPECT_DOUBLE_EQ(dut.Child("links").Child("plant->asset").Number("delay_s"), 0.5);
  dut.ApplyOverride("grid.damping_pu=-1");
  EXPECT_THAT(ErrorOf([&] { dut.Child("grid").Number("damping_pu", Range::NonNegative()); }),
              HasSubstr("(--set grid.damping_pu)"));
  EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride("novalue"); }), HasSubstr("key.path=value"));
  EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride("grid.inertia_s.x=1"); }),
              HasSubstr("is not a section"));
  // A key inside a map given by --set is located at the override, not at a line of the file.
  dut.ApplyOverride("record={decimate: {x: -1}}");
  EXPECT_THAT(ErrorOf([&] { dut.Child("record").Child("decimate").Integer("x", 1, 9); }),
              HasSubstr("s.yaml (--set record): record.decimate.x: expected an integer in [1, 9]"));
}

TEST(ConfigNodeTest, AnOverrideCanIndexAListThatExists) {
  auto dut = ConfigNode::LoadString(std::string(kScenario) + "  - at_s: 400\n    load_step_pu: 0.1\n"
                                    "series: [1, 2, 3]\n", "s.yaml");
  dut.ApplyOverride("events[1].at_s=20");
  dut.ApplyOverride("series[2]=7");
  const auto events = dut.Sequence("events");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_DOUBLE_EQ(events[0].Number("at_s"), 150.0);  // the other entry is untouched
  EXPECT_DOUBLE_EQ(events[1].Number("at_s"), 20.0);
  EXPECT_DOUBLE_EQ(events[1].Number("load_step_pu"), 0.1);
  EXPECT_EQ(dut.Numbers("series"), (std::vector<double>{1, 2, 7}));
  // The overridden value is located at the override, the entry's other keys in the file.
  dut.ApplyOverride("events[0].at_s=-1");
  EXPECT_THAT(ErrorOf([&] { dut.Sequence("events")[0].Number("at_s", Range::NonNegative()); }),
              HasSubstr("s.yaml (--set events[0].at_s): events[0].at_s"));
  EXPECT_THAT(ErrorOf([&] { dut.Sequence("events")[0].Number("load_step_pu", Range::Closed(1, 2)); }),
              AllOf(HasSubstr("s.yaml:9:"), HasSubstr("events[0].load_step_pu"), Not(HasSubstr("--set"))));
  // No new entries, no lists made up, no malformed indices.
  EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride("events[2].at_s=1"); }),
              HasSubstr("index 2 out of range: 'events' has 2 entries"));
  EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride("series[3]=1"); }), HasSubstr("'series' has 3 entries"));
  EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride("grid[0].inertia_s=1"); }), HasSubstr("'grid' is not a list"));
  EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride("nothing[0]=1"); }), HasSubstr("'nothing' is not a list"));
  EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride("series[1].x=1"); }), HasSubstr("'series[1]' is not a section"));
  for (const char* bad : {"events[].at_s=1", "events[x].at_s=1", "events[-1].at_s=1", "events[0.at_s=1",
                          "events[0]x.at_s=1"}) {
    EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride(bad); }), HasSubstr("expected key or key[index]")) << bad;
  }
  EXPECT_THAT(ErrorOf([&] { dut.ApplyOverride("[0]=1"); }), HasSubstr("empty component"));
}

TEST(ConfigNodeTest, RangeDescriptions) {
  EXPECT_EQ(Range::Positive().Describe(), "> 0");
  EXPECT_EQ(Range::Closed(0, 1).Describe(), "in [0, 1]");
  EXPECT_EQ(Range::HalfOpen(0, 50).Describe(), "in [0, 50)");
  EXPECT_FALSE(Range::HalfOpen(0, 50).Contains(50));
  EXPECT_TRUE(Range::HalfOpen(0, 50).Contains(0));
}

TEST(ConfigNodeTest, AssigningNodesNeverChangesTheTree) {
  // yaml-cpp's Node assignment writes into the tree; ConfigNode's rebinds the handle, so sorting
  // a list of entries (as the scenario loader does with kill/restart events) leaves the file's
  // content alone.
  ConfigNode root = ConfigNode::LoadString("events: [{at_s: 2, n: a}, {at_s: 1, n: b}]\n", "t.yaml");
  std::vector<ConfigNode> events = root.Sequence("events");
  const std::string before = root.Dump();
  std::swap(events[0], events[1]);
  std::sort(events.begin(), events.end(), [](const ConfigNode& x, const ConfigNode& y) {
    return x.Number("at_s") < y.Number("at_s");
  });
  EXPECT_EQ(root.Dump(), before);
  EXPECT_EQ(events[0].String("n"), "b");
  EXPECT_EQ(events[1].String("n"), "a");
}

TEST(ConfigNodeTest, ComplexKeysAndEmptyDocumentsAreLocatedErrors) {
  try {
    ConfigNode::LoadString("? [a]\n: 1\n", "t.yaml");
    FAIL() << "a list as a key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("t.yaml:1:"));
  }
  const ConfigNode empty = ConfigNode::LoadString("# nothing\n", "e.yaml");
  try {
    (void)empty.String("name");
    FAIL() << "missing key accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("e.yaml:1"));
  }
}

}  // namespace
}  // namespace hpp
