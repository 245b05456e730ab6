#pragma once
// Merging record shards into a run's record (host/record_shard.h -> launch/recorder.h), for
// hpp_launch at the end of a run and for hpp_merge, which completes the record of a run split
// over hosts (launch/node_selection.h): every host's nodes write their shards into that host's
// run folder, so the record is merged once the shards of every node are in one place.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.h"

namespace hpp {

// Reads every *.shard of `out_dir`/record/shards and of each `extra_shard_dirs` entry (in
// file-name order), writes the record into `out_dir` and returns summary.json's record part
// (SummarizeRecord) with "record_shards": [{file, dir, samples, truncated_bytes, error?}]. A
// shard name present in two folders is read once (from the first). When the record is complete
// and every shard was read cleanly, `out_dir`'s own shard folder is removed (the CSVs hold it
// all); the extra folders are never touched.
nlohmann::json MergeRecordShards(const Scenario& scenario, const std::string& out_dir,
                                 const std::vector<std::string>& extra_shard_dirs = {});

// The node names whose shard ("<node>.shard") is in none of the given shard folders.
std::vector<std::string> NodesWithoutShard(const std::vector<std::string>& nodes,
                                           const std::vector<std::string>& shard_dirs);

}  // namespace hpp
