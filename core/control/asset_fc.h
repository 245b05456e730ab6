#pragma once
// Asset-level frequency controller G_d of the paper (Fig. 8): P_d = P_FFR + P_FCR.
//
//   P_FCR = FcrDroop(f)      static droop with deadband DB_FCR, slope P_rated/(f_n·R_FCR),
//                            clamped to [−P−_FCR, +P+_FCR]         (see fcr_droop.h)
//   P_FFR = FfrTrapezoid(f)  one-shot trapezoid T_FFR = (rise, duration, fall), height
//                            +P+_FFR / −P−_FFR, activated outside f_n ∓ DB_FFR (ffr_trapezoid.h)
//   P_d   = P_FFR + P_FCR    (0 while `malfunction` is set)
//
// Only the local frequency measurement enters: no communication is involved. Time is the
// FFR block's (dt per Step, double seconds).
//
// Settings mirror the paper's eqs. (4)–(6): per-asset up/down reserve vectors
// P±_i = (FFR, FCR, FRR), T_FFR, DB_FFR, DB_FCR and R_FCR, plus a `malfunction` flag for the
// paper's "unknown FC malfunction" case. FRR reserves are carried for completeness but not
// used here (FRR lives at the HPPC). When fcr_droop_pu is unset, R_FCR is derived so that
// the up FCR reserve is fully active at fcr_full_activation_hz (default 49.5 Hz, SPEC §6);
// with no up FCR reserve the down reserve at the mirrored frequency 2·f_n − f_full is used.
//
// Run-time settings changes: AssetFc is immutable; to apply new settings construct a new
// AssetFc and keep stepping the same AssetFcState. A running FFR shot keeps its phase,
// elapsed time and height (the new timing applies from then on); nothing is reset.
// Malfunction: the FFR state machine keeps running (a shot fired during a malfunction is
// consumed) but every output part is reported as 0.
//
// Input: local frequency f_hz [Hz], dt_s [s]. Output: AssetFcOutput [MW].

#include <optional>

#include "core/control/fcr_droop.h"
#include "core/control/ffr_trapezoid.h"
#include "core/control/reserve.h"

namespace hpp {

// T_FFR of eqs. (4)–(6), seconds, all ≥ 0.
struct FfrTiming {
  double rise_s = 1.0;
  double duration_s = 5.0;
  double fall_s = 5.0;
  friend bool operator==(const FfrTiming&, const FfrTiming&) = default;
};

struct AssetFcSettings {
  // Asset constants (not sent by the plant controller).
  double f_nominal_hz = 50.0;   // f_n > 0
  double p_rated_mw = 1.0;      // P_rated > 0, base of the FCR droop
  double ffr_rearm_s = 900.0;   // FFR re-arm time from activation (Nordic 15 min)
  double fcr_full_activation_hz = 49.5;  // used only when fcr_droop_pu is unset
  // Settings of eqs. (4)–(6).
  Reserve reserve_up;    // P+_i (reserve.h; all ≥ 0)
  Reserve reserve_down;  // P−_i
  FfrTiming t_ffr;               // T_FFR
  double ffr_deadband_hz = 0.3;  // DB_FFR
  double fcr_deadband_hz = 0.1;  // DB_FCR
  std::optional<double> fcr_droop_pu;  // R_FCR; unset = full activation at 49.5 Hz
  bool malfunction = false;      // true: P_d = 0 (unknown FC malfunction)
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
  // Member-wise: a new field takes part in every "settings changed" check without more code.
  friend bool operator==(const AssetFcSettings&, const AssetFcSettings&) = default;
};

struct AssetFcState {
  FfrTrapezoidState ffr;
};

struct AssetFcOutput {
  double p_d_mw = 0.0;    // P_FFR + P_FCR
  double p_ffr_mw = 0.0;
  double p_fcr_mw = 0.0;
  FfrPhase ffr_phase = FfrPhase::kIdle;
};

class AssetFc {
 public:
  explicit AssetFc(const AssetFcSettings& settings);

  AssetFcOutput Step(AssetFcState& state, double f_hz, double dt_s) const;

  const AssetFcSettings& settings() const { return settings_; }
  // R_FCR in use (given or derived).
  double fcr_droop_pu() const { return fcr_.params().droop_pu; }
  const FcrDroop& fcr() const { return fcr_; }
  const FfrTrapezoid& ffr() const { return ffr_; }

 private:
  AssetFcSettings settings_;
  FcrDroop fcr_;
  FfrTrapezoid ffr_;
};

}  // namespace hpp
