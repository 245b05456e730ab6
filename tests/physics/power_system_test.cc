#include "core/physics/power_system.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hpp {
namespace {

using ::testing::HasSubstr;

constexpr SimTime kStep = SimTime::FromMilliseconds(10);

PowerSystemParams WithLoadStepAtZero(double dp_pu) {
  PowerSystemParams p;
  p.events.push_back(PowerSystemEvent::LoadStep(kZeroTime, dp_pu));
  return p;
}

struct Nadir {
  double df_hz = 0.0;
  double t_s = 0.0;
};

Nadir RunAndFindNadir(const PowerSystem& dut, PowerSystemState& state, double t_end_s) {
  Nadir n;
  while (state.t.seconds() < t_end_s - 1e-9) {
    const PowerSystemOutput out = dut.Step(state, PowerSystemInput{}, kStep);
    if (out.df_hz < n.df_hz) {
      n.df_hz = out.df_hz;
      n.t_s = state.t.seconds();
    }
  }
  return n;
}

// The SPEC's reference event: +0.05 pu load, no HPP. Nadir ≈ −0.49 Hz about 2.8 s after the
// step (SPEC §5: "near 49.5 Hz"). Tolerance 0.03 Hz and 0.5 s: the SPEC figure is approximate.
TEST(PowerSystemTest, LoadStepNadirNearSpecValue) {
  const PowerSystem dut(WithLoadStepAtZero(0.05));
  PowerSystemState state = dut.InitialState();
  const Nadir n = RunAndFindNadir(dut, state, 20.0);
  std::printf("measured nadir %.6f Hz at t = %.3f s\n", n.df_hz, n.t_s);
  EXPECT_NEAR(n.df_hz, -0.49, 0.03);
  EXPECT_NEAR(n.t_s, 2.8, 0.5);
}

}  // namespace
}  // namespace hpp
