#pragma once
// Where the run record comes from (SPEC R-S3): every Writer hands each sample it sends, after
// stamping it, to the bus's record sink. The record is therefore what the producers sent (the
// ground truth, before any link model), written by the producing process itself: no recorder
// process sits on the data path, so recording can neither block the control loop nor lose
// samples when the machine is busy. In process the sink is the Recorder; over DDS each node
// process appends to its own shard file (launch/record_shard.h) and the launcher merges them.

#include <cstdint>
#include <typeindex>

namespace hpp {

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  // `sample` points to a message of C++ type `type` (idl/hpp_msgs.h); types the sink does not
  // record (the lifecycle) are ignored. Called on the writing node's thread.
  virtual void Record(std::type_index type, const void* sample, std::int64_t wall_ns) = 0;
};

}  // namespace hpp
