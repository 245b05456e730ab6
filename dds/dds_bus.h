#pragma once
// The DDS implementation of the bus (SPEC R-P1, R-D1, R-D4), over Fast DDS 2.9. This folder is
// the only place that includes Fast DDS headers, and only in .cc files: node code sees the
// DDS-free Bus interface.
//
// One DdsBus = one RAII owner: participant -> publisher/subscriber -> topics -> writers/readers.
// On destruction contained entities are deleted before the participant. QoS comes from the XML
// profile file (dds/qos_profiles.xml, copied next to the binaries as hpp_qos_profiles.xml) under
// profile names; the participant uses profile "hpp_participant". Readers take every sample in
// their listener (the DDS callback only copies into the reader's mailbox; node state is never
// touched there) and the Reader<T> applies the link model in this process.
// The bus must outlive the writers and readers it created.

#include <memory>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "dds/security_files.h"

namespace hpp {

// Which transports a participant uses (issue #15). kProfile: those of the XML profile (shared
// memory and UDPv4: shared memory between processes of one host, UDP to other hosts). kShm:
// shared memory only (one host; discovery over shared memory too). kUdp: UDPv4 only (across
// hosts, or to measure UDP on one host). kBoth: shared memory and UDPv4, like the profile. The
// descriptors keep the profile's settings (segment size, queue capacity).
enum class DdsTransport { kProfile, kShm, kUdp, kBoth };

// "shm", "udp", "both" (throws std::invalid_argument naming them for anything else).
DdsTransport ParseDdsTransport(const std::string& name);

struct DdsBusOptions {
  int domain_id = 0;                    // 0..232, see dds/domain_id.h
  std::string participant_name = "hpp_node";
  std::string qos_file;                 // empty: FindQosProfilesFile()
  std::vector<std::string> partitions;  // isolates runs (and tests) sharing a domain
  bool disable_heartbeat_piggyback = true;
  // RTPS participant id (ports and shared-memory port names); -1: the lowest free one. A
  // restarted node takes one nobody else uses, so it never inherits the ports of the process
  // it replaces (reusing them stalled the transport for about 20 s in our runs).
  int participant_id = -1;
  // DDS Security (dds/security_files.h): with an identity, the participant authenticates with
  // it, and its endpoints are subject to the signed governance and permissions; a writer or
  // reader the permissions do not grant cannot be created (the constructor of the endpoint
  // throws). Empty: no security.
  DdsSecurityFiles security;
  DdsTransport transport = DdsTransport::kProfile;

  void Validate() const;
};

// HPP_QOS_PROFILES env, else hpp_qos_profiles.xml next to the running executable or in its
// ../bin, else the source copy. Throws std::runtime_error when none exists.
std::string FindQosProfilesFile();

class DdsBus final : public Bus {
 public:
  // Throws std::invalid_argument for bad options and std::runtime_error when an entity cannot be
  // created (the message names the entity, the topic or the profile).
  DdsBus(BusConfig config, DdsBusOptions options);
  ~DdsBus() override;

  // With security: while matching is incomplete and a discovered secured participant has not
  // finished its authentication handshake within 10 s (a Fast DDS 2.9.1 failure, see
  // dds_bus.cc), the participant is deleted and created anew with the same endpoints, at most
  // 4 times; only before the run (Bus::run_started(); received samples stay with the readers).
  bool WaitForMatched(std::chrono::milliseconds timeout) override;
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) override;
  // Deletes the participant and creates it anew with the same endpoints (what WaitForMatched
  // does for a stuck handshake): writers write through the new DataWriters, readers keep their
  // mailboxes and get the new DataReaders' samples. Only before the run: no thread may write or
  // wait meanwhile. Counts in discovery_restarts().
  void RestartDiscovery();
  // How many times the participant was created anew.
  int discovery_restarts() const override;

 protected:
  std::unique_ptr<RawWriter> CreateRawWriter(const EndpointSpec& spec) override;
  void AttachReader(const EndpointSpec& spec, std::shared_ptr<ReaderBase> reader) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hpp
