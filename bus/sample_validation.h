#pragma once
// Input hardening of received samples (SPEC §9: "Samples with NaN/Inf or out-of-range values are
// rejected, counted and logged, never fed into an integrator").
//
// ValidateSample(m) checks the content of one message: every double is finite and lies in its
// plausible range below; the first failing field is reported (its name and value). The
// receiving Reader (bus/reader.h) applies it to every sample of every topic before the sample is
// queued, and, in lockstep mode, CheckStamp as well:
//   * a stamp >= the run end (the first sim time not run) is rejected (no tick can use it);
//   * a stamp <= the producer key's previous stamp (replay / duplicate) is rejected: one writer
//     per key stamps its ticks strictly increasing (R-T2).
// Lifecycle samples are stamped 0 by design (bus/lifecycle.cc), so the stamp rules do not apply
// to them (kStampIsTickTime<msg::Lifecycle> == false).
//
// Plausible ranges (closed unless marked; "power" = any *_mw field, incl. estimates and offsets):
//   stamp_ns                     >= 0
//   frequency (*f_hz)            [40, 70] Hz: ±10 Hz around 50 Hz and 60 Hz systems; a real grid
//                                trips long before, so outside is a broken sensor or a bad value
//   power                        |p| <= 1e5 MW (100 GW, above any single plant)
//   reserves (ReserveVector)     [0, 1e5] MW
//   soc_pu                       [0, 1]
//   FFR times (FfrTiming, s)     [0, 3600] s
//   deadbands (db_*_hz)          [0, 5) Hz
//   r_fcr_pu (droop)             0 (not set: the receiver keeps its own droop) or (0, 100]
//   AssetMeasurement.status      one of the AssetStatus values
//   Lifecycle.kind               one of the LifecycleKind values; run_end_ns >= 0
// The bounds are constants below (kSampleBounds) so tests and docs name the same numbers.

#include <cstdint>
#include <optional>

#include "idl/hpp_msgs.h"

namespace hpp {

struct SampleBounds {
  double f_min_hz = 40.0;
  double f_max_hz = 70.0;
  double p_abs_max_mw = 1e5;
  double ffr_time_max_s = 3600.0;
  double deadband_max_hz = 5.0;  // exclusive
  double droop_max_pu = 100.0;
};
inline constexpr SampleBounds kSampleBounds{};

enum class RejectReason : std::uint8_t {
  kNone = 0,
  kNonFinite,           // NaN or ±Inf in a double field
  kOutOfRange,          // finite but outside its plausible range (or a bad enum value)
  kStampPastEnd,        // lockstep: stamp >= run end
  kStampNotIncreasing,  // lockstep: stamp <= the key's previous stamp (replay / duplicate)
  kUnexpectedKey,       // a key none of the reader's expected producers has (a stranger's sample)
};
inline constexpr int kRejectReasonCount = 6;
const char* ToString(RejectReason reason);

// Outcome of a check: ok(), or the reason, the field (static string) and its value.
struct SampleCheck {
  RejectReason reason = RejectReason::kNone;
  const char* field = "";
  double value = 0.0;
  bool ok() const { return reason == RejectReason::kNone; }
};

SampleCheck ValidateSample(const msg::PlantReference& m);
SampleCheck ValidateSample(const msg::AssetReference& m);
SampleCheck ValidateSample(const msg::AssetMeasurement& m);
SampleCheck ValidateSample(const msg::PlantMeasurement& m);
SampleCheck ValidateSample(const msg::MeterSample& m);
SampleCheck ValidateSample(const msg::GridFrequency& m);
SampleCheck ValidateSample(const msg::OperatorCommand& m);
SampleCheck ValidateSample(const msg::AssetDiagnostics& m);
SampleCheck ValidateSample(const msg::PlantDiagnostics& m);
SampleCheck ValidateSample(const msg::Lifecycle& m);

// Lockstep stamp rules for one sample: `previous` is the highest stamp already accepted for its
// key (nullopt: none), `run_end_ns` the first sim time not run (INT64_MAX when unknown).
SampleCheck CheckStamp(std::int64_t stamp_ns, std::optional<std::int64_t> previous, std::int64_t run_end_ns);

// Whether stamp_ns of a type is a producer tick time (the stamp rules apply).
template <class T>
inline constexpr bool kStampIsTickTime = true;
template <>
inline constexpr bool kStampIsTickTime<msg::Lifecycle> = false;

}  // namespace hpp
