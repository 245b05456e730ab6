#include "bus/in_process_bus.h"

#include <stdexcept>

namespace hpp {
namespace {

class InProcessWriter final : public RawWriter {
 public:
  explicit InProcessWriter(const std::vector<std::shared_ptr<ReaderBase>>* readers) : readers_(readers) {}
  void WriteRaw(const void* sample) override {
    const std::int64_t wall = WallNowNs();
    for (const auto& r : *readers_) r->PushRaw(sample, wall);
  }

 private:
  const std::vector<std::shared_ptr<ReaderBase>>* readers_;
};

}  // namespace

InProcessBus::TopicEntry& InProcessBus::Entry(const EndpointSpec& spec) {
  auto [it, inserted] = topics_.try_emplace(spec.topic, TopicEntry{spec.type, {}});
  if (!inserted && it->second.type != spec.type) {
    throw std::invalid_argument("InProcessBus: topic '" + spec.topic + "' already has type " +
                                it->second.type.name() + ", got " + spec.type.name());
  }
  return it->second;
}

std::unique_ptr<RawWriter> InProcessBus::CreateRawWriter(const EndpointSpec& spec) {
  return std::make_unique<InProcessWriter>(&Entry(spec).readers);
}

void InProcessBus::AttachReader(const EndpointSpec& spec, std::shared_ptr<ReaderBase> reader) {
  Entry(spec).readers.push_back(std::move(reader));
}

}  // namespace hpp
