#include "launch/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>

namespace hpp {
namespace {

// "sim/total s sim  RTF x  wall w s"
std::string Figures(double sim_t_s, double total_sim_s, double wall_s) {
  if (wall_s > 0.0) {
    return fmt::format("{:.1f}/{:.1f} s sim  RTF {:.1f}x  wall {:.1f} s", sim_t_s, total_sim_s, sim_t_s / wall_s, wall_s);
  }
  return fmt::format("{:.1f}/{:.1f} s sim  RTF -  wall {:.1f} s", sim_t_s, total_sim_s, wall_s);
}

}  // namespace

ProgressBar::ProgressBar(double total_sim_s, std::ostream& out, bool enabled)
    : total_sim_s_(total_sim_s), out_(out), tty_(enabled) {
  if (!(total_sim_s > 0.0) || !std::isfinite(total_sim_s)) {
    throw std::invalid_argument("ProgressBar: total_sim_s must be > 0, got " + std::to_string(total_sim_s));
  }
}

bool ProgressBar::IsTerminal(int fd) { return ::isatty(fd) == 1; }

std::string ProgressBar::Line(double sim_t_s, double wall_elapsed_s) const {
  const double fraction = std::clamp(sim_t_s / total_sim_s_, 0.0, 1.0);
  const int filled = static_cast<int>(std::floor(fraction * kBarWidth + 1e-9));
  std::string bar = "[";
  bar.append(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kBarWidth - filled), '.');
  bar += "] ";
  return bar + Figures(sim_t_s, total_sim_s_, wall_elapsed_s);
}

void ProgressBar::Draw(double sim_t_s, double wall_elapsed_s) {
  std::string line = Line(sim_t_s, wall_elapsed_s);
  const std::size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');  // wipe a longer old line
  out_ << '\r' << line << std::flush;
  last_width_ = width;
  drawn_ = true;
  last_draw_wall_s_ = wall_elapsed_s;
}

void ProgressBar::PrintPlain(int percent, double sim_t_s, double wall_elapsed_s) {
  out_ << fmt::format("progress {:3d} %  ", percent) << Figures(sim_t_s, total_sim_s_, wall_elapsed_s) << '\n' << std::flush;
}

void ProgressBar::Update(double sim_t_s, double wall_elapsed_s) {
  if (finished_) return;
  sim_t_s_ = sim_t_s;
  wall_s_ = wall_elapsed_s;
  if (tty_) {
    if (!drawn_ || wall_elapsed_s - last_draw_wall_s_ >= kRedrawPeriodS) Draw(sim_t_s, wall_elapsed_s);
    return;
  }
  // Small tolerance so that 60.0 of 600.0 counts as 10 % despite rounding.
  const double fraction = std::clamp(sim_t_s / total_sim_s_, 0.0, 1.0);
  const int decile = static_cast<int>(std::floor(fraction * 10.0 + 1e-9));
  if (decile > last_decile_) {
    last_decile_ = decile;
    PrintPlain(decile * 10, sim_t_s, wall_elapsed_s);
  }
}

void ProgressBar::Finish() {
  if (finished_) return;
  finished_ = true;
  if (tty_) {
    Draw(sim_t_s_, wall_s_);
    out_ << '\n' << std::flush;
    return;
  }
  if (last_decile_ < 10) {
    const double fraction = std::clamp(sim_t_s_ / total_sim_s_, 0.0, 1.0);
    PrintPlain(static_cast<int>(std::floor(fraction * 100.0 + 1e-9)), sim_t_s_, wall_s_);
  }
}

}  // namespace hpp
