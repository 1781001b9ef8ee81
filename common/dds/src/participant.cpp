#include <spdlog/spdlog.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <map>
#include <mmeloc/dds/participant.hpp>
#include <sstream>
#include <system_error>

#include <unistd.h>  // access()

namespace mmeloc::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::filesystem::path shipped_qos_file() { return MMELOC_SHIPPED_QOS_FILE; }

namespace {

constexpr int kMaxDomainId = 232;  // highest id the RTPS port mapping allows with default ports
// How long a reliable writer being deleted waits for its readers' acknowledgements: a few
// heartbeat periods (20-200 ms in the shipped profiles) and a retransmission, bounded so that a reader
// that died unannounced delays a shutdown by at most this much.
const eprosima::fastrtps::Duration_t kFinalAckTimeout{1, 0};  // [s, ns]

const char* policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "durability";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "destination order";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    default:
      return "other";
  }
}

std::chrono::nanoseconds clamp_timeout(std::chrono::nanoseconds timeout) {
  return std::max(timeout, std::chrono::nanoseconds::zero());
}

}  // namespace

namespace {

// The builtin plugins' property names (Fast DDS security documentation, 2.9).
void add_security_properties(const SecurityFiles& f, fdds::DomainParticipantQos& qos) {
  auto uri = [](const std::filesystem::path& p, const char* role) {
    std::error_code ec;
    const auto abs = std::filesystem::absolute(p, ec);
    if (ec || !std::filesystem::is_regular_file(abs, ec) || ::access(abs.c_str(), R_OK) != 0) {
      throw DdsError(std::string("DDS security: ") + role + " '" + p.string() +
                     "' is missing or unreadable (create the airport's certificates with "
                     "deploy/security/make-certs.sh)");
    }
    return "file://" + abs.string();  // Fast DDS wants file:// + path (file:///tmp/... absolute)
  };
  auto& props = qos.properties().properties();
  auto add = [&props](std::string name, std::string value) {
    props.emplace_back(std::move(name), std::move(value));
  };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca, "identity CA"));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate",
      uri(f.identity_certificate, "identity certificate"));
  add("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key, "private key"));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca",
      uri(f.permissions_ca, "permissions CA"));
  add("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance, "governance"));
  add("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions, "permissions"));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// The profile's shared-memory transport with another segment size. The descriptor is shared by
// every participant made from the profile, so it is copied, not changed.
void set_shm_segment(std::uint32_t bytes, fdds::DomainParticipantQos& qos) {
  for (auto& t : qos.transport().user_transports) {
    if (const auto shm =
            std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) {
      auto mine = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(*shm);
      mine->segment_size(bytes);
      t = mine;
    }
  }
}

}  // namespace

SecurityFiles SecurityFiles::in_directory(const std::filesystem::path& dir, const std::string& pad,
                                          const std::string& service) {
  const std::string who = pad + "_" + service;
  return {dir / "identity_ca.pem",        dir / ("identity_" + who + ".pem"),
          dir / ("identity_" + who + ".key"), dir / "permissions_ca.pem",
          dir / "governance.p7s",         dir / ("permissions_" + who + ".p7s")};
}

namespace {

// Feeds a secured participant's HandshakeWatch from the library's discovery and authentication
// callbacks (both on the discovery thread).
class SecureDiscoveryListener final : public fdds::DomainParticipantListener {
 public:
  explicit SecureDiscoveryListener(HandshakeWatch& watch) : watch_(watch) {}

  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string guid = text(info.info.m_guid);
    switch (info.status) {
      case Info::DISCOVERED_PARTICIPANT:
      case Info::CHANGED_QOS_PARTICIPANT:  // a name first announced late is filled in
        watch_.discovered(guid, info.info.m_participantName.to_string(),
                          HandshakeWatch::Clock::now());
        break;
      case Info::REMOVED_PARTICIPANT:
      case Info::DROPPED_PARTICIPANT:
        watch_.removed(guid);
        break;
      default:
        break;
    }
  }

  void onParticipantAuthentication(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    const std::string guid = text(info.guid);
    if (info.status == Info::AUTHORIZED_PARTICIPANT) {
      const auto done = watch_.authorized(guid, HandshakeWatch::Clock::now());
      const double took_s = std::chrono::duration<double>(done.took).count();
      // A handshake is three messages and a few ECDSA / DH operations, milliseconds; a slow one
      // says the machine is overloaded or messages were lost and resent.
      if (took_s > 1.0) {
        spdlog::info("dds: security handshake with {} took {:.1f} s", done.peer, took_s);
      } else {
        spdlog::debug("dds: security handshake with {} took {:.3f} s", done.peer, took_s);
      }
    } else {
      watch_.refused(guid, HandshakeWatch::Clock::now());
      spdlog::warn("dds: participant {} failed authentication (no or invalid certificates)", guid);
    }
  }

 private:
  static std::string text(const eprosima::fastrtps::rtps::GUID_t& guid) {
    std::ostringstream s;
    s << guid;
    return s.str();
  }
  HandshakeWatch& watch_;
};

}  // namespace

namespace detail {

/// The DDS participant and the entities shared by all writers and readers of a process.
class ParticipantCore {
 public:
  explicit ParticipantCore(const ParticipantConfig& config) : domain_id_(config.domain_id) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    // Loading a file a second time is a no-op in the profile manager, so one call per participant
    // is cheap and keeps the file an explicit input of every process.
    Participant::load_profiles(config.qos_file);
    if (config.domain_id < 0 || config.domain_id > kMaxDomainId) {
      throw DdsError("DDS domain id out of range 0.." + std::to_string(kMaxDomainId) + ": " +
                     std::to_string(config.domain_id));
    }
    fdds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(config.profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw DdsError("participant profile '" + config.profile + "' not found in " +
                     config.qos_file.string());
    }
    if (!config.name.empty()) {
      qos.name(config.name);  // identity, not QoS: shown by discovery tools and the monitor
    }
    if (config.security) add_security_properties(*config.security, qos);
    if (config.shm_segment_bytes > 0) set_shm_segment(config.shm_segment_bytes, qos);
    if (config.security) listener_ = std::make_unique<SecureDiscoveryListener>(handshakes_);
    // No status is routed to the participant listener: entities have listeners of their own, and
    // discovery and authentication callbacks are not masked.
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(config.domain_id),
                                               qos, listener_.get(), fdds::StatusMask::none());
    if (participant_ == nullptr) {
      throw DdsError("cannot create DDS participant with profile '" + config.profile +
                     "' in domain " + std::to_string(config.domain_id));
    }
    spdlog::debug("dds: participant '{}' profile '{}' domain {}", config.name, config.profile,
                  config.domain_id);
  }

  ~ParticipantCore() {
    // Writers and readers hold this core, so only topics, publishers and subscribers are left.
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  const HandshakeWatch& handshakes() const { return handshakes_; }

  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  fdds::DataWriter* create_writer(std::string_view topic_name,
                                  const std::function<fdds::TypeSupport()>& type,
                                  std::string_view profile, std::string_view partition,
                                  fdds::DataWriterListener* listener) {
    std::lock_guard<std::mutex> lock(mutex_);
    fdds::Topic* topic = find_or_create_topic(topic_name, type);
    fdds::Publisher* publisher = find_or_create_publisher(partition);
    fdds::DataWriter* writer = publisher->create_datawriter_with_profile(
        topic, std::string(profile), listener, fdds::StatusMask::all());
    if (writer == nullptr) {
      throw DdsError("cannot create writer on '" + std::string(topic_name) +
                     "' with data_writer profile '" + std::string(profile) +
                     "' (missing from the QoS file?)");
    }
    return writer;
  }

  fdds::DataReader* create_reader(std::string_view topic_name,
                                  const std::function<fdds::TypeSupport()>& type,
                                  std::string_view profile, std::string_view partition,
                                  fdds::DataReaderListener* listener) {
    std::lock_guard<std::mutex> lock(mutex_);
    fdds::Topic* topic = find_or_create_topic(topic_name, type);
    fdds::Subscriber* subscriber = find_or_create_subscriber(partition);
    fdds::DataReader* reader = subscriber->create_datareader_with_profile(
        topic, std::string(profile), listener, fdds::StatusMask::all());
    if (reader == nullptr) {
      throw DdsError("cannot create reader on '" + std::string(topic_name) +
                     "' with data_reader profile '" + std::string(profile) +
                     "' (missing from the QoS file?)");
    }
    return reader;
  }

  // Fast DDS 2.9 hands out the parent only as `const Publisher*` / `const Subscriber*`, while the
  // deleting calls are non-const; the parents are ours (created above), so casting is safe.
  void delete_writer(fdds::DataWriter* writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const_cast<fdds::Publisher*>(writer->get_publisher())->delete_datawriter(writer) !=
        ReturnCode_t::RETCODE_OK) {
      spdlog::error("dds: cannot delete writer on '{}'", writer->get_topic()->get_name());
    }
  }

  void delete_reader(fdds::DataReader* reader) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const_cast<fdds::Subscriber*>(reader->get_subscriber())->delete_datareader(reader) !=
        ReturnCode_t::RETCODE_OK) {
      spdlog::error("dds: cannot delete reader on '{}'",
                    reader->get_topicdescription()->get_name());
    }
  }

  int domain_id() const { return domain_id_; }
  fdds::DomainParticipant* native() const { return participant_; }

 private:
  fdds::Topic* find_or_create_topic(std::string_view name,
                                    const std::function<fdds::TypeSupport()>& type) {
    fdds::TypeSupport support = type();
    const std::string type_name = support.get_type_name();
    if (auto it = topics_.find(name); it != topics_.end()) {
      if (it->second->get_type_name() != type_name) {
        throw DdsError("topic '" + std::string(name) + "' exists with type " +
                       it->second->get_type_name() + ", not " + type_name);
      }
      return it->second;
    }
    if (participant_->find_type(type_name).empty() &&
        support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type_name);
    }
    fdds::Topic* topic =
        participant_->create_topic(std::string(name), type_name, fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) {
      throw DdsError("cannot create topic '" + std::string(name) + "' of type " + type_name);
    }
    topics_.emplace(std::string(name), topic);
    return topic;
  }

  fdds::Publisher* find_or_create_publisher(std::string_view partition) {
    if (auto it = publishers_.find(partition); it != publishers_.end()) {
      return it->second;
    }
    // Partitions belong to publishers and subscribers in DDS, not to writers and readers, so one
    // publisher (subscriber) per partition; its QoS is the default apart from the partition.
    fdds::PublisherQos qos = participant_->get_default_publisher_qos();
    if (!partition.empty()) {
      qos.partition().push_back(std::string(partition).c_str());
    }
    fdds::Publisher* publisher = participant_->create_publisher(qos);
    if (publisher == nullptr) {
      throw DdsError("cannot create publisher in partition '" + std::string(partition) + "'");
    }
    publishers_.emplace(std::string(partition), publisher);
    return publisher;
  }

  fdds::Subscriber* find_or_create_subscriber(std::string_view partition) {
    if (auto it = subscribers_.find(partition); it != subscribers_.end()) {
      return it->second;
    }
    fdds::SubscriberQos qos = participant_->get_default_subscriber_qos();
    if (!partition.empty()) {
      qos.partition().push_back(std::string(partition).c_str());
    }
    fdds::Subscriber* subscriber = participant_->create_subscriber(qos);
    if (subscriber == nullptr) {
      throw DdsError("cannot create subscriber in partition '" + std::string(partition) + "'");
    }
    subscribers_.emplace(std::string(partition), subscriber);
    return subscriber;
  }

  int domain_id_;
  HandshakeWatch handshakes_;  // before the listener and the participant, which report into it
  std::unique_ptr<SecureDiscoveryListener> listener_;
  fdds::DomainParticipant* participant_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*, std::less<>> topics_;
  std::map<std::string, fdds::Publisher*, std::less<>> publishers_;
  std::map<std::string, fdds::Subscriber*, std::less<>> subscribers_;
};

// ---- EndpointState ------------------------------------------------------------------------------

bool EndpointState::wait_for_matched(int n, std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex);
  return changed.wait_for(lock, clamp_timeout(timeout), [&] { return matched.load() >= n; });
}

bool EndpointState::wait_for_received(std::uint64_t n, std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex);
  return changed.wait_for(lock, clamp_timeout(timeout), [&] { return received.load() >= n; });
}

void EndpointState::set_matched(std::int32_t value, std::int32_t total) {
  matched.store(value);
  total_matched.store(total);
  notify();
}

bool EndpointState::wait_for_all_unmatched(int peers, std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex);
  return changed.wait_for(lock, clamp_timeout(timeout), [&] {
    return total_matched.load() >= std::max(peers, 1) && matched.load() == 0;
  });
}

void EndpointState::notify() {
  // Taking the mutex orders the counter update before a waiter's predicate check, so no wake-up
  // is lost between its check and its wait.
  { std::lock_guard<std::mutex> lock(mutex); }
  changed.notify_all();
}

// ---- WriterCore ---------------------------------------------------------------------------------

WriterCore::WriterCore(std::shared_ptr<ParticipantCore> participant, std::string topic)
    : participant_(std::move(participant)), topic_(std::move(topic)) {}

WriterCore::~WriterCore() {
  if (writer_ != nullptr) {
    writer_->set_listener(nullptr);
    // Fast DDS deletes a writer at once, with its unacknowledged samples: a process that writes
    // its last sample and exits would lose it for a reliable reader that had not yet received it.
    // A bounded wait (returns at once when everything is acknowledged, or nothing is matched)
    // keeps "reliable" true up to the end of a writer's life.
    if (state_.matched.load() > 0 &&
        writer_->get_qos().reliability().kind == fdds::RELIABLE_RELIABILITY_QOS) {
      writer_->wait_for_acknowledgments(kFinalAckTimeout);
    }
    participant_->delete_writer(writer_);
  }
}

bool WriterCore::write(void* sample) {
  if (writer_->write(sample)) {
    published_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  failed_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

WriterCounters WriterCore::counters() const {
  WriterCounters c;
  c.published = published_.load();
  c.failed = failed_.load();
  c.matched = state_.matched.load();
  c.deadline_missed = deadline_missed_.load();
  c.liveliness_lost = liveliness_lost_.load();
  c.incompatible_qos = incompatible_qos_.load();
  return c;
}

void WriterCore::on_publication_matched(fdds::DataWriter* /*writer*/,
                                        const fdds::PublicationMatchedStatus& info) {
  state_.set_matched(info.current_count, info.total_count);
}

void WriterCore::on_offered_deadline_missed(fdds::DataWriter* /*writer*/,
                                            const fdds::OfferedDeadlineMissedStatus& status) {
  deadline_missed_.store(static_cast<std::uint64_t>(status.total_count));
}

void WriterCore::on_offered_incompatible_qos(fdds::DataWriter* /*writer*/,
                                             const fdds::OfferedIncompatibleQosStatus& status) {
  incompatible_qos_.store(static_cast<std::uint64_t>(status.total_count));
  spdlog::warn("dds: writer on '{}' found a reader with incompatible {} QoS", topic_,
               policy_name(status.last_policy_id));
}

void WriterCore::on_liveliness_lost(fdds::DataWriter* /*writer*/,
                                    const fdds::LivelinessLostStatus& status) {
  liveliness_lost_.store(static_cast<std::uint64_t>(status.total_count));
}

// ---- ReaderCore ---------------------------------------------------------------------------------

ReaderCore::ReaderCore(std::shared_ptr<ParticipantCore> participant, std::string topic)
    : participant_(std::move(participant)), topic_(std::move(topic)) {}

ReaderCore::~ReaderCore() { detach(); }

void ReaderCore::detach() {
  if (reader_ == nullptr) {
    return;
  }
  reader_->set_listener(nullptr);
  {
    // Waits for a callback in progress; one that starts later sees detached_ and returns.
    std::lock_guard<std::mutex> lock(take_mutex_);
    detached_ = true;
  }
  // Deleting the reader removes it from the receive threads, so no listener call follows.
  participant_->delete_reader(reader_);
  reader_ = nullptr;
}

bool ReaderCore::take_next(fdds::DataReader* reader, void* sample, SampleMeta& meta) {
  fdds::SampleInfo info;
  while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) {
      continue;  // instance state change (e.g. a writer went away), no data
    }
    meta.source_timestamp_ns = info.source_timestamp.to_ns();
    meta.reception_timestamp_ns = info.reception_timestamp.to_ns();
    meta.writer_sequence = info.sample_identity.sequence_number().to64long();
    const auto& guid = info.sample_identity.writer_guid();
    std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value),
              meta.writer_guid.begin());
    std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value),
              meta.writer_guid.begin() + 12);
    meta.lost_total = lost_.load();
    state_.received.fetch_add(1);
    return true;
  }
  return false;
}

bool ReaderCore::wait_for_data(std::chrono::nanoseconds timeout) const {
  const auto ns = clamp_timeout(timeout).count();
  const eprosima::fastrtps::Duration_t duration(static_cast<std::int32_t>(ns / 1'000'000'000),
                                                static_cast<std::uint32_t>(ns % 1'000'000'000));
  return reader_->wait_for_unread_message(duration);
}

ReaderCounters ReaderCore::counters() const {
  ReaderCounters c;
  c.received = state_.received.load();
  c.lost = lost_.load();
  c.rejected = rejected_.load();
  c.deadline_missed = deadline_missed_.load();
  c.liveliness_changes = liveliness_changes_.load();
  c.alive_writers = alive_writers_.load();
  c.matched = state_.matched.load();
  c.incompatible_qos = incompatible_qos_.load();
  return c;
}

void ReaderCore::on_data_available(fdds::DataReader* reader) {
  {
    std::lock_guard<std::mutex> lock(take_mutex_);
    if (detached_) {
      return;
    }
    drain(reader);
  }
  state_.notify();
}

void ReaderCore::on_subscription_matched(fdds::DataReader* /*reader*/,
                                         const fdds::SubscriptionMatchedStatus& info) {
  state_.set_matched(info.current_count, info.total_count);
}

void ReaderCore::on_requested_deadline_missed(fdds::DataReader* /*reader*/,
                                              const fdds::RequestedDeadlineMissedStatus& status) {
  deadline_missed_.store(static_cast<std::uint64_t>(status.total_count));
}

void ReaderCore::on_liveliness_changed(fdds::DataReader* /*reader*/,
                                       const fdds::LivelinessChangedStatus& status) {
  alive_writers_.store(status.alive_count);
  liveliness_changes_.fetch_add(1);
}

void ReaderCore::on_sample_rejected(fdds::DataReader* /*reader*/,
                                    const fdds::SampleRejectedStatus& status) {
  rejected_.store(static_cast<std::uint64_t>(status.total_count));
}

void ReaderCore::on_requested_incompatible_qos(fdds::DataReader* /*reader*/,
                                               const fdds::RequestedIncompatibleQosStatus& status) {
  incompatible_qos_.store(static_cast<std::uint64_t>(status.total_count));
  spdlog::warn("dds: reader on '{}' found a writer with incompatible {} QoS", topic_,
               policy_name(status.last_policy_id));
}

void ReaderCore::on_sample_lost(fdds::DataReader* /*reader*/,
                                const fdds::SampleLostStatus& status) {
  lost_.store(static_cast<std::uint64_t>(status.total_count));
}

}  // namespace detail

// ---- Participant --------------------------------------------------------------------------------

Participant::Participant(const ParticipantConfig& config)
    : core_(std::make_shared<detail::ParticipantCore>(config)) {}

Participant::~Participant() = default;

void Participant::create_writer(detail::WriterCore& core, std::string_view topic,
                                const TypeFactory& type, std::string_view profile,
                                std::string_view partition) {
  core.attach(core_->create_writer(topic, type, profile, partition, &core));
}

void Participant::create_reader(detail::ReaderCore& core, std::string_view topic,
                                const TypeFactory& type, std::string_view profile,
                                std::string_view partition) {
  core.attach(core_->create_reader(topic, type, profile, partition, &core));
}

void Participant::load_profiles(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw DdsError("QoS file not found: " + file.string());
  }
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file.string()) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("QoS file does not load as Fast DDS XML profiles: " + file.string());
  }
}

int Participant::domain_id() const { return core_->domain_id(); }

std::vector<StalledHandshake> Participant::stalled_handshakes(
    std::chrono::nanoseconds timeout) const {
  return core_->handshakes().stalled(HandshakeWatch::Clock::now(), timeout);
}

eprosima::fastdds::dds::DomainParticipant* Participant::native() const { return core_->native(); }

}  // namespace mmeloc::dds
