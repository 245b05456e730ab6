#include "bus/lockstep_runner.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "bus/stop_signal.h"

namespace hpp {

LockstepRunResult RunLockstep(LockstepNode& node, LockstepGate& gate, SimTime end, SimTime from) {
  LockstepRunResult result;
  const NodeSchedule schedule = node.schedule();
  for (SimTime t = schedule.NextTickAtOrAfter(from); t < end; t += schedule.period) {
    if (StopRequested()) {
      result.stopped = true;
      return result;
    }
    if (auto missing = gate.WaitForInputs(t)) {
      if (StopRequested()) {
        result.stopped = true;
        return result;
      }
      result.failure = std::move(missing);
      return result;
    }
    node.Tick(t);
    ++result.ticks;
  }
  return result;
}

namespace {

// State of one RunLockstepOnArrival segment. Advance runs under tick_mutex_, entered only by
// try_lock (Kick): a thread that finds it taken leaves a `pending_` mark for the owner, so no
// arrival is lost and no listener thread ever blocks on another.
class ArrivalDriver final : public InputSignal::Driver {
 public:
  ArrivalDriver(LockstepNode& node, LockstepGate& gate, SimTime end, SimTime from)
      : node_(node), gate_(gate), period_(node.schedule().period), end_(end),
        next_(node.schedule().NextTickAtOrAfter(from)) {}

  void OnArrivals() override { Kick(); }

  void Kick() {
    pending_.store(true);
    while (pending_.load()) {
      std::unique_lock lock(tick_mutex_, std::try_to_lock);
      if (!lock.owns_lock()) return;  // the owner sees pending_ after its Advance
      pending_.store(false);
      Advance();
    }
  }

  // Caller thread, after the driver was detached from the signal (no Advance in flight).
  SimTime next() const { return next_; }
  bool done() const { return done_.load(); }
  std::int64_t ticks() const { return ticks_.load(); }
  void Abort() { abort_.store(true); }
  std::exception_ptr error() const { return error_; }

  // Waits at most `timeout` for the segment's end; true when done.
  bool WaitDone(std::chrono::milliseconds timeout) {
    std::unique_lock lock(done_mutex_);
    return done_cv_.wait_for(lock, timeout, [&] { return done_.load(); });
  }

 private:
  void Advance() {
    InputSignal& signal = gate_.signal();
    while (!done_.load() && !abort_.load()) {
      if (next_ >= end_ || StopRequested()) {
        Finish();
        return;
      }
      const std::uint64_t seen = signal.count();
      if (gate_.Check(next_)) {
        // Every missing sample bumps the count when it arrives: call back once as many arrivals
        // as samples missing were counted after `seen` (never too many), then check again.
        const std::uint64_t target = seen + std::max<std::size_t>(1, gate_.CountMissing(next_));
        signal.ArmDriver(target);
        if (signal.count() < target) {
          if (!waiting_) gate_.CountBlockingWait();
          waiting_ = true;
          return;
        }
        continue;
      }
      waiting_ = false;
      try {
        node_.Tick(next_);
      } catch (...) {
        error_ = std::current_exception();
        Finish();
        return;
      }
      next_ += period_;
      ticks_.fetch_add(1);
    }
  }

  void Finish() {
    {
      std::lock_guard lock(done_mutex_);
      done_.store(true);
    }
    done_cv_.notify_all();
  }

  LockstepNode& node_;
  LockstepGate& gate_;
  const SimTime period_;
  const SimTime end_;
  SimTime next_;             // guarded by tick_mutex_
  bool waiting_ = false;     // guarded by tick_mutex_
  std::exception_ptr error_;  // guarded by tick_mutex_
  std::mutex tick_mutex_;
  std::atomic<bool> pending_{false};
  std::atomic<bool> abort_{false};
  std::atomic<std::int64_t> ticks_{0};
  std::atomic<bool> done_{false};
  std::mutex done_mutex_;
  std::condition_variable done_cv_;
};

}  // namespace

LockstepRunResult RunLockstepOnArrival(LockstepNode& node, LockstepGate& gate, SimTime end, SimTime from) {
  using std::chrono::steady_clock;
  ArrivalDriver driver(node, gate, end, from);
  gate.signal().AttachDriver(&driver);
  driver.Kick();  // the first ticks may need no input (or have it already)
  std::int64_t last_ticks = -1;
  auto last_progress = steady_clock::now();
  bool warned = false;
  std::optional<MissingInput> failure;
  while (!driver.WaitDone(std::chrono::milliseconds(250))) {
    if (StopRequested()) break;
    const auto now = steady_clock::now();
    const std::int64_t ticks = driver.ticks();
    if (ticks != last_ticks) {
      last_ticks = ticks;
      last_progress = now;
      warned = false;
      continue;
    }
    const auto idle = now - last_progress;
    if (idle < gate.grace() && (warned || idle < std::chrono::seconds(5))) continue;
    // No tick for 5 s (warn) or for the grace (give up): stop the driver to look at its state.
    gate.signal().DetachDriver();
    if (driver.done()) break;
    const SimTime t = driver.next();
    auto missing = gate.Check(t);
    if (!missing) {  // the input came in between: go on
      gate.signal().AttachDriver(&driver);
      driver.Kick();
      continue;
    }
    if (idle >= gate.grace()) {
      spdlog::error("lockstep: at tick {} gave up after {} ms waiting for {}", t.ToString(), gate.grace().count(),
                    missing->ToString());
      failure = std::move(missing);
      driver.Abort();
      break;
    }
    spdlog::warn("lockstep: at tick {} still waiting after 5 s for {}", t.ToString(), missing->ToString());
    warned = true;
    gate.signal().AttachDriver(&driver);
    driver.Kick();
  }
  driver.Abort();
  gate.signal().DetachDriver();
  if (driver.error()) std::rethrow_exception(driver.error());
  LockstepRunResult result;
  result.ticks = driver.ticks();
  if (failure) {
    result.failure = std::move(failure);
  } else if (driver.next() < end && (StopRequested() || !driver.done())) {
    result.stopped = true;
  }
  return result;
}

InProcessScheduler::InProcessScheduler(SimTime base_step) : base_step_(base_step) {}

void InProcessScheduler::Add(LockstepNode& node, LockstepGate* gate, SimTime from) {
  const NodeSchedule s = node.schedule();
  s.Validate(base_step_);
  entries_.push_back({&node, gate, s, s.NextTickAtOrAfter(from)});
}

void InProcessScheduler::Remove(const LockstepNode& node) {
  std::erase_if(entries_, [&](const Entry& e) { return e.node == &node; });
}

std::int64_t InProcessScheduler::Run(SimTime end) {
  std::int64_t ticks = 0;
  while (true) {
    SimTime t = end;
    for (const auto& e : entries_) t = std::min(t, e.next);
    if (t >= end || StopRequested()) break;
    for (auto& e : entries_) {
      if (e.next != t) continue;
      if (e.gate != nullptr) {
        if (auto missing = e.gate->WaitForInputs(t)) {
          throw std::logic_error("InProcessScheduler: node '" + e.node->name() + "' at tick " +
                                 t.ToString() + " misses " + missing->ToString());
        }
      }
      e.node->Tick(t);
      e.next = t + e.schedule.period;
      ++ticks;
    }
  }
  return ticks;
}

}  // namespace hpp
