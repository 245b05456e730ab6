#include "dds/dds_bus.h"

#include "bus/discovery_repair.h"
#include "dds/repair_request.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <spdlog/spdlog.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <optional>
#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <typeindex>
#include <unordered_map>

#include "bus/stop_signal.h"
#include "dds/domain_id.h"
#include "dds/thread_id_cache.h"
#include "idl/hpp_msgsPubSubTypes.h"

#ifndef HPP_QOS_PROFILES_SOURCE
#define HPP_QOS_PROFILES_SOURCE ""
#endif

namespace hpp {
namespace fdds = eprosima::fastdds::dds;
namespace {

using TypeFactory = std::function<fdds::TopicDataType*()>;

// Every message type of idl/hpp_msgs.idl, by C++ type.
const std::unordered_map<std::type_index, TypeFactory>& TypeTable() {
  static const std::unordered_map<std::type_index, TypeFactory> table = [] {
    std::unordered_map<std::type_index, TypeFactory> t;
    auto add = [&t]<class T, class PubSub>() { t.emplace(std::type_index(typeid(T)), [] { return new PubSub(); }); };
    add.operator()<msg::PlantReference, msg::PlantReferencePubSubType>();
    add.operator()<msg::AssetReference, msg::AssetReferencePubSubType>();
    add.operator()<msg::AssetMeasurement, msg::AssetMeasurementPubSubType>();
    add.operator()<msg::PlantMeasurement, msg::PlantMeasurementPubSubType>();
    add.operator()<msg::MeterSample, msg::MeterSamplePubSubType>();
    add.operator()<msg::GridFrequency, msg::GridFrequencyPubSubType>();
    add.operator()<msg::OperatorCommand, msg::OperatorCommandPubSubType>();
    add.operator()<msg::AssetDiagnostics, msg::AssetDiagnosticsPubSubType>();
    add.operator()<msg::PlantDiagnostics, msg::PlantDiagnosticsPubSubType>();
    add.operator()<msg::Lifecycle, msg::LifecyclePubSubType>();
    return t;
  }();
  return table;
}

eprosima::fastrtps::Duration_t ToDuration(std::chrono::milliseconds ms) {
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ms.count() / 1000),
                          static_cast<std::uint32_t>((ms.count() % 1000) * 1'000'000));
}

std::string ExeDir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.parent_path().string();
}

// Counts the readers matched to one writer. Only writers that send to nobody in most runs have
// one (best effort and volatile: the diagnostics, which only tools subscribe to): with no reader
// matched, a write would build, serialize and file a sample that no one can ever receive, and
// that cost 2.6 % of an asset process's CPU (perf, lockstep run of the reference plant).
class MatchCounter final : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    matched_.store(status.current_count, std::memory_order_relaxed);
  }
  bool any() const { return matched_.load(std::memory_order_relaxed) > 0; }

 private:
  std::atomic<int> matched_{0};
};

// True for the writers whose samples nobody can get unless a reader is matched when they are
// written: best effort (never repaired) and volatile (never kept for late joiners).
bool SendsOnlyToMatched(const fdds::DataWriterQos& qos) {
  return qos.reliability().kind == fdds::BEST_EFFORT_RELIABILITY_QOS &&
         qos.durability().kind == fdds::VOLATILE_DURABILITY_QOS;
}

// Writes through the bus's slot, whose DataWriter a participant rebuild replaces (see
// HandshakeWatch); the rebuild happens before the run, when nothing writes.
class DdsRawWriter final : public RawWriter {
 public:
  // Both refer to the bus's slot of the writer. `matches` (may be null) counts its readers; a
  // write with none matched is skipped.
  DdsRawWriter(fdds::DataWriter* const& writer, const std::string& topic, const MatchCounter* matches)
      : writer_(writer), topic_(topic), matches_(matches) {}
  void WriteRaw(const void* sample) override {
    if (matches_ != nullptr && !matches_->any()) return;
    if (!writer_->write(const_cast<void*>(sample))) {
      spdlog::error("dds: write on topic '{}' failed (history full and not acknowledged in time?)", topic_);
    }
  }

 private:
  fdds::DataWriter* const& writer_;
  const std::string& topic_;
  const MatchCounter* matches_;
};

// The writer of a sample as a number for the bus reader (bus/reader.h PushRaw): FNV-1a over the
// 16 bytes of its GUID, never 0 (0 means unknown).
std::uint64_t WriterNumber(const fdds::InstanceHandle_t& publication) {
  const eprosima::fastrtps::rtps::octet* bytes = publication.value;
  std::uint64_t h = 14695981039346656037ull;
  for (int i = 0; i < 16; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h == 0 ? 1 : h;
}

// Copies every valid sample into the bus reader's mailbox (no node state touched here). Takes
// everything available in one loaned batch: taking sample by sample (take_next_sample) cost a
// scan of the reader history per sample, which made a recorder (every topic) fall behind.
template <class T>
class ForwardingListener final : public fdds::DataReaderListener {
 public:
  explicit ForwardingListener(std::shared_ptr<ReaderBase> target) : target_(std::move(target)) {}
  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard lock(mutex_);
    fdds::LoanableSequence<T> data;
    fdds::SampleInfoSeq infos;
    while (reader->take(data, infos) == ReturnCode_t::RETCODE_OK) {
      const std::int64_t now = WallNowNs();
      for (fdds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
        if (infos[i].valid_data) target_->PushRaw(&data[i], now, WriterNumber(infos[i].publication_handle));
      }
      reader->return_loan(data, infos);
    }
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& status) override {
    const auto total = static_cast<std::uint64_t>(status.total_count);
    if (total == 1 || total % 100 == 0) {
      spdlog::warn("dds: stale input on '{}': deadline missed {} time(s)", target_->topic(), total);
    }
    target_->NoteDeadlineMissed(total);
  }

 private:
  std::mutex mutex_;
  std::shared_ptr<ReaderBase> target_;
};

using ListenerFactory = std::function<std::unique_ptr<fdds::DataReaderListener>(std::shared_ptr<ReaderBase>)>;

// The typed listener of every message type.
const std::unordered_map<std::type_index, ListenerFactory>& ListenerTable() {
  static const std::unordered_map<std::type_index, ListenerFactory> table = [] {
    std::unordered_map<std::type_index, ListenerFactory> t;
    auto add = [&t]<class T>() {
      t.emplace(std::type_index(typeid(T)), [](std::shared_ptr<ReaderBase> r) -> std::unique_ptr<fdds::DataReaderListener> {
        return std::make_unique<ForwardingListener<T>>(std::move(r));
      });
    };
    add.operator()<msg::PlantReference>();
    add.operator()<msg::AssetReference>();
    add.operator()<msg::AssetMeasurement>();
    add.operator()<msg::PlantMeasurement>();
    add.operator()<msg::MeterSample>();
    add.operator()<msg::GridFrequency>();
    add.operator()<msg::OperatorCommand>();
    add.operator()<msg::AssetDiagnostics>();
    add.operator()<msg::PlantDiagnostics>();
    add.operator()<msg::Lifecycle>();
    return t;
  }();
  return table;
}

// The builtin plugins of Fast DDS 2.x, configured by participant properties with file:// URIs (an absolute path gives file:///...).
void AddSecurityProperties(const DdsSecurityFiles& f, fdds::DomainParticipantQos& pqos) {
  auto uri = [](const std::string& path) { return "file://" + std::filesystem::absolute(path).string(); };
  auto& props = pqos.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.identity_certificate));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

void DdsBusOptions::Validate() const {
  if (domain_id < 0 || domain_id > kMaxDomainId) {
    throw std::invalid_argument("DdsBusOptions: domain_id must be in 0.." + std::to_string(kMaxDomainId) +
                                ", got " + std::to_string(domain_id));
  }
  if (participant_name.empty()) throw std::invalid_argument("DdsBusOptions: participant_name must not be empty");
  if (security.enabled()) {
    for (const std::string* f : {&security.identity_ca, &security.identity_certificate, &security.private_key,
                                 &security.permissions_ca, &security.governance, &security.permissions}) {
      if (!std::filesystem::is_regular_file(*f)) {
        throw std::invalid_argument("DdsBusOptions: security file missing: '" + *f + "'");
      }
    }
  }
}

std::string FindQosProfilesFile() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("HPP_QOS_PROFILES"); env != nullptr && *env != '\0') {
    if (!fs::exists(env)) throw std::runtime_error(std::string("HPP_QOS_PROFILES names a missing file: ") + env);
    return env;
  }
  const std::string dir = ExeDir();
  for (const std::string& candidate : {dir + "/hpp_qos_profiles.xml", dir + "/../bin/hpp_qos_profiles.xml",
                                       std::string(HPP_QOS_PROFILES_SOURCE)}) {
    if (!candidate.empty() && fs::exists(candidate)) return candidate;
  }
  throw std::runtime_error("no QoS profile file found (set HPP_QOS_PROFILES or put hpp_qos_profiles.xml next to " +
                           dir + ")");
}

namespace {

// Keeps the profile's user transports of the kinds `t` asks for (a default descriptor for a kind
// the profile lacks); the builtin transports stay off.
void SelectTransports(DdsTransport t, fdds::DomainParticipantQos& pqos) {
  using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
  using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
  const bool shm = t == DdsTransport::kShm || t == DdsTransport::kBoth;
  const bool udp = t == DdsTransport::kUdp || t == DdsTransport::kBoth;
  auto& list = pqos.transport().user_transports;
  std::vector<std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface>> kept;
  bool have_shm = false, have_udp = false;
  for (const auto& d : list) {
    if (shm && std::dynamic_pointer_cast<SharedMemTransportDescriptor>(d)) {
      kept.push_back(d);
      have_shm = true;
    } else if (udp && std::dynamic_pointer_cast<UDPv4TransportDescriptor>(d)) {
      kept.push_back(d);
      have_udp = true;
    }
  }
  if (shm && !have_shm) kept.push_back(std::make_shared<SharedMemTransportDescriptor>());
  if (udp && !have_udp) kept.push_back(std::make_shared<UDPv4TransportDescriptor>());
  list = kept;
  pqos.transport().use_builtin_transports = false;
}

}  // namespace

DdsTransport ParseDdsTransport(const std::string& name) {
  if (name == "shm") return DdsTransport::kShm;
  if (name == "udp") return DdsTransport::kUdp;
  if (name == "both") return DdsTransport::kBoth;
  throw std::invalid_argument("transport: shm, udp or both expected, got '" + name + "'");
}

// Fast DDS 2.9.1 now and then leaves the DDS Security handshake of a pair of participants
// unfinished for good: both discovered each other, neither ever reports the other authorized,
// and the endpoints they share never match. Measured on the secured 13-process small plant
// (real time, 2 cores): 2 to 3 of 5 runs had such a pair (the same pairs of identities more
// often than chance), with the 1 s start gap, 2.5 s gaps, shared memory or UDP alone, SCHED_FIFO
// or not, with or without rtps/discovery protection in the governance. Deleting the participant
// and creating it anew starts every handshake again, so a participant that waits for matching
// while a discovered secured peer stays unauthenticated for kHandshakeStuckAfter rebuilds
// itself (DdsBus::WaitForMatched), at most kMaxRebuilds times.
constexpr std::chrono::seconds kHandshakeStuckAfter{10};
// The other sign (bus/discovery_repair.h): no match count changed for this long while some are
// missing. In a secured start the peers come up one per second, so every second brings matches
// until the last one has started.
constexpr std::chrono::seconds kNoMatchProgressAfter{15};
constexpr int kMaxRebuilds = 4;

// Which side of a pair is stuck, read in SecurityManager.cpp of 2.9.1 and seen in the logs of a
// failed secured run: the requester of a handshake, once it has the reply, counts the peer as
// authenticated and sends the final message once, best effort; if that message is lost the
// replier waits for it for good (it resends its reply every 500 ms, which the requester ignores).
// So the participant that sees the handshake in progress is often not the one to rebuild: the
// grid, replier to most nodes, rebuilt itself 4 times in that run and found a new stuck pair each
// time (each rebuild redoes all its handshakes at once). Instead it asks the peer: every secured
// participant announces its process id with the process's start time, and the host's boot id
// (participant properties that propagate), and a peer on this host is sent SIGUSR1 (only if
// that pid still has that start time), which makes it create its participant anew while it
// waits for its matches. The peer then redoes only its own handshakes, as requester again.
constexpr std::chrono::seconds kAskedPeerGrace{10};  // an asked peer's time to go away
class HandshakeWatch final : public fdds::DomainParticipantListener {
 public:
  using Clock = std::chrono::steady_clock;
  struct Stuck {
    std::string name, guid;
    Clock::duration age{};
    double seconds() const { return std::chrono::duration<double>(age).count(); }
    std::string token, boot_id;  // what the peer announced (dds/repair_request.h), or ""
  };

  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    std::lock_guard lock(mutex_);
    const std::string guid = ToString(info.info.m_guid);
    if (info.status == S::DISCOVERED_PARTICIPANT) {
      // A participant without an identity never authenticates (a stranger): not waited for.
      if (!info.info.identity_token_.is_nil() && !authorized_.count(guid)) {
        pending_.emplace(guid, Entry{info.info.m_participantName.to_string(), Clock::now(),
                                     Property(info.info, kRepairTokenProperty),
                                     Property(info.info, kRepairBootIdProperty)});
      }
    } else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      pending_.erase(guid);
      authorized_.erase(guid);
    }
  }
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    std::lock_guard lock(mutex_);
    const std::string guid = ToString(info.guid);
    const auto it = pending_.find(guid);
    const std::string name = it != pending_.end() ? it->second.name : guid;
    if (it != pending_.end()) pending_.erase(it);  // authorized, or refused for good: no longer in progress
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      authorized_.insert(guid);
    } else {
      refused_.insert(name);
      spdlog::warn("dds: the authentication of participant '{}' ({}) failed", name, guid);
    }
  }
  // The peer whose handshake has been in progress longest; peers in `skip` (asked to rebuild a
  // moment ago) are left out.
  std::optional<Stuck> OldestStuck(const std::set<std::string>& skip) const {
    std::lock_guard lock(mutex_);
    std::optional<Stuck> out;
    const auto now = Clock::now();
    for (const auto& [guid, e] : pending_) {
      if (skip.count(guid) || (out && now - e.since <= out->age)) continue;
      out = Stuck{e.name, guid, now - e.since, e.token, e.boot_id};
    }
    return out;
  }
  void Clear() {
    std::lock_guard lock(mutex_);
    pending_.clear();
    authorized_.clear();
    refused_.clear();
  }
  // For the log of a failed wait: how many peers authenticated, which are in progress, which failed.
  std::string Describe() const {
    std::lock_guard lock(mutex_);
    std::ostringstream o;
    o << authorized_.size() << " peers authenticated";
    const auto now = Clock::now();
    for (const auto& [guid, e] : pending_) {
      o << "; in progress for " << std::chrono::duration<double>(now - e.since).count() << " s: '" << e.name << "'";
    }
    for (const auto& name : refused_) o << "; refused: '" << name << "'";
    return o.str();
  }

 private:
  struct Entry {
    std::string name;
    Clock::time_point since;
    std::string token, boot_id;
  };
  static std::string Property(const eprosima::fastrtps::rtps::ParticipantProxyData& data, const char* name) {
    for (const auto& p : data.m_properties) {
      if (p.first() == name) return p.second();
    }
    return "";
  }
  static std::string ToString(const eprosima::fastrtps::rtps::GUID_t& g) {
    std::ostringstream o;
    o << g.guidPrefix;
    return o.str();
  }
  mutable std::mutex mutex_;
  std::map<std::string, Entry> pending_;
  std::set<std::string> authorized_;
  std::set<std::string> refused_;  // names (guids when not discovered first)
};

struct DdsBus::Impl {
  DdsBusOptions options;
  std::string qos_file;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::map<std::string, fdds::Topic*> topics;
  std::map<std::type_index, fdds::TypeSupport> types;
  struct WriterSlot {
    fdds::DataWriter* writer;
    Bus::EndpointSpec spec;
    std::string profile;
    fdds::DataWriterQos qos;
    std::unique_ptr<MatchCounter> matches;  // only where SendsOnlyToMatched(qos)
  };
  struct ReaderSlot {
    fdds::DataReader* reader;
    Bus::EndpointSpec spec;
    std::string profile;
    fdds::DataReaderQos qos;
    std::unique_ptr<fdds::DataReaderListener> listener;
  };
  fdds::DomainParticipantQos participant_qos;
  HandshakeWatch handshakes;  // listener of the participant: outlives it
  int rebuilds = 0;
  int seen_requests = 0;  // RebuildRequestCount() already answered
  std::map<std::string, std::chrono::steady_clock::time_point> asked;  // peers sent SIGUSR1 (guid)
  std::vector<std::unique_ptr<WriterSlot>> writers;  // stable addresses (DdsRawWriter)
  std::vector<ReaderSlot> readers;
  std::mutex mutex;

  // Participant, publisher and subscriber from participant_qos and the options.
  void CreateParticipant() {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    // The listener only gets the discovery callbacks (participant discovery and authentication
    // are not statuses of the mask); data and matching callbacks stay with the endpoints.
    participant = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain_id), participant_qos,
                                              options.security.enabled() ? &handshakes : nullptr,
                                              fdds::StatusMask::none());
    if (participant == nullptr) {
      throw std::runtime_error("DdsBus: cannot create participant on domain " + std::to_string(options.domain_id) +
                               (options.security.enabled() ? " with the identity " + options.security.identity_certificate +
                                                                 " (certificate, key, governance or permissions refused)"
                                                           : std::string()));
    }
    fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
    fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    for (const auto& p : options.partitions) {
      pub_qos.partition().push_back(p.c_str());
      sub_qos.partition().push_back(p.c_str());
    }
    publisher = participant->create_publisher(pub_qos);
    subscriber = participant->create_subscriber(sub_qos);
    if (publisher == nullptr || subscriber == nullptr) {
      DeleteParticipant();
      throw std::runtime_error("DdsBus: cannot create publisher/subscriber");
    }
  }

  void DeleteParticipant() {
    for (auto& r : readers) {
      if (r.reader != nullptr) r.reader->set_listener(nullptr);
    }
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    participant = nullptr;
    publisher = nullptr;
    subscriber = nullptr;
    topics.clear();
    types.clear();
  }

  fdds::DataWriter* MakeWriter(const WriterSlot& w) {
    fdds::DataWriter* out = publisher->create_datawriter(TopicFor(w.spec), w.qos, w.matches.get());
    if (out == nullptr) {
      throw std::runtime_error("DdsBus: cannot create writer on '" + w.spec.topic + "' (" + w.profile + ")" +
                               (options.security.enabled() ? ": not granted by the permissions?" : ""));
    }
    return out;
  }
  fdds::DataReader* MakeReader(const ReaderSlot& r) {
    fdds::DataReader* out = subscriber->create_datareader(TopicFor(r.spec), r.qos, r.listener.get());
    if (out == nullptr) {
      throw std::runtime_error("DdsBus: cannot create reader on '" + r.spec.topic + "' (" + r.profile + ")" +
                               (options.security.enabled() ? ": not granted by the permissions?" : ""));
    }
    return out;
  }

  // A new participant with the same endpoints: every authentication handshake starts again.
  // The bus's readers keep what they received; nothing has been written yet (before the run).
  void Rebuild() {
    DeleteParticipant();
    handshakes.Clear();
    CreateParticipant();
    for (auto& w : writers) w->writer = MakeWriter(*w);
    for (auto& r : readers) r.reader = MakeReader(r);
  }

  fdds::Topic* TopicFor(const EndpointSpec& spec) {
    auto type_it = types.find(spec.type);
    if (type_it == types.end()) {
      const auto& table = TypeTable();
      auto f = table.find(spec.type);
      if (f == table.end()) {
        throw std::invalid_argument(std::string("DdsBus: no DDS type support for C++ type ") + spec.type.name());
      }
      fdds::TypeSupport ts(f->second());
      if (ts.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("DdsBus: cannot register type " + ts.get_type_name());
      }
      type_it = types.emplace(spec.type, ts).first;
    }
    auto it = topics.find(spec.topic);
    if (it != topics.end()) {
      if (it->second->get_type_name() != type_it->second.get_type_name()) {
        throw std::invalid_argument("DdsBus: topic '" + spec.topic + "' has type " + it->second->get_type_name() +
                                    ", asked for " + type_it->second.get_type_name());
      }
      return it->second;
    }
    fdds::Topic* topic = participant->create_topic(spec.topic, type_it->second.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error("DdsBus: cannot create topic '" + spec.topic + "'");
    topics.emplace(spec.topic, topic);
    return topic;
  }
};

DdsBus::DdsBus(BusConfig config, DdsBusOptions options) : Bus(std::move(config)), impl_(std::make_unique<Impl>()) {
  options.Validate();
  impl_->options = options;
  impl_->qos_file = options.qos_file.empty() ? FindQosProfilesFile() : options.qos_file;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(impl_->qos_file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DdsBus: cannot load QoS profiles from " + impl_->qos_file);
  }
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("hpp_participant", pqos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DdsBus: profile 'hpp_participant' missing in " + impl_->qos_file);
  }
  pqos.name(options.participant_name);
  if (options.participant_id >= 0) pqos.wire_protocol().participant_id = options.participant_id;
  if (options.security.enabled()) {
    AddSecurityProperties(options.security, pqos);
    InstallRebuildRequestHandler();
    pqos.properties().properties().emplace_back(kRepairTokenProperty, ThisProcessToken(), true);
    pqos.properties().properties().emplace_back(kRepairBootIdProperty, BootId(), true);
  }
  if (options.transport != DdsTransport::kProfile) SelectTransports(options.transport, pqos);
  impl_->participant_qos = pqos;
  impl_->CreateParticipant();
  spdlog::debug("dds: participant '{}' on domain {} (QoS {}), gettid cache {}", options.participant_name,
                options.domain_id, impl_->qos_file, ThreadIdCacheActive() ? "active" : "not bound");
}

DdsBus::~DdsBus() {
  if (impl_->participant != nullptr) impl_->DeleteParticipant();
}

static std::string ProfileFor(const BusConfig& config, const EndpointOptions& options) {
  if (config.mode == TimeMode::kRealTime && !options.realtime_qos_profile.empty()) return options.realtime_qos_profile;
  if (!options.qos_profile.empty()) return options.qos_profile;
  return config.mode == TimeMode::kLockstep ? "hpp_lockstep" : "hpp_measurement";
}

std::unique_ptr<RawWriter> DdsBus::CreateRawWriter(const EndpointSpec& spec) {
  std::lock_guard lock(impl_->mutex);
  const std::string profile = ProfileFor(config(), spec.options);
  fdds::DataWriterQos qos;
  if (impl_->publisher->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::invalid_argument("DdsBus: unknown writer QoS profile '" + profile + "' in " + impl_->qos_file);
  }
  qos.reliable_writer_qos().disable_heartbeat_piggyback = impl_->options.disable_heartbeat_piggyback;
  auto slot = std::make_unique<Impl::WriterSlot>(Impl::WriterSlot{nullptr, spec, profile, qos, nullptr});
  if (SendsOnlyToMatched(qos)) slot->matches = std::make_unique<MatchCounter>();
  slot->writer = impl_->MakeWriter(*slot);
  auto raw = std::make_unique<DdsRawWriter>(slot->writer, slot->spec.topic, slot->matches.get());
  impl_->writers.push_back(std::move(slot));
  return raw;
}

void DdsBus::AttachReader(const EndpointSpec& spec, std::shared_ptr<ReaderBase> reader) {
  std::lock_guard lock(impl_->mutex);
  const std::string profile = ProfileFor(config(), spec.options);
  fdds::DataReaderQos qos;
  if (impl_->subscriber->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::invalid_argument("DdsBus: unknown reader QoS profile '" + profile + "' in " + impl_->qos_file);
  }
  // Key filters (EndpointOptions::keys) are applied on arrival by the Reader. A DDS content filter
  // would save the traffic, but writer-side filtering in Fast DDS 2.9 livelocked in GAP processing
  // with 10 filtered readers of one KEEP_ALL writer (measured with bus_bench --plants 10).
  Impl::ReaderSlot slot{nullptr, spec, profile, qos, ListenerTable().at(spec.type)(std::move(reader))};
  slot.reader = impl_->MakeReader(slot);
  impl_->readers.push_back(std::move(slot));
}

bool DdsBus::WaitForMatched(std::chrono::milliseconds timeout) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + timeout;
  // Only before the run: a rejoin wait in the middle of a run keeps its participant (a rebuild
  // would lose the samples in flight). The rebuilds of this process life share one budget.
  DiscoveryRepair repair({kHandshakeStuckAfter, kNoMatchProgressAfter, kMaxRebuilds - impl_->rebuilds}, t0);
  const bool may_rebuild = !run_started() && impl_->options.security.enabled();
  while (true) {
    std::string missing;
    long matched = 0;
    {
      std::lock_guard lock(impl_->mutex);
      for (const auto& w : impl_->writers) {
        fdds::PublicationMatchedStatus st;
        w->writer->get_publication_matched_status(st);
        matched += st.current_count;
        if (missing.empty() && st.current_count < w->spec.options.min_matched) {
          missing = "writer on '" + w->spec.topic + "' has " + std::to_string(st.current_count) + " of " +
                    std::to_string(w->spec.options.min_matched) + " readers";
        }
      }
      for (const auto& r : impl_->readers) {
        fdds::SubscriptionMatchedStatus st;
        r.reader->get_subscription_matched_status(st);
        matched += st.current_count;
        if (missing.empty() && st.current_count < r.spec.options.min_matched) {
          missing = "reader on '" + r.spec.topic + "' has " + std::to_string(st.current_count) + " of " +
                    std::to_string(r.spec.options.min_matched) + " writers";
        }
      }
      if (may_rebuild) {
        const auto now = std::chrono::steady_clock::now();
        // Peers asked a moment ago get kAskedPeerGrace to go away before they count again.
        std::set<std::string> skip;
        for (const auto& [guid, at] : impl_->asked) {
          if (now - at < kAskedPeerGrace) skip.insert(guid);
        }
        const auto oldest = impl_->handshakes.OldestStuck(skip);
        const auto age = oldest ? std::optional(oldest->age) : std::nullopt;
        const int requests = RebuildRequestCount();
        const bool asked_by_peer = requests != impl_->seen_requests;
        impl_->seen_requests = requests;
        const DiscoveryRepair::Cause cause = repair.Poll(now, matched, missing.empty(), age, asked_by_peer);
        const int peer_pid = cause == DiscoveryRepair::Cause::kStuckHandshake && !impl_->asked.count(oldest->guid)
                                 ? SignalablePid(oldest->token, oldest->boot_id)
                                 : 0;
        if (peer_pid > 0) {
          // The peer is a process of ours on this host: it rebuilds, not this participant.
          spdlog::warn("dds: '{}': the security handshake with participant '{}' ({}) has not finished after {:.1f} s "
                       "while {}; asking that process (pid {}) to create its participant anew",
                       impl_->options.participant_name, oldest->name, oldest->guid, oldest->seconds(), missing,
                       peer_pid);
          ::kill(peer_pid, SIGUSR1);
          impl_->asked.emplace(oldest->guid, now);
          continue;
        }
        if (cause != DiscoveryRepair::Cause::kNone) {
          ++impl_->rebuilds;
          if (cause == DiscoveryRepair::Cause::kAskedByPeer) {
            spdlog::warn("dds: '{}': a peer whose security handshake with this participant did not finish asked "
                         "for a new participant while {}; creating this participant anew (rebuild {} of at most {})",
                         impl_->options.participant_name, missing, impl_->rebuilds, kMaxRebuilds);
          } else if (cause == DiscoveryRepair::Cause::kStuckHandshake) {
            spdlog::warn("dds: '{}': the security handshake with participant '{}' ({}) has not finished after {:.1f} s "
                         "while {}; creating this participant anew (rebuild {} of at most {})",
                         impl_->options.participant_name, oldest->name, oldest->guid, oldest->seconds(), missing,
                         impl_->rebuilds, kMaxRebuilds);
          } else {
            spdlog::warn("dds: '{}': no endpoint has matched a new peer for {:.1f} s while {} ({}); creating this "
                         "participant anew (rebuild {} of at most {})",
                         impl_->options.participant_name,
                         std::chrono::duration<double>(repair.since_progress(now)).count(), missing,
                         impl_->handshakes.Describe(), impl_->rebuilds, kMaxRebuilds);
          }
          impl_->Rebuild();
          repair.Rebuilt(std::chrono::steady_clock::now());
          continue;  // the deadline stays
        }
      }
    }
    if (missing.empty()) return true;
    if (StopRequested()) return false;
    if (std::chrono::steady_clock::now() >= deadline) {
      spdlog::error("dds: '{}' not matched after {} ms: {}{}", impl_->options.participant_name, timeout.count(), missing,
                    impl_->options.security.enabled() ? " (" + impl_->handshakes.Describe() + ")" : std::string());
      return false;
    }
    // 20 ms: with dozens of processes starting on 2 cores, a tighter poll only takes CPU from the
    // discovery it waits for.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void DdsBus::RestartDiscovery() {
  std::lock_guard lock(impl_->mutex);
  ++impl_->rebuilds;
  impl_->Rebuild();
}

int DdsBus::discovery_restarts() const { return impl_->rebuilds; }

bool DdsBus::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  std::lock_guard lock(impl_->mutex);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool ok = true;
  for (const auto& w : impl_->writers) {
    // In slices, so that a stop request (bus/stop_signal.h) ends the wait within half a second:
    // a reader whose process was killed never acknowledges (the lease is infinite).
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (w->writer->wait_for_acknowledgments(ToDuration(std::clamp(left, std::chrono::milliseconds(0),
                                                                   std::chrono::milliseconds(500)))) ==
          ReturnCode_t::RETCODE_OK) {
        break;
      }
      if (StopRequested() || left <= std::chrono::milliseconds(0)) {
        if (!StopRequested()) spdlog::error("dds: writer on '{}' not acknowledged within {} ms", w->spec.topic, timeout.count());
        ok = false;
        break;
      }
    }
    if (!ok && StopRequested()) break;
  }
  return ok;
}

}  // namespace hpp
