#pragma once
// Internal to core/plant_control: the PI and FROB parameters of a plant controller and of the
// HPPC are built the same way from their params structs (same field names), so the mapping is
// written once here. Not part of any block's public API.

#include <stdexcept>
#include <string>
#include <vector>

#include "core/control/param_check.h"
#include "core/control/pi_controller.h"
#include "core/lti/frob.h"
#include "core/lti/pi_tuning.h"
#include "core/lti/transfer_function.h"

namespace hpp::controller_params {

// The params after their own Validate() (for a constructor's member initialiser list).
template <class P>
const P& Validated(const P& p) {
  p.Validate();
  return p;
}

// The checks both controllers share: a positive finite period, and explicit gains (unless
// auto_tune) finite and >= 0. `block` names the params struct in the messages.
template <class P>
void ValidatePeriodAndGains(const char* block, const P& p) {
  param_check::Positive(block, "period_s", p.period_s);
  param_check::Finite(block, "period_s", p.period_s);
  if (p.auto_tune) return;
  param_check::NonNegative(block, "kp", p.kp);
  param_check::Finite(block, "kp", p.kp);
  param_check::NonNegative(block, "ki", p.ki);
  param_check::Finite(block, "ki", p.ki);
}

// The tuner's gains when auto_tune (an infeasible tuning throws, naming `who`), else none.
template <class P, class Tune>
PiTuningResult TuneIfAsked(const P& p, const char* who, Tune tune) {
  if (!p.auto_tune) return {};
  PiTuningResult r = tune(p);
  if (!r.feasible) throw std::invalid_argument(std::string(who) + ": auto_tune found no feasible PI gains: " + r.message);
  return r;
}

// Explicit gains, or the tuner's when auto_tune.
template <class P>
PiControllerParams MakePi(const P& p, const PiTuningResult& tuned) {
  PiControllerParams pi;
  pi.kp = p.auto_tune ? tuned.kp : p.kp;
  pi.ki = p.auto_tune ? tuned.ki : p.ki;
  pi.anti_windup = p.anti_windup;
  return pi;
}

template <class P>
FrobParams MakeFrob(const P& p, std::vector<TransferFunction> nominal_models) {
  FrobParams f;
  f.order = p.frob_order;
  f.omega_c_rad_s = p.frob_omega_c_rad_s;
  f.period_s = p.period_s;
  f.method = p.frob_method;
  f.prewarp_rad_s = p.frob_prewarp_rad_s;
  f.nominal_models = std::move(nominal_models);
  return f;
}

}  // namespace hpp::controller_params
