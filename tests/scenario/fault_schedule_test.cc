// The process-fault schedule (core/scenario/fault_schedule.h): the exact kills, restarts, rejoin
// ticks and process lives of a closed set of scenarios, the queries the node hosts, the launcher
// and the in-process runner use, the absence windows the nodes expect (host/topology.h), and
// the refusal of fault lists that cannot be run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "core/scenario/fault_schedule.h"
#include "core/scenario/scenario.h"
#include "host/topology.h"
#include "tests/scenario/four_wt_two_es.h"

namespace hpp {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Periods: asset 20 ms, plant 100 ms, HPPC 200 ms, base step 10 ms: rejoin lag = 200 + 10 = 210 ms.
const std::string kBase =
    FourWtTwoEsScenario("time: {base_step_s: 0.01, asset_period_s: 0.02, plant_period_s: 0.1, hppc_period_s: 0.2}\n");

constexpr std::uint32_t kWpp = 1;
constexpr std::uint32_t kEss = 3;
constexpr std::uint32_t kWt01 = 1001;
constexpr std::uint32_t kEs02 = 3002;

SimTime Ms(std::int64_t ms) { return SimTime::FromMilliseconds(ms); }

// (The HPPC's FROB crossover must lie below pi / 200 ms.)
Scenario WithEvents(const std::string& events,
                    const std::string& hpp = "hpp: {p_ref_mw: 10, frob: {omega_c_rad_s: 10}}\n") {
  return ParseScenario(kBase + hpp + "events:\n" + events, "f.yaml");
}

std::string LoadError(const std::string& events) {
  try {
    WithEvents(events);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

using A = ProcessAction::Kind;
// (time in ms, kind, node id, node name, outage index) of every action.
using ActionRow = std::tuple<std::int64_t, A, std::uint32_t, std::string, std::size_t>;
std::vector<ActionRow> Rows(const FaultSchedule& s) {
  std::vector<ActionRow> rows;
  for (const auto& a : s.actions()) rows.emplace_back(a.at.ns() / 1'000'000, a.kind, a.node_id, a.node_name, a.outage);
  return rows;
}

std::vector<std::uint32_t> Ids(const std::vector<const ProcessOutage*>& outages) {
  std::vector<std::uint32_t> ids;
  for (const auto* o : outages) ids.push_back(o->node_id);
  return ids;
}

TEST(FaultScheduleTest, NoFaults) {
  const FaultSchedule s(WithEvents("  - {at_s: 5, kind: load_step, pu: 0.05}\n"));
  EXPECT_TRUE(s.empty());
  EXPECT_FALSE(s.has_restarts());
  EXPECT_TRUE(s.outages().empty());
  const FaultSchedule::Life life = s.LifeOf(kWt01);
  EXPECT_EQ(life.from, kZeroTime);
  EXPECT_EQ(life.until, Ms(100'000));
  EXPECT_FALSE(life.ends_killed);
  EXPECT_TRUE(life.barriers.empty());
}

TEST(FaultScheduleTest, KillOnly) {
  const FaultSchedule s(WithEvents("  - {at_s: 20, kind: kill, node: es02}\n"));
  EXPECT_THAT(Rows(s), ElementsAre(ActionRow{20'000, A::kKill, kEs02, "es02", 0}));
  ASSERT_EQ(s.outages().size(), 1u);
  const ProcessOutage& o = s.outages()[0];
  EXPECT_EQ(o.killed_at, Ms(20'000));
  EXPECT_FALSE(o.restarted());
  EXPECT_FALSE(o.join_at.has_value());
  EXPECT_EQ(o.back_at(), kMaxSimTime);
  EXPECT_FALSE(s.has_restarts());
  EXPECT_TRUE(s.Restarts().empty());
  // Alive up to its last tick before the kill, dead from the kill to the end.
  EXPECT_FALSE(s.DeadAt(kEs02, Ms(19'980)));
  EXPECT_TRUE(s.DeadAt(kEs02, Ms(20'000)));
  EXPECT_TRUE(s.DeadAt(kEs02, Ms(99'990)));
  EXPECT_FALSE(s.DeadAt(kWt01, Ms(50'000)));
  EXPECT_TRUE(s.KilledForGood(kEs02));
  EXPECT_FALSE(s.KilledForGood(kWt01));
  EXPECT_TRUE(s.OthersDeadAt(kWt01, Ms(20'000)));
  EXPECT_FALSE(s.OthersDeadAt(kEs02, Ms(20'000)));
  EXPECT_FALSE(s.OthersDeadAt(kWt01, Ms(19'990)));
  // Its only life ends at the kill; the others' lives have no barrier.
  const FaultSchedule::Life dies = s.LifeOf(kEs02);
  EXPECT_EQ(dies.from, kZeroTime);
  EXPECT_EQ(dies.until, Ms(20'000));
  EXPECT_TRUE(dies.ends_killed);
  EXPECT_TRUE(dies.barriers.empty());
  const FaultSchedule::Life other = s.LifeOf(kWt01);
  EXPECT_EQ(other.until, Ms(100'000));
  EXPECT_FALSE(other.ends_killed);
  EXPECT_TRUE(other.barriers.empty());
}

TEST(FaultScheduleTest, KillAndRestartOfAPlant) {
  // Listed out of order: the reader and the schedule sort by time.
  const FaultSchedule s(WithEvents("  - {at_s: 30, kind: restart, node: wpp}\n  - {at_s: 10, kind: kill, node: wpp}\n"));
  EXPECT_THAT(Rows(s), ElementsAre(ActionRow{10'000, A::kKill, kWpp, "wpp", 0},
                                   ActionRow{30'000, A::kRestart, kWpp, "wpp", 0}));
  ASSERT_EQ(s.outages().size(), 1u);
  const ProcessOutage& o = s.outages()[0];
  ASSERT_TRUE(o.restarted());
  EXPECT_EQ(*o.restart_at, Ms(30'000));
  // First plant tick (100 ms grid) at or after 30 s + 210 ms.
  EXPECT_EQ(*o.join_at, Ms(30'300));
  EXPECT_EQ(o.first_seq, 303);
  EXPECT_EQ(*o.launch_at, Ms(29'980));  // one asset period before the restart
  EXPECT_TRUE(s.has_restarts());
  EXPECT_EQ(s.RestartAt(kWpp, Ms(30'000)), &o);
  EXPECT_EQ(s.RestartAt(kWpp, Ms(10'000)), nullptr);
  EXPECT_EQ(s.RestartAt(kEss, Ms(30'000)), nullptr);
  EXPECT_TRUE(s.DeadAt(kWpp, Ms(30'200)));
  EXPECT_FALSE(s.DeadAt(kWpp, Ms(30'300)));
  EXPECT_FALSE(s.KilledForGood(kWpp));
  // First process: up to the kill. Restarted process: from the rejoin tick to the end.
  const FaultSchedule::Life first = s.LifeOf(kWpp);
  EXPECT_EQ(first.until, Ms(10'000));
  EXPECT_TRUE(first.ends_killed);
  const FaultSchedule::Life second = s.LifeOf(kWpp, &o);
  EXPECT_EQ(second.from, Ms(30'300));
  EXPECT_EQ(second.until, Ms(100'000));
  EXPECT_FALSE(second.ends_killed);
  EXPECT_TRUE(second.barriers.empty());
  // Every other node waits once, at the plant's restart.
  EXPECT_THAT(Ids(s.LifeOf(kWt01).barriers), ElementsAre(kWpp));
  EXPECT_THAT(Ids(s.LifeOf(kHppcNodeId).barriers), ElementsAre(kWpp));
}

TEST(FaultScheduleTest, RejoinTickFollowsTheNodesOwnPeriod) {
  // Same restart time, three periods: asset 20 ms, plant 100 ms, HPPC 200 ms grids after 40.21 s.
  const FaultSchedule s(WithEvents("  - {at_s: 10, kind: kill, node: wt01}\n"
                                   "  - {at_s: 10, kind: kill, node: ess}\n"
                                   "  - {at_s: 10, kind: kill, node: hppc}\n"
                                   "  - {at_s: 40, kind: restart, node: wt01}\n"
                                   "  - {at_s: 40, kind: restart, node: ess}\n"
                                   "  - {at_s: 40, kind: restart, node: hppc}\n"));
  ASSERT_EQ(s.outages().size(), 3u);
  EXPECT_EQ(*s.outages()[0].join_at, Ms(40'220));
  EXPECT_EQ(s.outages()[0].first_seq, 2011);
  EXPECT_EQ(*s.outages()[1].join_at, Ms(40'300));
  EXPECT_EQ(s.outages()[1].first_seq, 403);
  EXPECT_EQ(*s.outages()[2].join_at, Ms(40'400));
  EXPECT_EQ(s.outages()[2].first_seq, 202);
  // Equal times keep the file's order.
  EXPECT_THAT(Ids(s.Restarts()), ElementsAre(kWt01, kEss, kHppcNodeId));
  // A restarted node sees the others dead at its restart time (its short matching wait).
  EXPECT_TRUE(s.OthersDeadAt(kHppcNodeId, Ms(40'000)));
}

TEST(FaultScheduleTest, TwoNodesRestartedInTheOtherOrder) {
  const FaultSchedule s(WithEvents("  - {at_s: 10, kind: kill, node: wt01}\n"
                                   "  - {at_s: 20, kind: kill, node: hppc}\n"
                                   "  - {at_s: 40, kind: restart, node: hppc}\n"
                                   "  - {at_s: 50, kind: restart, node: wt01}\n"));
  EXPECT_THAT(Rows(s), ElementsAre(ActionRow{10'000, A::kKill, kWt01, "wt01", 0},
                                   ActionRow{20'000, A::kKill, kHppcNodeId, "hppc", 1},
                                   ActionRow{40'000, A::kRestart, kHppcNodeId, "hppc", 1},
                                   ActionRow{50'000, A::kRestart, kWt01, "wt01", 0}));
  // Outages in kill order, restarts in restart order.
  EXPECT_THAT(Ids(s.OutagesOf(kWt01)), ElementsAre(kWt01));
  EXPECT_THAT(Ids(s.Restarts()), ElementsAre(kHppcNodeId, kWt01));
  EXPECT_EQ(*s.outages()[0].join_at, Ms(50'220));
  EXPECT_EQ(*s.outages()[1].join_at, Ms(40'400));
  // The HPPC restarts while wt01 is still dead.
  EXPECT_TRUE(s.OthersDeadAt(kHppcNodeId, Ms(40'000)));
  EXPECT_FALSE(s.OthersDeadAt(kWt01, Ms(50'000)));
  // A node alive throughout waits at both restarts, in restart order.
  EXPECT_THAT(Ids(s.LifeOf(kWpp).barriers), ElementsAre(kHppcNodeId, kWt01));
  // The restarted HPPC waits for wt01's later restart only; the restarted wt01 for nothing.
  const FaultSchedule::Life hppc = s.LifeOf(kHppcNodeId, s.RestartAt(kHppcNodeId, Ms(40'000)));
  EXPECT_EQ(hppc.from, Ms(40'400));
  EXPECT_THAT(Ids(hppc.barriers), ElementsAre(kWt01));
  EXPECT_TRUE(s.LifeOf(kWt01, s.RestartAt(kWt01, Ms(50'000))).barriers.empty());
  // wt01's first life ends at its kill, before the HPPC's restart: no barrier.
  EXPECT_TRUE(s.LifeOf(kWt01).barriers.empty());
}

TEST(FaultScheduleTest, KillRestartKill) {
  const FaultSchedule s(WithEvents("  - {at_s: 10, kind: kill, node: wt01}\n"
                                   "  - {at_s: 20, kind: restart, node: wt01}\n"
                                   "  - {at_s: 60, kind: kill, node: wt01}\n"));
  EXPECT_THAT(Rows(s), ElementsAre(ActionRow{10'000, A::kKill, kWt01, "wt01", 0},
                                   ActionRow{20'000, A::kRestart, kWt01, "wt01", 0},
                                   ActionRow{60'000, A::kKill, kWt01, "wt01", 1}));
  ASSERT_EQ(s.outages().size(), 2u);
  EXPECT_EQ(*s.outages()[0].join_at, Ms(20'220));
  EXPECT_EQ(s.outages()[1].back_at(), kMaxSimTime);
  EXPECT_TRUE(s.KilledForGood(kWt01));
  EXPECT_TRUE(s.DeadAt(kWt01, Ms(15'000)));
  EXPECT_FALSE(s.DeadAt(kWt01, Ms(40'000)));
  EXPECT_TRUE(s.DeadAt(kWt01, Ms(60'000)));
  // The second process lives from the rejoin tick to the second kill.
  const FaultSchedule::Life second = s.LifeOf(kWt01, &s.outages()[0]);
  EXPECT_EQ(second.from, Ms(20'220));
  EXPECT_EQ(second.until, Ms(60'000));
  EXPECT_TRUE(second.ends_killed);
}

TEST(FaultScheduleTest, ARestartThatWouldRejoinAfterTheEndIsRefused) {
  // 99.95 s + 210 ms -> the first plant tick 100.2 s lies after the run end (100 s): the new
  // process would never tick (over DDS it waited for the inputs of its rejoin tick until the
  // launcher's end watchdog stopped it and the grid). A restart at 99.65 s rejoins in time:
  // 99.65 + 0.21 = 99.86 s, the ESS's next 100 ms tick 99.9 s.
  EXPECT_THAT(LoadError("  - {at_s: 90, kind: kill, node: ess}\n  - {at_s: 99.95, kind: restart, node: ess}\n"),
              HasSubstr("events[1].at_s: restart of 'ess' at 99.95 s: its process would rejoin at 100.2 s (its "
                        "restart + the rejoin lag 0.21 s, at its next tick), at or after the run end 100 s"));
  const FaultSchedule s(WithEvents("  - {at_s: 90, kind: kill, node: ess}\n  - {at_s: 99.65, kind: restart, node: ess}\n"));
  const ProcessOutage& o = s.outages()[0];
  EXPECT_EQ(*o.join_at, Ms(99'900));
  EXPECT_FALSE(s.KilledForGood(kEss));
  const FaultSchedule::Life after = s.LifeOf(kEss, &o);
  EXPECT_EQ(after.from, Ms(99'900));
  EXPECT_EQ(after.until, Ms(100'000));
  EXPECT_THAT(Ids(s.LifeOf(kWt01).barriers), ElementsAre(kEss));
}

TEST(FaultScheduleTest, TheArchitectureDoesNotMoveTheFaults) {
  // Centralized, every node process still runs (FFR and FCR move into the HPPC; plants and
  // assets run without reserves), so kills and restarts are scheduled the same.
  const std::string events = "  - {at_s: 10, kind: kill, node: ess}\n  - {at_s: 30, kind: restart, node: ess}\n";
  const FaultSchedule distributed(WithEvents(events));
  const FaultSchedule centralized(
      WithEvents(events, "hpp: {p_ref_mw: 10, frob: {omega_c_rad_s: 10}, architecture: centralized}\n"));
  EXPECT_EQ(Rows(centralized), Rows(distributed));
  EXPECT_THAT(Rows(centralized), ElementsAre(ActionRow{10'000, A::kKill, kEss, "ess", 0},
                                             ActionRow{30'000, A::kRestart, kEss, "ess", 0}));
  EXPECT_EQ(*centralized.outages()[0].join_at, Ms(30'300));
}

TEST(FaultScheduleTest, NodesExpectTheOutagesAsAbsenceWindows) {
  const Scenario sc = WithEvents("  - {at_s: 10, kind: kill, node: wt01}\n"
                                 "  - {at_s: 20, kind: restart, node: wt01}\n"
                                 "  - {at_s: 60, kind: kill, node: wt01}\n"
                                 "  - {at_s: 30, kind: kill, node: hppc}\n");
  const Topology topo(sc);
  const NodeSchedule wt01 = topo.ScheduleOf(kWt01);
  ASSERT_EQ(wt01.absent.size(), 2u);
  EXPECT_EQ(wt01.absent[0].from, Ms(10'000));
  EXPECT_EQ(wt01.absent[0].to, Ms(20'220));
  EXPECT_EQ(wt01.absent[1].from, Ms(60'000));
  EXPECT_EQ(wt01.absent[1].to, kMaxSimTime);
  EXPECT_TRUE(wt01.IsTick(Ms(9'980)));
  EXPECT_FALSE(wt01.IsTick(Ms(10'000)));
  EXPECT_FALSE(wt01.IsTick(Ms(20'200)));
  EXPECT_TRUE(wt01.IsTick(Ms(20'220)));
  EXPECT_EQ(wt01.NextTickAtOrAfter(Ms(10'000)), Ms(20'220));
  // The rejoin tick is where the sequence numbers of the new process start.
  EXPECT_EQ(wt01.TickIndex(Ms(20'220)), topo.faults.outages()[0].first_seq);
  const NodeSchedule hppc = topo.ScheduleOf(kHppcNodeId);
  ASSERT_EQ(hppc.absent.size(), 1u);
  EXPECT_EQ(hppc.NextTickAtOrAfter(Ms(29'900)), kMaxSimTime);
  EXPECT_TRUE(topo.ScheduleOf(kWpp).absent.empty());
  // The windows pass NodeSchedule's own check (sorted, disjoint, non-empty).
  EXPECT_NO_THROW(wt01.Validate(sc.timing.base_step));
}

// ---- fault lists that cannot be run ---------------------------------------------------------

ProcessFault Fault(std::int64_t at_ms, ProcessFault::Kind kind, std::uint32_t id, const std::string& name) {
  ProcessFault f;
  f.at = Ms(at_ms);
  f.kind = kind;
  f.node_id = id;
  f.node_name = name;
  return f;
}
constexpr auto kKill = ProcessFault::Kind::kKill;
constexpr auto kRestart = ProcessFault::Kind::kRestart;

TimingSpec Timing() {
  TimingSpec t;
  t.duration = Ms(100'000);
  t.hppc_period = Ms(200);
  return t;
}

// The error of FaultSchedule(timing, faults, nodes) as "index field: detail".
std::string ScheduleError(const std::vector<ProcessFault>& faults, const std::vector<std::uint32_t>& nodes = {}) {
  try {
    FaultSchedule s(Timing(), faults, nodes);
  } catch (const FaultScheduleError& e) {
    EXPECT_THAT(e.what(), HasSubstr(e.detail()));
    return std::to_string(e.fault_index()) + " " + e.field() + ": " + e.detail();
  }
  return "";
}

TEST(FaultScheduleTest, RefusesFaultListsThatCannotBeRun) {
  EXPECT_EQ(ScheduleError({Fault(1'000, kRestart, kWt01, "wt01")}),
            "0 node: restart of 'wt01' at 1 s needs an earlier kill of it");
  EXPECT_EQ(ScheduleError({Fault(1'000, kKill, 1007, "wt07")}, {kWpp, kWt01, kHppcNodeId}),
            "0 node: unknown node 'wt07' (id 1007): not a node of this run that can be killed or restarted");
  EXPECT_THAT(ScheduleError({Fault(1'000, kKill, kGridNodeId, "grid")}, {kWpp, kWt01, kHppcNodeId}),
              HasSubstr("0 node: unknown node 'grid'"));
  EXPECT_EQ(ScheduleError({Fault(1'000, kKill, kWt01, "wt01"), Fault(2'000, kKill, kWt01, "wt01")}),
            "1 node: 'wt01' is killed again at 2 s (killed at 1 s with no restart in between)");
  EXPECT_EQ(ScheduleError({Fault(1'000, kKill, kWt01, "wt01"), Fault(1'000, kRestart, kWt01, "wt01")}),
            "1 at_s: restart of 'wt01' must come after its kill (1 s)");
  EXPECT_EQ(ScheduleError({Fault(100'000, kKill, kWt01, "wt01")}),
            "0 at_s: kill of 'wt01' at 100 s lies outside the run [0, 100 s)");
  // The index is the position in time order, whatever the order given.
  EXPECT_EQ(ScheduleError({Fault(5'000, kRestart, kWt01, "wt01"), Fault(9'000, kKill, kEss, "ess"),
                           Fault(1'000, kRestart, kEss, "ess")}),
            "0 node: restart of 'ess' at 1 s needs an earlier kill of it");
  // A kill of a restarted node before its new process has rejoined (30 s + 210 ms on the 100 ms
  // grid: 30.3 s): the new process would not know it is dead already.
  const std::vector<ProcessFault> early{Fault(10'000, kKill, kWpp, "wpp"), Fault(30'000, kRestart, kWpp, "wpp"),
                                        Fault(30'200, kKill, kWpp, "wpp")};
  EXPECT_EQ(ScheduleError(early), "2 at_s: kill of 'wpp' at 30.2 s comes before its restarted process rejoins at 30.3 s "
                                  "(its restart + the rejoin lag 0.21 s, at its next tick); kill it at or after the rejoin");
  std::vector<ProcessFault> at_rejoin = early;
  at_rejoin[2].at = Ms(30'300);
  EXPECT_NO_THROW(FaultSchedule(Timing(), at_rejoin));
}

TEST(FaultScheduleTest, TheReaderLocatesScheduleErrorsAtTheirEvent) {
  EXPECT_THAT(LoadError("  - {at_s: 10, kind: kill, node: wpp}\n"
                        "  - {at_s: 30.2, kind: kill, node: wpp}\n"
                        "  - {at_s: 30, kind: restart, node: wpp}\n"),
              HasSubstr("events[1].at_s: kill of 'wpp' at 30.2 s comes before its restarted process rejoins at 30.3 s"));
  EXPECT_THAT(LoadError("  - {at_s: 3, kind: restart, node: es01}\n"),
              HasSubstr("events[0].node: restart of 'es01' at 3 s needs an earlier kill of it"));
}

}  // namespace
}  // namespace hpp
