#pragma once
// FFR: fast frequency response as an open-loop trapezoid (SPEC §6, paper Fig. 8).
//
// Shape, with t the time since activation and H the height fixed at activation
// (+P+_FFR for under-frequency, −P−_FFR for over-frequency):
//
//   s(t) = t/T_rise                         0 ≤ t < T_rise           (rising)
//          1                                T_rise ≤ t < T_rise+T_dur (holding)
//          1 − (t − T_rise − T_dur)/T_fall   … < T_rise+T_dur+T_fall   (falling)
//          0                                afterwards               (latched)
//   P_FFR(t) = H·s(t)          (T_rise = 0 or T_fall = 0 give vertical edges)
//
// Activation rule: while armed (phase kIdle), f < f_n − DB fires an under-frequency shot and
// f > f_n + DB an over-frequency one. The comparisons are strict, so a frequency inside the
// closed deadband never fires.
// One shot per event: from activation until re-arming every further crossing (either
// direction) is ignored; a shot always runs to its end.
// Re-arm rule: in phase kLatched the block returns to kIdle when BOTH (a) at least rearm_s
// has passed since the activation instant and (b) the frequency is back inside the deadband,
// f_n − DB ≤ f ≤ f_n + DB. (Nordic FFR: 15 min.)
//
// Time: each Step advances the time since activation by its dt_s (double seconds; over a
// 900 s latch at 10 ms steps the rounding is ~1e-11 s, far below a step). The activating
// Step has t = 0 (output H·s(0), i.e. 0 unless T_rise = 0); after n further Steps of dt,
// t = n·dt, so full height is reached on the Step where n·dt ≥ T_rise.
// The shot keeps the height and direction it fired with; the timing (rise/duration/fall,
// rearm) is read from the params passed to the block evaluating the state, so replacing the
// block with new params keeps a running shot running with the new timing.
//
// Input: measured frequency f_hz [Hz], dt_s [s]. Output: P_FFR [MW].

namespace hpp {

enum class FfrPhase { kIdle, kRising, kHolding, kFalling, kLatched };

const char* ToString(FfrPhase phase);

struct FfrTrapezoidParams {
  double f_nominal_hz = 50.0;  // f_n > 0
  double deadband_hz = 0.3;    // DB_FFR in [0, f_n)
  double height_up_mw = 0.0;   // P+_FFR ≥ 0 (under-frequency shot height)
  double height_down_mw = 0.0; // P−_FFR ≥ 0 (over-frequency shot depth)
  double rise_s = 1.0;         // ≥ 0
  double duration_s = 5.0;     // ≥ 0
  double fall_s = 5.0;         // ≥ 0
  double rearm_s = 900.0;      // ≥ 0, counted from the activation instant
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

struct FfrTrapezoidState {
  FfrPhase phase = FfrPhase::kIdle;
  double since_activation_s = 0.0;  // time since the last activation
  double height_mw = 0.0;           // signed height of the running/last shot
};

class FfrTrapezoid {
 public:
  explicit FfrTrapezoid(const FfrTrapezoidParams& params);

  // Advances the shape by dt_s, handles activation/re-arming for f_hz, returns P_FFR (MW).
  double Step(FfrTrapezoidState& state, double f_hz, double dt_s) const;

  const FfrTrapezoidParams& params() const { return params_; }

 private:
  // Shape factor s(t) and the matching phase for a time since activation.
  double Shape(double t_s, FfrPhase* phase) const;

  FfrTrapezoidParams params_;
};

}  // namespace hpp
