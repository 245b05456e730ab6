#include "bus/sample_validation.h"

#include <cmath>

namespace hpp {
namespace {

// Collects the first failing field of one message.
class Checker {
 public:
  // Finite and in [lo, hi].
  Checker& In(const char* field, double v, double lo, double hi) {
    if (!check_.ok()) return *this;
    if (!std::isfinite(v)) {
      check_ = {RejectReason::kNonFinite, field, v};
    } else if (v < lo || v > hi) {
      check_ = {RejectReason::kOutOfRange, field, v};
    }
    return *this;
  }
  // Finite and in [lo, hi).
  Checker& InHalfOpen(const char* field, double v, double lo, double hi) {
    In(field, v, lo, hi);
    if (check_.ok() && v >= hi) check_ = {RejectReason::kOutOfRange, field, v};
    return *this;
  }
  Checker& Power(const char* field, double v) {
    return In(field, v, -kSampleBounds.p_abs_max_mw, kSampleBounds.p_abs_max_mw);
  }
  Checker& Frequency(const char* field, double v) {
    return In(field, v, kSampleBounds.f_min_hz, kSampleBounds.f_max_hz);
  }
  Checker& Deadband(const char* field, double v) { return InHalfOpen(field, v, 0.0, kSampleBounds.deadband_max_hz); }
  Checker& Droop(const char* field, double v) {
    In(field, v, 0.0, kSampleBounds.droop_max_pu);  // 0 = not set
    return *this;
  }
  Checker& Reserves(const char* ffr, const char* fcr, const char* frr, const msg::ReserveVector& r) {
    In(ffr, r.ffr_mw(), 0.0, kSampleBounds.p_abs_max_mw);
    In(fcr, r.fcr_mw(), 0.0, kSampleBounds.p_abs_max_mw);
    return In(frr, r.frr_mw(), 0.0, kSampleBounds.p_abs_max_mw);
  }
  Checker& Timing(const msg::FfrTiming& t) {
    In("t_ffr.rise_s", t.rise_s(), 0.0, kSampleBounds.ffr_time_max_s);
    In("t_ffr.duration_s", t.duration_s(), 0.0, kSampleBounds.ffr_time_max_s);
    return In("t_ffr.fall_s", t.fall_s(), 0.0, kSampleBounds.ffr_time_max_s);
  }
  Checker& Stamp(std::int64_t stamp_ns) {
    if (check_.ok() && stamp_ns < 0) check_ = {RejectReason::kOutOfRange, "stamp_ns", static_cast<double>(stamp_ns)};
    return *this;
  }
  Checker& Enum(const char* field, std::uint32_t v, std::uint32_t max) {
    if (check_.ok() && v > max) check_ = {RejectReason::kOutOfRange, field, static_cast<double>(v)};
    return *this;
  }
  SampleCheck result() const { return check_; }

 private:
  SampleCheck check_;
};

}  // namespace

const char* ToString(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNone: return "ok";
    case RejectReason::kNonFinite: return "non-finite";
    case RejectReason::kOutOfRange: return "out of range";
    case RejectReason::kStampPastEnd: return "stamp at or past the run end";
    case RejectReason::kStampNotIncreasing: return "stamp not after the previous one (replay/duplicate)";
    case RejectReason::kUnexpectedKey: return "a key no expected producer has";
  }
  return "?";
}

SampleCheck ValidateSample(const msg::PlantReference& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Power("p_ref_mw", m.p_ref_mw());
  c.Reserves("reserve_up.ffr_mw", "reserve_up.fcr_mw", "reserve_up.frr_mw", m.reserve_up());
  c.Reserves("reserve_down.ffr_mw", "reserve_down.fcr_mw", "reserve_down.frr_mw", m.reserve_down());
  c.Timing(m.t_ffr()).Deadband("db_ffr_hz", m.db_ffr_hz()).Deadband("db_fcr_hz", m.db_fcr_hz());
  c.Droop("r_fcr_pu", m.r_fcr_pu()).Power("p_offset_mw", m.p_offset_mw());
  return c.result();
}

SampleCheck ValidateSample(const msg::AssetReference& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Power("p_ref_mw", m.p_ref_mw());
  c.Reserves("reserve_up.ffr_mw", "reserve_up.fcr_mw", "reserve_up.frr_mw", m.reserve_up());
  c.Reserves("reserve_down.ffr_mw", "reserve_down.fcr_mw", "reserve_down.frr_mw", m.reserve_down());
  c.Timing(m.t_ffr()).Deadband("db_ffr_hz", m.db_ffr_hz()).Deadband("db_fcr_hz", m.db_fcr_hz());
  c.Droop("r_fcr_pu", m.r_fcr_pu());
  return c.result();
}

SampleCheck ValidateSample(const msg::AssetMeasurement& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Power("p_mw", m.p_mw()).Power("p_available_mw", m.p_available_mw());
  c.Power("p_min_mw", m.p_min_mw()).In("soc_pu", m.soc_pu(), 0.0, 1.0);
  c.Enum("status", static_cast<std::uint32_t>(m.status()), static_cast<std::uint32_t>(msg::ASSET_STATUS_FAULT));
  c.Frequency("f_hz", m.f_hz()).Power("p_setpoint_mw", m.p_setpoint_mw());
  return c.result();
}

SampleCheck ValidateSample(const msg::PlantMeasurement& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Power("p_mw", m.p_mw()).Power("p_available_mw", m.p_available_mw());
  c.Power("p_min_mw", m.p_min_mw());
  c.Reserves("reserve_capability_up.ffr_mw", "reserve_capability_up.fcr_mw", "reserve_capability_up.frr_mw",
             m.reserve_capability_up());
  c.Reserves("reserve_capability_down.ffr_mw", "reserve_capability_down.fcr_mw", "reserve_capability_down.frr_mw",
             m.reserve_capability_down());
  c.Power("y_d_hat_mw", m.y_d_hat_mw()).Power("p_ref_mw", m.p_ref_mw());
  return c.result();
}

SampleCheck ValidateSample(const msg::MeterSample& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Power("p_mw", m.p_mw()).Frequency("f_hz", m.f_hz());
  return c.result();
}

SampleCheck ValidateSample(const msg::GridFrequency& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Frequency("f_hz", m.f_hz());
  return c.result();
}

SampleCheck ValidateSample(const msg::OperatorCommand& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Power("p_frr_set_mw", m.p_frr_set_mw());
  return c.result();
}

SampleCheck ValidateSample(const msg::AssetDiagnostics& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Power("p_d_mw", m.p_d_mw()).Power("p_ffr_mw", m.p_ffr_mw()).Power("p_fcr_mw", m.p_fcr_mw());
  return c.result();
}

SampleCheck ValidateSample(const msg::PlantDiagnostics& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Power("y_d_hat_mw", m.y_d_hat_mw()).Power("p_ref_mw", m.p_ref_mw()).Power("u_mw", m.u_mw());
  c.Power("frob_estimate_mw", m.frob_estimate_mw()).Power("y_d_model_mw", m.y_d_model_mw());
  c.Power("p_frr_mw", m.p_frr_mw());
  return c.result();
}

SampleCheck ValidateSample(const msg::Lifecycle& m) {
  Checker c;
  c.Stamp(m.stamp_ns()).Enum("kind", static_cast<std::uint32_t>(m.kind()), static_cast<std::uint32_t>(msg::LIFECYCLE_ABORT));
  if (c.result().ok() && m.run_end_ns() < 0) {
    return {RejectReason::kOutOfRange, "run_end_ns", static_cast<double>(m.run_end_ns())};
  }
  return c.result();
}

SampleCheck CheckStamp(std::int64_t stamp_ns, std::optional<std::int64_t> previous, std::int64_t run_end_ns) {
  if (stamp_ns >= run_end_ns) return {RejectReason::kStampPastEnd, "stamp_ns", static_cast<double>(stamp_ns)};
  if (previous && stamp_ns <= *previous) {
    return {RejectReason::kStampNotIncreasing, "stamp_ns", static_cast<double>(stamp_ns)};
  }
  return {};
}

}  // namespace hpp
