#pragma once
// In-process bus (SPEC R-P2): writers copy each sample straight into the inboxes of the readers
// of the same topic in this process. No DDS; the link model and lockstep visibility are applied
// by the same Reader<T> as over DDS. Endpoints must be created before samples flow; writing is
// meant for the single scheduler thread (readers themselves are thread-safe).

#include <list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus.h"

namespace hpp {

class InProcessBus final : public Bus {
 public:
  explicit InProcessBus(BusConfig config) : Bus(std::move(config)) {}

  bool WaitForMatched(std::chrono::milliseconds) override { return true; }
  bool WaitForAcknowledgments(std::chrono::milliseconds) override { return true; }

 protected:
  std::unique_ptr<RawWriter> CreateRawWriter(const EndpointSpec& spec) override;
  void AttachReader(const EndpointSpec& spec, std::shared_ptr<ReaderBase> reader) override;

 private:
  struct TopicEntry {
    std::type_index type;
    std::vector<std::shared_ptr<ReaderBase>> readers;
  };
  TopicEntry& Entry(const EndpointSpec& spec);

  std::map<std::string, TopicEntry> topics_;  // node-stable: writers keep pointers
};

}  // namespace hpp
