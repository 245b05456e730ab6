#include "core/control/saturation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace hpp {
namespace {

using ::testing::HasSubstr;

TEST(SaturationTest, ClampsBothSidesAndPassesInside) {
  const Saturation dut(SaturationParams{-2.0, 3.0});
  EXPECT_EQ(dut.Apply(-5.0), -2.0);
  EXPECT_EQ(dut.Apply(10.0), 3.0);
  EXPECT_EQ(dut.Apply(1.25), 1.25);
  EXPECT_EQ(dut.Apply(3.0), 3.0);
  EXPECT_TRUE(dut.IsSaturated(3.0001));
  EXPECT_TRUE(dut.IsSaturated(-2.0001));
  EXPECT_FALSE(dut.IsSaturated(3.0));
}

TEST(SaturationTest, DefaultIsUnlimitedAndEqualLimitsPinTheOutput) {
  const Saturation open(SaturationParams{});
  EXPECT_EQ(open.Apply(1e300), 1e300);
  const Saturation pinned(SaturationParams{0.5, 0.5});
  EXPECT_EQ(pinned.Apply(-7.0), 0.5);
  EXPECT_EQ(pinned.Apply(7.0), 0.5);
}

TEST(SaturationTest, MinAboveMaxThrowsNamingBoth) {
  try {
    Saturation dut(SaturationParams{4.0, 1.0});
    FAIL() << "expected throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("min"));
    EXPECT_THAT(e.what(), HasSubstr("max"));
    EXPECT_THAT(e.what(), HasSubstr("4"));
    EXPECT_THAT(e.what(), HasSubstr("1"));
  }
  EXPECT_THROW(Saturation(SaturationParams{std::nan(""), 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace hpp
