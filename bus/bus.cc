#include "bus/bus.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hpp {

void BusConfig::Validate() const {
  if (base_step <= kZeroTime) {
    throw std::invalid_argument("BusConfig: base_step must be > 0, got " + base_step.ToString());
  }
  if (!(std::isfinite(speed_factor) && speed_factor > 0.0)) {
    std::ostringstream os;
    os << "BusConfig: speed_factor must be finite and > 0, got " << speed_factor;
    throw std::invalid_argument(os.str());
  }
}

Bus::Bus(BusConfig config) : config_(std::move(config)) { config_.Validate(); }

ReaderContext Bus::reader_context() {
  return ReaderContext{&config_.links, config_.seed, config_.base_step, config_.mode,
                       config_.speed_factor, &signal_, &run_end_ns_, &ignore_before_ns_};
}

void Bus::RegisterReader(std::shared_ptr<const ReaderBase> reader) {
  std::lock_guard lock(readers_mutex_);
  readers_.push_back(std::move(reader));
}

BusStats Bus::Stats() const {
  std::vector<const ReaderBase*> readers;
  {
    std::lock_guard lock(readers_mutex_);
    for (const auto& r : readers_) readers.push_back(r.get());
  }
  return CollectBusStats(readers);
}

}  // namespace hpp
