// The configure step of the nodes (Make*NodeParams): what each node does in the distributed and
// the centralized architecture is decided there (with core/scenario/controller_config.h), and bad
// input is refused there with a ConfigError that names the node and the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "asset_node/asset_node.h"
#include "core/config/config_node.h"
#include "core/plant_control/nominal_models.h"
#include "core/scenario/controller_config.h"
#include "grid_node/grid_node.h"
#include "hppc_node/hppc_node.h"
#include "plant_node/plant_node.h"

namespace hpp {
namespace {

using ::testing::HasSubstr;

Scenario Small(std::vector<std::string> overrides = {}) {
  return LoadScenario(std::string(HPP_LAUNCH_DIR) + "/benchmark_wpp_ess_small.yaml", overrides);
}

Scenario Centralized() { return Small({"hpp.architecture=centralized"}); }

template <class F>
std::string ConfigErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr std::uint32_t kEs01 = 3001;  // holds FFR and FCR reserve in the small plant

TEST(NodeParams, DistributedAssetRunsItsOwnShareOfTheReserves) {
  const Scenario sc = Small();
  const OperatingPoint op = InitialOperatingPoint(sc);
  const AssetOperatingPoint& a = op.asset(kEs01);
  ASSERT_GT(a.reserve_up.ffr_mw, 0.0);
  ASSERT_GT(a.reserve_up.fcr_mw, 0.0);
  const AssetNodeParams p = MakeAssetNodeParams(sc, op, kEs01);
  EXPECT_EQ(p.controller.fc.reserve_up, a.reserve_up);
  EXPECT_EQ(p.controller.fc.reserve_down, a.reserve_down);
  EXPECT_EQ(p.controller.fc.p_rated_mw, a.info.rated_mw);
  EXPECT_EQ(p.controller.fc.t_ffr, sc.fc.ffr_timing());
  EXPECT_EQ(p.setpoint_mw, a.p_setpoint_mw);
  // The HPPC runs no FC of its own.
  EXPECT_FALSE(MakeHppcNodeParams(sc, op).controller.centralized);
}

TEST(NodeParams, CentralizedAssetHoldsNoReserveAndTheHppcRunsTheHppReserves) {
  const Scenario sc = Centralized();
  const OperatingPoint op = InitialOperatingPoint(sc);
  const AssetNodeParams a = MakeAssetNodeParams(sc, op, kEs01);
  EXPECT_EQ(a.controller.fc.reserve_up, Reserve{});
  EXPECT_EQ(a.controller.fc.reserve_down, Reserve{});
  // Everything else of the asset's FC is the same as in the distributed architecture.
  const Scenario dist = Small();
  AssetFcSettings d = MakeAssetNodeParams(dist, InitialOperatingPoint(dist), kEs01).controller.fc;
  d.reserve_up = {};
  d.reserve_down = {};
  EXPECT_EQ(a.controller.fc, d);

  const HppcNodeParams h = MakeHppcNodeParams(sc, op);
  ASSERT_TRUE(h.controller.centralized);
  EXPECT_EQ(h.controller.centralized_fc.reserve_up, sc.hpp.reserve_up);
  EXPECT_EQ(h.controller.centralized_fc.reserve_down, sc.hpp.reserve_down);
  EXPECT_EQ(h.controller.centralized_fc.p_rated_mw, sc.hpp.rating_mw);
  EXPECT_EQ(h.controller.centralized_fc.t_ffr, a.controller.fc.t_ffr);
  EXPECT_EQ(h.controller.centralized_fc.fcr_deadband_hz, a.controller.fc.fcr_deadband_hz);
}

TEST(NodeParams, PlantCompensatesAndPassesReservesOnlyInTheDistributedArchitecture) {
  for (const PlantId plant : {PlantId::kWpp, PlantId::kEss}) {
    const Scenario dist = Small();
    const PlantNodeParams d = MakePlantNodeParams(dist, InitialOperatingPoint(dist), plant);
    EXPECT_TRUE(d.assets_run_fc);
    EXPECT_EQ(d.controller.strategy, dist.plant(plant).strategy);
    EXPECT_NE(d.controller.strategy, CompensationStrategy::kNone);  // FROB by default

    const Scenario cent = Centralized();
    const PlantNodeParams c = MakePlantNodeParams(cent, InitialOperatingPoint(cent), plant);
    EXPECT_FALSE(c.assets_run_fc);
    EXPECT_EQ(c.controller.strategy, CompensationStrategy::kNone);
    // The rest of the controller is the architecture's business no more.
    EXPECT_EQ(c.controller.kp, d.controller.kp);
    EXPECT_EQ(c.controller.ki, d.controller.ki);
  }
}

TEST(NodeParams, HppcEstimateUsesTheAssetModelDistributedAndThePlantClosedLoopCentralized) {
  const Scenario dist = Small();
  const HppcNodeParams d = MakeHppcNodeParams(dist, InitialOperatingPoint(dist));
  const Scenario cent = Centralized();
  const HppcNodeParams c = MakeHppcNodeParams(cent, InitialOperatingPoint(cent));
  ASSERT_EQ(d.estimator_model.size(), kPlantCount);
  ASSERT_EQ(c.estimator_model.size(), kPlantCount);
  for (std::size_t i = 0; i < kPlantCount; ++i) {
    const TransferFunction reduced = ReducedAssetModel(AssetKindOf(static_cast<PlantId>(i)));
    EXPECT_EQ(d.estimator_model[i].num().coeffs(), reduced.num().coeffs()) << i;
    EXPECT_EQ(d.estimator_model[i].den().coeffs(), reduced.den().coeffs()) << i;
    EXPECT_EQ(c.estimator_model[i].num().coeffs(), c.controller.plant_models[i].num().coeffs()) << i;
    EXPECT_EQ(c.estimator_model[i].den().coeffs(), c.controller.plant_models[i].den().coeffs()) << i;
    EXPECT_NE(c.estimator_model[i].den().coeffs(), reduced.den().coeffs()) << i;
  }
}

TEST(NodeParams, GridKeepsOnlyTheOperatorEventsInScenarioOrder) {
  const Scenario sc = Small({"events=[{at_s: 5, kind: agc_on}, {at_s: 1, kind: load_step, pu: 0.05},"
                             " {at_s: 6, kind: frr_set, p_mw: 0.4}, {at_s: 7, kind: agc_off}]"});
  const GridNodeParams g = MakeGridNodeParams(sc, InitialOperatingPoint(sc));
  ASSERT_EQ(g.operator_events.size(), 3u);
  EXPECT_EQ(g.operator_events[0].kind, EventKind::kAgcOn);
  EXPECT_EQ(g.operator_events[1].kind, EventKind::kFrrSet);
  EXPECT_EQ(g.operator_events[1].value, 0.4);
  EXPECT_EQ(g.operator_events[2].kind, EventKind::kAgcOff);
  ASSERT_EQ(g.meters.size(), 4u);  // HPP, then the three plants
  EXPECT_EQ(g.meters[0].id, kHppId);
  EXPECT_EQ(g.meters[0].params.rating_mw, sc.hpp.rating_mw);
}

TEST(NodeParams, UnknownAssetAndWrongKindAreConfigErrors) {
  const Scenario sc = Small();
  const OperatingPoint op = InitialOperatingPoint(sc);
  EXPECT_THAT(ConfigErrorOf([&] { MakeAssetNodeParams(sc, op, 3999); }), HasSubstr("asset 3999: no such asset"));
  EXPECT_THAT(ConfigErrorOf([&] { MakeAssetNodeParams(sc, op, kEs01, "wt"); }),
              HasSubstr("--kind wt does not match asset 3001 (a es"));
  EXPECT_EQ(ConfigErrorOf([&] { MakeAssetNodeParams(sc, op, kEs01, "es"); }), "");
}

TEST(NodeParams, BadValuesAreConfigErrorsNamingTheNodeAndTheField) {
  {
    Scenario sc = Small();
    sc.fc.ffr_deadband_hz = -0.1;
    EXPECT_THAT(ConfigErrorOf([&] { MakeAssetNodeParams(sc, InitialOperatingPoint(sc), kEs01); }),
                HasSubstr("asset es01 (3001): AssetFc: ffr_deadband_hz must be >= 0, got -0.1"));
  }
  {
    Scenario sc = Small();
    sc.timing.physics_substep = SimTime::FromMicroseconds(700);  // 20 ms is no multiple of it
    EXPECT_THAT(ConfigErrorOf([&] { MakeAssetNodeParams(sc, InitialOperatingPoint(sc), kEs01); }),
                HasSubstr("time.physics_substep_s: must divide time.asset_period_s"));
  }
  {
    Scenario sc = Small();
    sc.plant(PlantId::kEss).pi.kp = -1.0;
    sc.plant(PlantId::kEss).pi.ki = 1.0;
    EXPECT_THAT(ConfigErrorOf([&] { MakePlantNodeParams(sc, InitialOperatingPoint(sc), PlantId::kEss); }),
                HasSubstr("plants.ESS: PlantControllerParams: kp must be >= 0, got -1"));
  }
  {
    // A crossover far beyond what a PI with 150° phase margin reaches on the plant's lags.
    Scenario sc = Small();
    sc.plant(PlantId::kEss).pi.crossover_hz = 50.0;
    EXPECT_THAT(ConfigErrorOf([&] { MakePlantNodeParams(sc, InitialOperatingPoint(sc), PlantId::kEss); }),
                HasSubstr("plants.ESS.pi: "));
  }
  {
    Scenario sc = Small();
    sc.hpp.pi.crossover_hz = 50.0;
    EXPECT_THAT(ConfigErrorOf([&] { MakeHppcNodeParams(sc, InitialOperatingPoint(sc)); }),
                HasSubstr("hpp.pi: no feasible PI gains for the targets: "));
  }
  {
    Scenario sc = Small();
    sc.hpp.frr_full_activation_s = 0.0;
    EXPECT_THAT(ConfigErrorOf([&] { MakeHppcNodeParams(sc, InitialOperatingPoint(sc)); }),
                HasSubstr("hpp: HppControllerParams: frr_full_activation_s must be > 0, got 0"));
  }
}

}  // namespace
}  // namespace hpp
