#pragma once
// Two DDS participants of one process on a test's own domain and partition: one for the
// writers, one for the readers (so every sample crosses the transport).
#include <string>

#include "dds/dds_bus.h"
#include "tests/dds/spawn.h"

namespace hpp::testing {

struct BusPair {
  BusPair(int domain, const std::string& test, const std::string& writer_name, const std::string& reader_name)
      : BusPair(Options(domain, UniquePartition(test)), writer_name, reader_name) {}

  DdsBus writer_bus;
  DdsBus reader_bus;

 private:
  BusPair(const DdsBusOptions& opt, const std::string& writer_name, const std::string& reader_name)
      : writer_bus(BusConfig{}, Named(opt, writer_name)), reader_bus(BusConfig{}, Named(opt, reader_name)) {}
  static DdsBusOptions Options(int domain, const std::string& partition) {
    DdsBusOptions opt;
    opt.domain_id = domain;
    opt.partitions.push_back(partition);
    return opt;
  }
  static DdsBusOptions Named(DdsBusOptions opt, const std::string& name) {
    opt.participant_name = name;
    return opt;
  }
};

}  // namespace hpp::testing
