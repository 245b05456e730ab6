#include "launch/progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hpp {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) out.push_back(line);
  return out;
}

TEST(ProgressBar, PlainModePrintsOneLinePerTenPercent) {
  std::stringstream out;
  ProgressBar dut(600.0, out, false);
  // 0.01 s sim steps at RTF 10: 60000 updates, 10 lines.
  for (int k = 1; k <= 60000; ++k) {
    const double t = k * 0.01;
    dut.Update(t, t / 10.0);
  }
  dut.Finish();
  const auto lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 10u) << out.str();
  for (int i = 0; i < 10; ++i) {
    const int percent = 10 * (i + 1);
    char expected[96];
    const double sim = 60.0 * (i + 1);
    std::snprintf(expected, sizeof expected, "progress %3d %%  %.1f/600.0 s sim  RTF 10.0x  wall %.1f s",
                  percent, sim, sim / 10.0);
    EXPECT_EQ(lines[static_cast<std::size_t>(i)], expected);
  }
  EXPECT_EQ(out.str().find('\r'), std::string::npos);
}

TEST(ProgressBar, PlainModeJumpPrintsOneLineAndFinishReportsPartialRun) {
  std::stringstream out;
  ProgressBar dut(100.0, out, false);
  dut.Update(5.0, 1.0);    // below 10 %: nothing
  EXPECT_TRUE(out.str().empty());
  dut.Update(35.0, 2.0);   // passes 10, 20, 30 at once: one line for 30 %
  dut.Update(36.0, 2.1);   // same decile: nothing
  dut.Finish();            // stopped early at 36 %
  dut.Finish();            // idempotent
  const auto lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 2u) << out.str();
  EXPECT_EQ(lines[0], "progress  30 %  35.0/100.0 s sim  RTF 17.5x  wall 2.0 s");
  EXPECT_EQ(lines[1], "progress  36 %  36.0/100.0 s sim  RTF 17.1x  wall 2.1 s");
}

TEST(ProgressBar, TtyModeRedrawsAtMostFivePerSecond) {
  std::stringstream out;
  ProgressBar dut(600.0, out, true);
  // 10 s of wall time with an update every 1 ms: at most 10 / 0.2 + 1 = 51 draws.
  for (int k = 0; k <= 10000; ++k) {
    const double wall = k * 0.001;
    dut.Update(wall * 7.4, wall);
  }
  const std::string text = out.str();
  const auto draws = static_cast<long>(std::count(text.begin(), text.end(), '\r'));
  EXPECT_GE(draws, 45);
  EXPECT_LE(draws, 51);
  EXPECT_EQ(text.find('\n'), std::string::npos);  // one line, redrawn in place
  dut.Finish();
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(ProgressBar, LineShowsBarSimTimeRtfAndWall) {
  std::stringstream out;
  const ProgressBar dut(600.0, out, true);
  // 152.3 / 600 = 25.4 % of 30 cells = 7 filled cells.
  EXPECT_EQ(dut.Line(152.3, 20.5),
            "[#######.......................] 152.3/600.0 s sim  RTF 7.4x  wall 20.5 s");
  EXPECT_EQ(dut.Line(600.0, 60.0),
            "[##############################] 600.0/600.0 s sim  RTF 10.0x  wall 60.0 s");
  EXPECT_EQ(dut.Line(0.0, 0.0),
            "[..............................] 0.0/600.0 s sim  RTF -  wall 0.0 s");
}

TEST(ProgressBar, ShorterLineWipesTheLongerOne) {
  std::stringstream out;
  ProgressBar dut(600.0, out, true);
  dut.Update(500.0, 1.0);  // "500.0/600.0 s sim  RTF 500.0x": long
  dut.Update(5.0, 1.5);    // "5.0/600.0 s sim  RTF 3.3x": 4 characters shorter
  const std::string long_line = dut.Line(500.0, 1.0);
  const std::string short_line = dut.Line(5.0, 1.5);
  ASSERT_EQ(long_line.size(), short_line.size() + 4);
  EXPECT_EQ(out.str(), "\r" + long_line + "\r" + short_line + "    ");
}

TEST(ProgressBar, BadTotalThrowsNamingIt) {
  std::stringstream out;
  EXPECT_THAT([&] { ProgressBar(0.0, out, false); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("total_sim_s")));
  EXPECT_THAT([&] { ProgressBar(-5.0, out, false); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("-5")));
}

}  // namespace
}  // namespace hpp
