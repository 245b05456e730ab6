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
                       config_.speed_factor, &signal_};
}

}  // namespace hpp
