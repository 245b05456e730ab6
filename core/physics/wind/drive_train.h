#pragma once
// Two-mass drive train of a direct-drive (gearless) wind turbine, per unit.
//
//   2·H_wtr·dω_wtr/dt = T_aero − T_shaft
//   2·H_gen·dω_gen/dt = T_shaft − T_gen
//   T_shaft          = K_drt·θ + C_drt·(ω_wtr − ω_gen)
//   dθ/dt            = ω_base·(ω_wtr − ω_gen)
//
// Per-unit convention: speeds in pu of ω_base = the rated mechanical rotor speed [rad/s]
// (direct drive: rotor and generator share the base); torques in pu of
// T_base = P_rated/ω_base, so power [pu] = torque [pu]·speed [pu]; θ is the mechanical
// shaft twist in rad, K_drt in pu torque per rad, C_drt in pu torque per pu speed.
// Stored energy (pu·s): E = H_wtr·ω_wtr² + H_gen·ω_gen² + K_drt·θ²/(2·ω_base).
//
// Free (T_aero = T_gen = 0) torsional mode, from θ'' + 2ζω_n·θ' + ω_n²·θ = 0:
//   ω_n = sqrt(K_drt·ω_base·(1/(2H_wtr) + 1/(2H_gen))),   2ζω_n = C_drt·(1/(2H_wtr) + 1/(2H_gen))
// With the defaults (5 s, 1 s, 500, 15, ω_base 2.03 rad/s): ω_n ≈ 24.7 rad/s (3.9 Hz), ζ ≈ 0.18.
//
// Discrete form: semi-implicit (symplectic) Euler in internal sub-steps h ≤ max_substep_s:
// speeds are advanced with the shaft torque at the old twist, then θ with the new speeds;
// this keeps the undamped oscillation bounded (no artificial growth). Speeds are clamped
// to >= 0 after each sub-step. Inputs T_aero, T_gen [pu] are held over the call.

namespace hpp {

struct DriveTrainParams {
  double h_wtr_s = 5.0;             // rotor inertia constant
  double h_gen_s = 1.0;             // generator inertia constant
  double k_drt_pu_per_rad = 500.0;  // shaft stiffness
  double c_drt_pu = 15.0;           // shaft damping
  double omega_base_rad_s = 2.03;   // mechanical base speed (rated rotor speed)
  double max_substep_s = 0.5e-3;    // internal integration step bound
  void Validate() const;
};

struct DriveTrainState {
  double omega_wtr_pu = 1.0;  // rotor speed
  double omega_gen_pu = 1.0;  // generator speed
  double theta_rad = 0.0;     // shaft twist
};

class DriveTrain {
 public:
  explicit DriveTrain(const DriveTrainParams& params);

  // Advances the state by dt_s with T_aero and T_gen held; returns the shaft torque [pu].
  double Step(DriveTrainState& state, double t_aero_pu, double t_gen_pu, double dt_s) const;

  // K_drt·θ + C_drt·(ω_wtr − ω_gen) [pu].
  double ShaftTorquePu(const DriveTrainState& state) const;
  // Equilibrium transmitting torque_pu at speed_pu: θ = T/K_drt, equal speeds.
  DriveTrainState SteadyState(double torque_pu, double speed_pu) const;
  // Stored energy in pu·s (see header).
  double EnergyPuS(const DriveTrainState& state) const;
  // Undamped torsional mode ω_n [rad/s] and its damping ratio ζ (closed forms above).
  double ModeFrequencyRadS() const;
  double ModeDampingRatio() const;

  const DriveTrainParams& params() const { return params_; }

 private:
  DriveTrainParams params_;
};

}  // namespace hpp
