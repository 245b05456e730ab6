#include "core/lti/discrete_system.h"

#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/lti/alloc_counter.h"

namespace hpp::testing_alloc {
std::atomic<long> g_new_calls{0};
}

// Counting replacements of the global allocation functions (whole test executable).
void* operator new(std::size_t n) {
  hpp::testing_alloc::g_new_calls.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace hpp {
namespace {

using ::testing::HasSubstr;

// (s + 3) / (s^3 + 2 s^2 + 3 s + 1): stable third order, DC gain 3.
const TransferFunction kPlant(Polynomial({3.0, 1.0}), Polynomial({1.0, 3.0, 2.0, 1.0}));

TEST(DiscreteSystemTest, StepMatchesMatrixRecursion) {
  const DiscreteStateSpace sys = Discretize(kPlant, 0.05, DiscretizationMethod::kTustin);
  const DiscreteSystem dut(sys);
  ASSERT_EQ(dut.order(), 3);
  DiscreteSystemState state;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  for (int k = 0; k < 100; ++k) {
    const double u = std::sin(0.3 * k) + 0.5;
    const double expected = (sys.cd * x)(0, 0) + sys.dd(0, 0) * u;
    x = sys.ad * x + sys.bd * u;
    EXPECT_NEAR(dut.Step(state, u), expected, 1e-12) << k;
  }
}

TEST(DiscreteSystemTest, StepDoesNotAllocate) {
  const DiscreteSystem dut(Discretize(kPlant * kPlant, 0.01, DiscretizationMethod::kZoh));
  DiscreteSystemState state;
  double sink = 0.0;
  const long before = testing_alloc::g_new_calls.load();
  for (int k = 0; k < 1000; ++k) sink += dut.Step(state, 1.0);
  dut.ResetToSteadyState(state, 2.0);
  sink += dut.Output(state, 2.0);
  const long after = testing_alloc::g_new_calls.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  // The counter is live: a vector allocation is seen.
  auto* v = new std::vector<double>(10);
  EXPECT_GT(testing_alloc::g_new_calls.load(), after);
  delete v;
}

TEST(DiscreteSystemTest, SteadyStateResetGivesConstantOutput) {
  for (auto m : {DiscretizationMethod::kZoh, DiscretizationMethod::kTustin}) {
    const DiscreteSystem dut(Discretize(kPlant, 0.1, m));
    EXPECT_NEAR(dut.DcGain(), kPlant.DcGain(), 1e-12);
    DiscreteSystemState state;
    const double u = 2.5;
    dut.ResetToSteadyState(state, u);
    for (int k = 0; k < 200; ++k) EXPECT_NEAR(dut.Step(state, u), 3.0 * u, 1e-12) << k;
    dut.Reset(state);
    EXPECT_EQ(dut.Output(state, 0.0), 0.0);
  }
}

TEST(DiscreteSystemTest, OrderAboveMaximumThrows) {
  TransferFunction big = TransferFunction::FirstOrderLag(1.0);
  for (int i = 0; i < DiscreteSystem::kMaxOrder; ++i) big = big * TransferFunction::FirstOrderLag(0.5);
  ASSERT_EQ(big.order(), DiscreteSystem::kMaxOrder + 1);
  EXPECT_THAT([&] { DiscreteSystem dut(Discretize(big, 0.1, DiscretizationMethod::kZoh)); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("order must be <= 12, got 13")));
}

TEST(DiscreteSystemTest, IntegratorHasNoSteadyState) {
  const TransferFunction integrator(Polynomial({1.0}), Polynomial({0.0, 1.0}));
  const DiscreteSystem dut(Discretize(integrator, 0.1, DiscretizationMethod::kZoh));
  EXPECT_FALSE(dut.has_steady_state());
  DiscreteSystemState state;
  EXPECT_THROW(dut.ResetToSteadyState(state, 1.0), std::domain_error);
  EXPECT_THROW((void)dut.DcGain(), std::domain_error);
  // ZOH integrator: y[k] = 0.1 k for a unit step.
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(dut.Step(state, 1.0), 0.1 * k, 1e-12);
}

}  // namespace
}  // namespace hpp
