#include "core/plant_control/reserve_dispatch.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

// The paper's benchmark 2 layout: WPP 60 MW available, SPP 24 MW, ESS +-20 MW.
PlantCapabilities Benchmark2Capability() {
  return {PowerCapability{60.0, 0.0}, PowerCapability{24.0, 0.0}, PowerCapability{20.0, 20.0}};
}

ReserveDispatchParams EssFfrFcrWppFcrFrr() {
  ReserveDispatchParams p;
  p.up_priority[0] = {{PlantId::kEss}};
  p.up_priority[1] = {{PlantId::kEss, 2.0}, {PlantId::kWpp}};
  p.up_priority[2] = {{PlantId::kWpp}};
  p.down_priority = p.up_priority;
  return p;
}

double SumRefs(const HppDispatch& d) {
  return d[PlantId::kWpp].p_ref_mw + d[PlantId::kSpp].p_ref_mw + d[PlantId::kEss].p_ref_mw;
}

TEST(ReserveDispatchTest, Benchmark2SplitFollowsPriorityAndCaps) {
  const ReserveDispatcher dut(EssFfrFcrWppFcrFrr());
  const HppDispatch d = dut.Dispatch(84.0, {4, 4, 2}, {4, 4, 2}, Benchmark2Capability(), 0.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kEss].up.ffr_mw, 4.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kEss].up.fcr_mw, 2.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kWpp].up.fcr_mw, 2.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kWpp].up.frr_mw, 2.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kSpp].up.total_mw(), 0.0);
  // WPP derated by its reserve, SPP at MPP, ESS balances.
  EXPECT_DOUBLE_EQ(d[PlantId::kWpp].p_ref_mw, 56.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kSpp].p_ref_mw, 24.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kEss].p_ref_mw, 4.0);
  EXPECT_DOUBLE_EQ(d.shortfall_mw, 0.0);
  EXPECT_DOUBLE_EQ(d.unallocated_up.total_mw(), 0.0);
}

TEST(ReserveDispatchTest, SetpointsSumToReferenceAndReservesToRequest) {
  const ReserveDispatcher dut(ReserveDispatchParams{});  // SPEC default priorities
  for (double ref : {30.0, 60.0, 84.0, 95.0}) {
    const HppDispatch d = dut.Dispatch(ref, {3, 5, 2}, {1, 5, 0}, Benchmark2Capability(), 0.0);
    // Conservation: what the plants are told plus what cannot be reached is the reference.
    // Reachable here: WPP 58 + SPP 24 + ESS (20 - 8 reserved) = 94 MW.
    EXPECT_NEAR(SumRefs(d) + d.shortfall_mw, ref, 1e-9) << "ref " << ref;
    EXPECT_NEAR(d.shortfall_mw, std::max(0.0, ref - 94.0), 1e-9) << "ref " << ref;
    Reserve up_total, down_total;
    for (const auto& pd : d.plant) {
      for (std::size_t p = 0; p < kProductCount; ++p) {
        up_total[static_cast<Product>(p)] += pd.up[static_cast<Product>(p)];
        down_total[static_cast<Product>(p)] += pd.down[static_cast<Product>(p)];
      }
    }
    EXPECT_NEAR(up_total.total_mw() + d.unallocated_up.total_mw(), 10.0, 1e-9);
    EXPECT_NEAR(down_total.total_mw() + d.unallocated_down.total_mw(), 6.0, 1e-9);
  }
}

TEST(ReserveDispatchTest, DefaultPutsFfrOnEssAndFrrOnWpp) {
  const ReserveDispatcher dut(ReserveDispatchParams{});
  const HppDispatch d = dut.Dispatch(84.0, {4, 4, 2}, {}, Benchmark2Capability(), 0.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kEss].up.ffr_mw, 4.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kEss].up.fcr_mw, 4.0);  // ESS headroom first
  EXPECT_DOUBLE_EQ(d[PlantId::kWpp].up.frr_mw, 2.0);
}

TEST(ReserveDispatchTest, EssHeadroomAccountsForItsOwnSetpoint) {
  // Reference needs 14 MW from the ESS: only 6 MW of its 20 MW remain for reserve.
  const ReserveDispatcher dut(ReserveDispatchParams{});
  auto cap = Benchmark2Capability();
  const HppDispatch d = dut.Dispatch(98.0, {10, 0, 0}, {}, cap, 0.0);
  EXPECT_NEAR(d[PlantId::kEss].up.ffr_mw + d[PlantId::kEss].p_ref_mw, 20.0, 1e-9);
  EXPECT_GT(d.unallocated_up.ffr_mw + d.shortfall_mw, 0.0);
  EXPECT_LE(d[PlantId::kEss].p_ref_mw + d[PlantId::kEss].up.total_mw(), 20.0 + 1e-9);
}

TEST(ReserveDispatchTest, ExcessRenewablesAreCurtailedProportionally) {
  const ReserveDispatcher dut(EssFfrFcrWppFcrFrr());
  const HppDispatch d = dut.Dispatch(50.0, {4, 4, 2}, {}, Benchmark2Capability(), 0.0);
  // 56 + 24 = 80 MW renewable, ESS charges 20 MW -> 60; 10 MW more curtailed 56:24.
  EXPECT_DOUBLE_EQ(d[PlantId::kEss].p_ref_mw, -20.0);
  EXPECT_NEAR(d.extra_curtailment_mw, 10.0, 1e-9);
  EXPECT_NEAR(d[PlantId::kWpp].p_ref_mw, 56.0 - 7.0, 1e-9);
  EXPECT_NEAR(d[PlantId::kSpp].p_ref_mw, 24.0 - 3.0, 1e-9);
  EXPECT_NEAR(SumRefs(d), 50.0, 1e-9);
}

TEST(ReserveDispatchTest, UnreachableReferenceReportsShortfall) {
  const ReserveDispatcher dut(EssFfrFcrWppFcrFrr());
  const HppDispatch d = dut.Dispatch(120.0, {4, 4, 2}, {}, Benchmark2Capability(), 0.0);
  // Renewables 56 + 24, ESS at 20 - 6 = 14: 94 MW reachable.
  EXPECT_NEAR(d.shortfall_mw, 26.0, 1e-9);
  EXPECT_NEAR(d[PlantId::kEss].p_ref_mw, 14.0, 1e-9);
}

TEST(ReserveDispatchTest, ActivatedFrrMovesFromReserveToSetpoint) {
  const ReserveDispatcher dut(EssFfrFcrWppFcrFrr());
  const HppDispatch d = dut.Dispatch(84.0 + 1.5, {4, 4, 2}, {}, Benchmark2Capability(), 1.5);
  EXPECT_NEAR(d[PlantId::kWpp].p_ref_mw, 57.5, 1e-9);
  EXPECT_NEAR(d[PlantId::kWpp].up.frr_mw, 0.5, 1e-9);
  EXPECT_NEAR(d[PlantId::kEss].p_ref_mw, 4.0, 1e-9);  // unchanged: FRR comes from the WPP
  EXPECT_NEAR(SumRefs(d), 85.5, 1e-9);
}

TEST(ReserveDispatchTest, MissingPlantGetsNothing) {
  const ReserveDispatcher dut(ReserveDispatchParams{});
  auto cap = Benchmark2Capability();
  cap[static_cast<std::size_t>(PlantId::kSpp)].reset();
  const HppDispatch d = dut.Dispatch(70.0, {2, 2, 2}, {}, cap, 0.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kSpp].p_ref_mw, 0.0);
  EXPECT_DOUBLE_EQ(d[PlantId::kSpp].up.total_mw(), 0.0);
  EXPECT_NEAR(SumRefs(d), 70.0, 1e-9);
}

TEST(ReserveDispatchTest, BadInputsAreRefusedWithNames) {
  ReserveDispatchParams twice;
  twice.up_priority[0] = {{PlantId::kEss}, {PlantId::kEss}};
  try {
    ReserveDispatcher bad(twice);
    FAIL() << "duplicate plant accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ESS appears twice"));
  }
  const ReserveDispatcher dut(ReserveDispatchParams{});
  try {
    dut.Dispatch(80.0, {-1, 0, 0}, {}, Benchmark2Capability(), 0.0);
    FAIL() << "negative request accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("request_up"));
  }
}

}  // namespace
}  // namespace hpp
