#pragma once
// Tick schedule of a lockstep node (SPEC R-T5): ticks at t_k = offset + k * period, k >= 0.
// Period and offset are whole multiples of the base step (checked by Validate).
// Absence windows [from, to) remove ticks: the node is dead there (a scenario `kill` until the
// tick at which its restarted process rejoins, issue #7). Every node derives the same windows from
// the scenario (host/topology.h), so producers and receivers agree without talking.

#include <optional>
#include <vector>
#include <string>

#include "core/time/sim_time.h"

namespace hpp {

struct NodeSchedule {
  struct Window {
    SimTime from;   // first sim time without ticks
    SimTime to;     // first sim time with ticks again (kMaxSimTime: never)
  };
  SimTime period = kDefaultBaseStep;
  SimTime offset = kZeroTime;
  std::vector<Window> absent{};  // sorted, disjoint

  bool IsAbsent(SimTime t) const;

  // Throws std::invalid_argument naming period/offset and the bad value.
  void Validate(SimTime base_step) const;

  bool IsTick(SimTime t) const;
  // First tick >= t (kMaxSimTime when the node never ticks again).
  SimTime NextTickAtOrAfter(SimTime t) const;
  // Last tick <= t, or nullopt when t is before the first tick.
  std::optional<SimTime> LastTickAtOrBefore(SimTime t) const;
  // Index k of a grid tick t = offset + k * period (absences do not renumber: seq numbers of a
  // restarted producer continue where they would have been).
  std::int64_t TickIndex(SimTime t) const { return (t - offset).DivFloor(period); }
};

// Producer ticks whose samples a consumer can see as its newest input. A consumer ticking on
// `consumer` takes, at its tick T, the newest sample visible by T; over a link with the constant
// delay d a sample stamped t is visible at t + base_step + d (bus/reader.h), so the consumer only
// ever uses the sample of the last producer tick <= T - base_step - d. When the consumer's period
// is a whole multiple of the producer's, those ticks form a schedule of the consumer's period: a
// producer that sends only at them changes nothing the consumer computes, with fewer deliveries.
// nullopt when the periods do not nest (then send at every tick). The producer's absences are
// copied; the caller also sends the last tick before each absence (see SendsAt).
std::optional<NodeSchedule> NewestSeenTicks(const NodeSchedule& producer, const NodeSchedule& consumer,
                                            SimTime base_step, SimTime delay);

}  // namespace hpp
