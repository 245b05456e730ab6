#pragma once
// Link models (SPEC R-T4): pure parameters and draws, applied by the bus in the RECEIVING process
// (bus/reader.h).
//
// A sample produced at sim time t_p (its stamp) on link L with sequence number s is
//   dropped        if t_p lies in an outage window [start, end) of L, or if
//                  u_loss(seed, L, s) < loss_probability;
//   delayed by d   otherwise, with d = delay_ns                         (kConstant)
//                                d = T1 + floor(u_delay * (T2 - T1))    (kUniform, [T1, T2))
//                                d = trace value of the last row whose
//                                    stamp <= t_p (zero-order hold; the
//                                    first row's value before it)       (kTrace)
// where u_loss, u_delay are counter-based draws (core/link/counter_random.h) of (run seed, hash of the
// link name, s, stream). With keep_order on, a sample is never visible before an earlier sample
// of the same link: visible = max(drawn visible, last visible on the link) (see LinkOrderState).
//
// Link names: a class ("plant->asset") or a single link "<class>:<key>" ("plant->asset:7"),
// where key is the sample key (asset or plant id). Every link in this topology is identified by
// its class and the key of its samples. A model is resolved single link first, then class, then
// the default (no delay, no loss). Any model can be replaced from a scheduled sim time on (a delay
// step for fault injection): the model in force for a sample is chosen by the sample's stamp.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/time/sim_time.h"

namespace hpp {

// Known link classes (SPEC R-T4 plus asset->grid and the lifecycle "clock" channel).
inline constexpr const char* kLinkClasses[] = {
    "hppc->plant", "plant->hppc", "plant->asset", "asset->plant", "grid->asset",
    "meter->plant", "meter->hppc", "operator->hppc", "asset->grid", "clock"};

enum class DelayKind { kConstant, kUniform, kTrace };

struct OutageWindow {
  std::int64_t start_ns = 0;  // inclusive
  std::int64_t end_ns = 0;    // exclusive
};

struct DelayTracePoint {
  std::int64_t stamp_ns = 0;
  std::int64_t delay_ns = 0;
};

struct LinkModelParams {
  DelayKind delay_kind = DelayKind::kConstant;
  std::int64_t delay_ns = 0;                 // kConstant
  std::int64_t min_delay_ns = 0;             // kUniform: T1
  std::int64_t max_delay_ns = 0;             // kUniform: T2
  bool keep_order = false;                   // never overtake an earlier sample of the link
  std::vector<DelayTracePoint> trace;        // kTrace: sorted by stamp_ns
  double loss_probability = 0.0;             // in [0, 1]
  std::vector<OutageWindow> outages;         // by sample stamp

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

// Reads a delay trace CSV. The header names the columns: "stamp_ns,delay_ns" (integers) or
// "t_s,delay_s" (seconds). Rows must have increasing stamps. Throws std::invalid_argument with
// "<path>:<line>: ..." on any error.
std::vector<DelayTracePoint> LoadDelayTrace(const std::string& path);

// Outcome of a link for one sample.
struct LinkDecision {
  bool delivered = true;
  std::int64_t delay_ns = 0;
};

// The draws of one link model; immutable, pure.
LinkDecision DecideLink(const LinkModelParams& model, std::uint64_t run_seed,
                        std::uint64_t link_hash, std::int64_t stamp_ns, std::uint64_t seq);

// Per-link state for keep_order (owned by the receiving reader).
struct LinkOrderState {
  std::int64_t last_visible_ns = INT64_MIN;
};

// visible_ns after the keep_order rule; updates the state for delivered samples.
std::int64_t ApplyKeepOrder(const LinkModelParams& model, LinkOrderState& state,
                            std::int64_t visible_ns);

// All link models of a run: per class and per single link, each a list of (from_ns, model).
class LinkTable {
 public:
  // `link` is "<class>" or "<class>:<key>"; the model is in force for samples stamped >= from.
  // Throws std::invalid_argument for a bad link name or model. Call before the bus is built.
  void Set(const std::string& link, const LinkModelParams& model, SimTime from = kZeroTime);

  // Model in force for a sample of (link_class, key) stamped stamp_ns.
  const LinkModelParams& Resolve(const std::string& link_class, std::uint32_t key,
                                 std::int64_t stamp_ns) const;

  // The same in two steps, for a receiver that caches the lookup per link (no allocation per
  // sample): Find once per (class, key), then Resolve per sample.
  using Schedule = std::vector<std::pair<std::int64_t, LinkModelParams>>;  // (from_ns, model), sorted
  struct LinkHandle {
    const Schedule* single = nullptr;  // schedule of "<class>:<key>", if any
    const Schedule* cls = nullptr;     // schedule of "<class>", if any
  };
  LinkHandle Find(const std::string& link_class, std::uint32_t key) const;
  const LinkModelParams& Resolve(const LinkHandle& link, std::int64_t stamp_ns) const;

  // The model of (link_class, key) when one model is in force for every stamp of the run (no
  // scheduled replacement); nullopt when the model changes over time.
  std::optional<LinkModelParams> FixedModel(const std::string& link_class, std::uint32_t key) const;

  // "<class>:<key>", the name hashed for the draws.
  static std::string LinkName(const std::string& link_class, std::uint32_t key);

 private:
  std::map<std::string, Schedule, std::less<>> schedules_;
  LinkModelParams default_model_;
};

}  // namespace hpp
