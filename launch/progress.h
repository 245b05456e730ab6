#pragma once
// One-line progress display of a run: simulated time against the run length, the real-time
// factor RTF = sim_t_s / wall_elapsed_s and the wall time spent.
//
//   TTY mode (enabled = true): the line is redrawn in place ("\r...") at most every
//   kRedrawPeriodS of wall time (~5 per second):
//     [##########....................] 152.3/600.0 s sim  RTF 7.4x  wall 20.5 s
//   Plain mode (enabled = false, for logs and pipes): one line each time the run passes a
//   further 10 % of total_sim_s (one line even if a single update jumps over several):
//     progress  30 %  180.0/600.0 s sim  RTF 7.4x  wall 24.3 s
// Finish() ends the display (final redraw + newline, or a closing plain line if 100 % was not
// printed). Time is passed in by the caller, so the class reads no clock and is testable.
// Use IsTerminal(fd) to choose the mode.

#include <ostream>
#include <string>

namespace hpp {

class ProgressBar {
 public:
  static constexpr double kRedrawPeriodS = 0.2;
  static constexpr int kBarWidth = 30;

  // Throws std::invalid_argument if total_sim_s is not > 0 (message names total_sim_s).
  ProgressBar(double total_sim_s, std::ostream& out, bool enabled);

  // sim_t_s: simulated time reached; wall_elapsed_s: wall time since the run started.
  void Update(double sim_t_s, double wall_elapsed_s);
  // Ends the display with the last updated values. Later calls do nothing.
  void Finish();

  // The text of one status line (no "\r", no newline), e.g. for the launcher's log.
  std::string Line(double sim_t_s, double wall_elapsed_s) const;
  static bool IsTerminal(int fd);

 private:
  void Draw(double sim_t_s, double wall_elapsed_s);
  void PrintPlain(int percent, double sim_t_s, double wall_elapsed_s);

  double total_sim_s_;
  std::ostream& out_;
  bool tty_;
  bool drawn_ = false;
  bool finished_ = false;
  double last_draw_wall_s_ = 0.0;
  std::size_t last_width_ = 0;
  int last_decile_ = 0;  // highest 10 % step printed in plain mode
  double sim_t_s_ = 0.0;
  double wall_s_ = 0.0;
};

}  // namespace hpp
