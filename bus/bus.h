#pragma once
// The one interface node logic talks to (SPEC R-P2): typed writers and readers of the IDL
// message types over keyed topics. Implementations: InProcessBus (bus/, no DDS) and DdsBus
// (dds/). Both deliver through the same Reader<T>, so link models and lockstep visibility are
// identical.
//
//   BusConfig config;            // base step, seed, time mode, link models
//   InProcessBus bus(config);    // or DdsBus bus(config, dds_options)
//   Writer<msg::MeterSample> w = bus.CreateWriter<msg::MeterSample>(kTopicMeterSample);
//   auto r = bus.CreateReader<msg::MeterSample>(kTopicMeterSample, "meter->plant");
//   r->ExpectProducer(plant_id, {period, offset});  // lockstep barrier input
//   bus.SetRunEnd(end);          // lockstep: samples stamped >= end are rejected
//   BusStats s = bus.Stats();    // per topic / per link class counters and latencies

#include <atomic>
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <typeindex>
#include <utility>
#include <vector>

#include "bus/bus_stats.h"
#include "bus/input_signal.h"
#include "core/link/link_model.h"
#include "bus/reader.h"
#include "bus/record_sink.h"
#include "bus/writer.h"

namespace hpp {

// Topic names (one keyed topic per kind of data).
inline constexpr const char* kTopicPlantReference = "hpp/plant_reference";
inline constexpr const char* kTopicAssetReference = "hpp/asset_reference";
inline constexpr const char* kTopicAssetMeasurement = "hpp/asset_measurement";
inline constexpr const char* kTopicAssetOutput = "hpp/asset_output";  // asset -> grid
inline constexpr const char* kTopicPlantMeasurement = "hpp/plant_measurement";
inline constexpr const char* kTopicMeterSample = "hpp/meter_sample";
inline constexpr const char* kTopicGridFrequency = "hpp/grid_frequency";
inline constexpr const char* kTopicOperatorCommand = "hpp/operator_command";
inline constexpr const char* kTopicAssetDiagnostics = "hpp/asset_diagnostics";
inline constexpr const char* kTopicPlantDiagnostics = "hpp/plant_diagnostics";
inline constexpr const char* kTopicLifecycle = "hpp/lifecycle";

struct BusConfig {
  SimTime base_step = kDefaultBaseStep;
  std::uint64_t seed = 1;
  TimeMode mode = TimeMode::kLockstep;
  double speed_factor = 1.0;  // real-time mode: sim seconds per wall second
  LinkTable links;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

struct EndpointOptions {
  // QoS profile name in dds/qos_profiles.xml; empty = the mode's default ("hpp_lockstep" in
  // lockstep mode, "hpp_measurement" in real-time mode). Ignored by the in-process bus.
  std::string qos_profile;
  // Real-time mode only: this profile instead of the one above (e.g. "hpp_setpoint" for the
  // references, SPEC R-D4); empty = the rule above. Lockstep keeps its own profile, because its
  // barrier needs every sample (KEEP_ALL), not only the last one.
  std::string realtime_qos_profile;
  // Remote endpoints this one must be matched with before WaitForMatched returns true.
  int min_matched = 0;
  // Readers only: receive only samples with these keys (empty = all keys). Applied on arrival by
  // the Reader (over DDS the other keys still cross the wire; see dds_bus.cc).
  std::vector<std::uint32_t> keys;
  // Writers only: hand every sample to the bus's record sink. A writer that sends a subset of
  // what another writer of the node already records (a decimated copy) sets it to false.
  bool record = true;
  // Writers only: false makes a record-only writer: its samples go to the record sink and to no
  // transport (no endpoint is created). For a node whose readers get a decimated copy from
  // another writer (NotRecorded) of the same topic.
  bool send = true;
};

class Bus {
 public:
  explicit Bus(BusConfig config);
  virtual ~Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  template <BusMessage T>
  Writer<T> CreateWriter(const std::string& topic, const EndpointOptions& options = {}) {
    return Writer<T>(options.send ? CreateRawWriter(EndpointSpec{topic, std::type_index(typeid(T)), options})
                                  : std::make_unique<NullRawWriter>(),
                     topic, first_seq_, options.record ? record_sink_ : nullptr);
  }

  // `link_class` names the link model class of this input ("plant->asset", ...; see link_model.h).
  template <BusMessage T>
  std::shared_ptr<Reader<T>> CreateReader(const std::string& topic, const std::string& link_class,
                                          const EndpointOptions& options = {}) {
    auto reader = std::make_shared<Reader<T>>(topic, link_class, reader_context());
    reader->SetKeyFilter(options.keys);
    AttachReader(EndpointSpec{topic, std::type_index(typeid(T)), options}, reader);
    RegisterReader(reader);
    return reader;
  }

  // True when every endpoint has its min_matched remote peers (DDS discovery); false on timeout.
  virtual bool WaitForMatched(std::chrono::milliseconds timeout) = 0;
  // True when every written sample is acknowledged by the matched readers; false on timeout.
  virtual bool WaitForAcknowledgments(std::chrono::milliseconds timeout) = 0;
  // How many times WaitForMatched started the transport's discovery anew (DdsBus: a stuck
  // security handshake); 0 for transports that never do.
  virtual int discovery_restarts() const { return 0; }

  // Lockstep: the first sim time not run; readers reject samples stamped at or after it
  // (bus/sample_validation.h). Until it is set no stamp is too late.
  void SetRunEnd(SimTime end) { run_end_ns_.store(end.ns()); }
  // The run has started (SetRunEnd was called): samples may be in flight.
  bool run_started() const { return run_end_ns_.load() != std::numeric_limits<std::int64_t>::max(); }
  // Lockstep: every reader of this bus skips samples stamped before `t` (a restarted node's
  // process, host/topology.h). Call before samples flow.
  void IgnoreInputsBefore(SimTime t) { ignore_before_ns_.store(t.ns()); }
  // Writers created afterwards number every key from `seq` (a restarted node continues the
  // tick-index numbering of its first life, so link draws and the record stay deterministic).
  void SetFirstSeq(std::uint64_t seq) { first_seq_ = seq; }
  // Writers created afterwards hand every sample they send to `sink` (bus/record_sink.h; null:
  // none). The sink must outlive those writers.
  void SetRecordSink(RecordSink* sink) { record_sink_ = sink; }
  // Statistics of every reader this bus created (bus/bus_stats.h). Call from the node thread
  // (the one that calls Take), or after the run.
  BusStats Stats() const;

  const BusConfig& config() const { return config_; }
  InputSignal& signal() { return signal_; }

 protected:
  struct EndpointSpec {
    std::string topic;
    std::type_index type;
    EndpointOptions options;
  };
  virtual std::unique_ptr<RawWriter> CreateRawWriter(const EndpointSpec& spec) = 0;
  virtual void AttachReader(const EndpointSpec& spec, std::shared_ptr<ReaderBase> reader) = 0;

 private:
  ReaderContext reader_context();
  void RegisterReader(std::shared_ptr<const ReaderBase> reader);

  BusConfig config_;
  InputSignal signal_;
  std::atomic<std::int64_t> run_end_ns_{std::numeric_limits<std::int64_t>::max()};
  std::atomic<std::int64_t> ignore_before_ns_{std::numeric_limits<std::int64_t>::min()};
  std::uint64_t first_seq_ = 0;
  RecordSink* record_sink_ = nullptr;
  mutable std::mutex readers_mutex_;
  std::vector<std::shared_ptr<const ReaderBase>> readers_;  // every reader created, for Stats
};

}  // namespace hpp
