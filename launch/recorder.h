#pragma once
// The run recorder (like a bag recorder): keeps every sample the producers sent, before any link
// model (the record is the ground truth of what was sent). It is a RecordSink
// (bus/record_sink.h): in process the bus's writers hand it their samples directly; over DDS
// every node process writes its own record shard (launch/record_shard.h) and the launcher feeds
// the shards to a Recorder after (or when stopping) the run. At the end it writes one CSV per topic
// (gzip-compressed <topic>.csv.gz unless the scenario says `record: {compress: false}`,
// launch/record_file.h), rows sorted by (stamp_ns, id, seq), and a manifest that says
// whether the record is complete: for every expected (topic, key) the number of samples is the
// number of producer ticks in [0, end), and the sequence numbers are 0, 1, 2, ... without gaps
// or repeats. The check runs on every sample kept in memory, so a topic decimated in its file
// (`record: {decimate: {topic: k}}`, only seq % k == 0 written) is still judged on all of them;
// the manifest says per topic how many rows were written and with which factor. Missing samples are counted per topic ("lost"), never papered over. A producer
// killed by the scenario is not expected while it is dead (its absence windows, host/topology.h):
// the gap in its sequence numbers is the outage, and summary.json lists the process faults.
//
// CSV columns: stamp_ns, t_s, id, seq, the message fields (nested structs flattened with "_"),
// wall_send_ns, wall_recv_ns. Doubles are printed as the shortest text that reads back as the
// same double (std::to_chars), so two runs with the same values give the same bytes; wall-clock
// values live only in wall_* columns (R-T2).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "core/scenario/scenario.h"
#include "host/record_shard.h"
#include "host/topology.h"
#include "idl/hpp_msgs.h"

namespace hpp {

template <class T>
struct Recorded {
  T sample;
  std::int64_t wall_recv_ns = 0;
};

struct TopicCompleteness {
  std::string topic;
  std::uint64_t expected = 0;
  std::uint64_t received = 0;
  std::uint64_t lost = 0;        // expected (key, seq) never received
  std::uint64_t duplicates = 0;  // a (key, seq) received twice
  std::uint64_t unexpected = 0;  // samples of keys nobody should produce, or stamps past the end
  std::uint32_t decimate = 1;    // record.decimate of the topic's file (1: every sample written)
  std::uint64_t written = 0;     // rows of these samples in the file (received when not decimated)
};

// One file of the record as written.
struct RecordFileEntry {
  std::string topic;
  std::string file;              // name in DIR/record
  std::uint64_t rows = 0;        // data rows (header aside)
  std::uint32_t decimate = 1;
};

struct RecordManifest {
  bool complete = true;
  std::uint64_t lost_samples = 0;
  std::vector<TopicCompleteness> topics;
  bool compressed = false;              // set by Write: gzip files
  std::vector<RecordFileEntry> files;   // set by Write
  double write_wall_s = 0.0;            // set by Write: wall time of sorting and writing the files
};

class Recorder final : public RecordSink {
 public:
  explicit Recorder(const Scenario& scenario);
  // Also the record sink of `bus`: every writer created on it afterwards records here.
  Recorder(const Scenario& scenario, Bus& bus);

  // RecordSink: keeps one sample (wall_ns goes into the wall_recv_ns column).
  void Record(std::type_index type, const void* sample, std::int64_t wall_ns) override;
  // True when every expected sample has arrived (a full check).
  bool HasEverything() const;
  // Cheap necessary condition for HasEverything: enough samples have arrived.
  bool MayBeComplete() const { return total_samples() >= expected_total_; }
  RecordManifest Check() const;
  // Writes DIR/record/<topic>.csv.gz (or .csv, scenario.record) and returns the manifest, which
  // the caller puts into summary.json ("record", "record_files").
  RecordManifest Write(const std::string& dir);

  // Sorted typed data for metrics (valid after Write or SortAll).
  void SortAll();
  const std::vector<Recorded<msg::GridFrequency>>& grid_frequency() const { return grid_frequency_; }
  const std::vector<Recorded<msg::MeterSample>>& meter() const { return meter_; }
  const std::vector<Recorded<msg::OperatorCommand>>& operator_command() const { return operator_; }
  const std::vector<Recorded<msg::AssetMeasurement>>& asset_measurement() const { return asset_measurement_; }
  const std::vector<Recorded<msg::AssetDiagnostics>>& asset_diagnostics() const { return asset_diagnostics_; }
  const std::vector<Recorded<msg::AssetReference>>& asset_reference() const { return asset_reference_; }
  const std::vector<Recorded<msg::PlantReference>>& plant_reference() const { return plant_reference_; }
  const std::vector<Recorded<msg::PlantMeasurement>>& plant_measurement() const { return plant_measurement_; }
  const std::vector<Recorded<msg::PlantDiagnostics>>& plant_diagnostics() const { return plant_diagnostics_; }
  std::uint64_t total_samples() const;

 private:
  // The kept samples of message type T.
  template <class T>
  std::vector<Recorded<T>>& Samples();

  struct Expectation {
    std::vector<std::uint32_t> keys;
    std::uint64_t per_key = 0;                         // producer ticks in [0, end)
    std::map<std::uint32_t, NodeSchedule> producer;    // per key: its producer's schedule
  };

  const Scenario& scenario_;
  Topology topology_;
  std::map<std::string, Expectation> expected_;
  std::uint64_t expected_total_ = 0;

  std::vector<Recorded<msg::GridFrequency>> grid_frequency_;
  std::vector<Recorded<msg::MeterSample>> meter_;
  std::vector<Recorded<msg::OperatorCommand>> operator_;
  std::vector<Recorded<msg::AssetMeasurement>> asset_measurement_;
  std::vector<Recorded<msg::AssetDiagnostics>> asset_diagnostics_;
  std::vector<Recorded<msg::AssetReference>> asset_reference_;
  std::vector<Recorded<msg::PlantReference>> plant_reference_;
  std::vector<Recorded<msg::PlantMeasurement>> plant_measurement_;
  std::vector<Recorded<msg::PlantDiagnostics>> plant_diagnostics_;
};

}  // namespace hpp
