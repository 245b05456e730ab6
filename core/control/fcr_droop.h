#pragma once
// FCR: frequency containment response, a droop with deadband (SPEC §6).
//
//   Δf = f − f_n
//   P_FCR = 0                                                           if |Δf| ≤ DB
//   P_FCR = clamp(−(|Δf| − DB)·sign(Δf) / (f_n·R) · P_rated, −P−, +P+)   otherwise
//
// R is the droop in per unit (frequency pu per power pu), so a deviation of R·f_n beyond
// the deadband asks for the full rated power. Under-frequency (Δf < 0) gives a positive
// (up) response limited by the up reserve P+, over-frequency a negative one limited by
// the down reserve P−. Memoryless (static map), no discretisation.
//
// Input: measured frequency f_hz [Hz]. Output: P_FCR [MW].

namespace hpp {

struct FcrDroopParams {
  double f_nominal_hz = 50.0;    // f_n > 0
  double deadband_hz = 0.1;      // DB_FCR in [0, f_n)
  double droop_pu = 0.05;        // R_FCR > 0
  double p_rated_mw = 1.0;       // P_rated > 0
  double reserve_up_mw = 0.0;    // P+_FCR ≥ 0
  double reserve_down_mw = 0.0;  // P−_FCR ≥ 0
  // Throws std::invalid_argument naming the bad parameter and its value.
  void Validate() const;
};

class FcrDroop {
 public:
  explicit FcrDroop(const FcrDroopParams& params);

  // FCR power for the measured frequency, MW.
  double Compute(double f_hz) const;

  // Droop R (pu) that makes the response reach reserve_mw exactly at f_full_hz, solving
  //   (f_n − DB − f_full)/(f_n·R)·P_rated = reserve  →  R = (f_n − DB − f_full)·P_rated/(f_n·reserve).
  // f_full_hz may lie on either side (|f_n − f_full| − DB is used, so 50.5 Hz gives the same
  // droop as 49.5 Hz). Throws std::invalid_argument if f_full_hz is not outside the deadband
  // or reserve_mw ≤ 0.
  static double DroopForFullActivation(double f_nominal_hz, double deadband_hz,
                                       double p_rated_mw, double reserve_mw,
                                       double f_full_hz = 49.5);

  const FcrDroopParams& params() const { return params_; }

 private:
  FcrDroopParams params_;
};

}  // namespace hpp
