#pragma once
// One DDS participant per process, and typed writers and readers created from the QoS profiles of
// config/qos/mmeloc_qos.xml by name (mmeloc/dds/profiles.hpp). Partitions come from the caller
// (pad_partition()), everything else from the XML.
//
//   mmeloc::dds::Participant participant({.qos_file = file, .domain_id = 3, .name = "tracker"});
//   auto writer = participant.make_writer<msg::DroneMeasurementPubSubType>(
//       topics::kDroneMeasurement, profiles::kEstimate, pad_partition("A"));
//   auto reader = participant.make_reader<msg::EventPacketPubSubType>(
//       topics::kEvents, profiles::kSensorStreamLarge, pad_partition("A"),
//       [&](const msg::EventPacket& packet, const SampleMeta& meta) { ... });
//
// Writers and readers share ownership of the participant's DDS entities, so they may outlive the
// Participant object; the participant is deleted with the last of them.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <functional>
#include <memory>
#include <mmeloc/dds/handshake_watch.hpp>
#include <mmeloc/dds/profiles.hpp>
#include <mutex>
#include <stdexcept>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mmeloc::dds {

/// A DDS entity could not be created (bad QoS file, unknown profile, type clash, ...).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The shipped QoS file, config/qos/mmeloc_qos.xml in the source tree.
std::filesystem::path shipped_qos_file();

/// DDS Security (Fast DDS builtin plugins PKI-DH, Access-Permissions, AES-GCM-GMAC): the files of
/// one participant's identity and rights, as deploy/security/make-certs.sh writes them.
struct SecurityFiles {
  std::filesystem::path identity_ca;           ///< identity CA certificate (PEM)
  std::filesystem::path identity_certificate;  ///< this participant's certificate (PEM)
  std::filesystem::path private_key;           ///< its private key (PEM)
  std::filesystem::path permissions_ca;        ///< permissions CA certificate (PEM)
  std::filesystem::path governance;            ///< signed governance (S/MIME .p7s)
  std::filesystem::path permissions;           ///< signed permissions of this participant (.p7s)

  /// The files of instance `<pad>/<service>` in `dir` (make-certs.sh's names).
  static SecurityFiles in_directory(const std::filesystem::path& dir, const std::string& pad,
                                    const std::string& service);
};

struct ParticipantConfig {
  std::filesystem::path qos_file = shipped_qos_file();  ///< Fast DDS XML profiles file
  std::string profile{profiles::kParticipant};          ///< a profiles::kParticipant* name
  int domain_id = 0;                                    ///< DDS domain, 0..232
  std::string name;  ///< participant name seen in discovery (e.g. "A/tracker"); empty = profile's
  /// Set: the participant authenticates, is access-controlled and encrypts as the governance
  /// says; a missing or unreadable file is an error naming it (the node refuses to start).
  std::optional<SecurityFiles> security = std::nullopt;
  /// [B] this participant's shared-memory segment, which holds its outgoing samples for the
  /// readers on its host; 0 = the profile's (64 MiB in the shipped QoS file, sized for
  /// EventPackets). Fast DDS keeps the whole segment resident, so a participant that publishes
  /// only small samples asks for kSmallShmSegmentBytes instead.
  std::uint32_t shm_segment_bytes = 0;
};

/// [B] Shared-memory segment of a participant whose samples are small (estimates, radar scans,
/// IMU, health: at most a few kB, writer depth <= 8): 8 MiB holds thousands in flight.
inline constexpr std::uint32_t kSmallShmSegmentBytes = 8u << 20;

/// Delivery details of one received sample.
struct SampleMeta {
  std::int64_t source_timestamp_ns = 0;        ///< [ns] wall clock of the writer at write()
  std::int64_t reception_timestamp_ns = 0;     ///< [ns] wall clock of the reader at reception
  std::uint64_t writer_sequence = 0;           ///< RTPS sequence number of the sample in its writer
  std::array<std::uint8_t, 16> writer_guid{};  ///< GUID of the writer (prefix + entity id)
  std::uint64_t lost_total = 0;  ///< samples this reader knows it lost so far (on_sample_lost)
};

struct WriterCounters {
  std::uint64_t published = 0;         ///< successful write() calls
  std::uint64_t failed = 0;            ///< write() calls that returned an error
  std::int32_t matched = 0;            ///< readers matched now
  std::uint64_t deadline_missed = 0;   ///< offered deadline periods missed
  std::uint64_t liveliness_lost = 0;   ///< times the writer's liveliness lapsed
  std::uint64_t incompatible_qos = 0;  ///< readers found with incompatible QoS
};

struct ReaderCounters {
  std::uint64_t received = 0;            ///< valid samples delivered to the callback or take()
  std::uint64_t lost = 0;                ///< samples lost (gaps seen by DDS)
  std::uint64_t rejected = 0;            ///< samples rejected for lack of resources
  std::uint64_t deadline_missed = 0;     ///< requested deadline periods missed
  std::uint64_t liveliness_changes = 0;  ///< writer alive / not-alive transitions
  std::int32_t alive_writers = 0;        ///< writers alive now
  std::int32_t matched = 0;              ///< writers matched now
  std::uint64_t incompatible_qos = 0;    ///< writers found with incompatible QoS
};

namespace detail {

class ParticipantCore;

/// Waitable counters shared by writers and readers: updated on DDS listener threads, waited on
/// by the owner without polling.
class EndpointState {
 public:
  /// Waits until `matched >= n`. False on timeout.
  bool wait_for_matched(int n, std::chrono::nanoseconds timeout) const;
  /// Waits until `received >= n` (readers). False on timeout.
  bool wait_for_received(std::uint64_t n, std::chrono::nanoseconds timeout) const;

  /// Waits until at least `peers` peers have matched so far and none is matched now (a reader:
  /// the writers it heard have all gone). False on timeout.
  bool wait_for_all_unmatched(int peers, std::chrono::nanoseconds timeout) const;

  void set_matched(std::int32_t matched, std::int32_t total_matched);
  void notify();

  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  std::atomic<std::int32_t> matched{0};
  std::atomic<std::int32_t> total_matched{0};  ///< peers matched so far, including gone ones
  std::atomic<std::uint64_t> received{0};
};

class WriterCore final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  WriterCore(std::shared_ptr<ParticipantCore> participant, std::string topic);
  ~WriterCore() override;
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  void attach(eprosima::fastdds::dds::DataWriter* writer) { writer_ = writer; }
  bool write(void* sample);
  WriterCounters counters() const;
  const std::string& topic() const { return topic_; }
  const EndpointState& state() const { return state_; }
  eprosima::fastdds::dds::DataWriter* native() const { return writer_; }

  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::PublicationMatchedStatus& info) override;
  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& status) override;
  void on_offered_incompatible_qos(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& status) override;
  void on_liveliness_lost(eprosima::fastdds::dds::DataWriter* writer,
                          const eprosima::fastdds::dds::LivelinessLostStatus& status) override;

 private:
  std::shared_ptr<ParticipantCore> participant_;
  std::string topic_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  EndpointState state_;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> failed_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> liveliness_lost_{0};
  std::atomic<std::uint64_t> incompatible_qos_{0};
};

class ReaderCore : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderCore(std::shared_ptr<ParticipantCore> participant, std::string topic);
  ~ReaderCore() override;
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  void attach(eprosima::fastdds::dds::DataReader* reader) { reader_ = reader; }
  /// Deletes the DDS reader; no listener call runs after this returns.
  void detach();
  ReaderCounters counters() const;
  const std::string& topic() const { return topic_; }
  const EndpointState& state() const { return state_; }
  eprosima::fastdds::dds::DataReader* native() const { return reader_; }

  /// Takes one sample into `sample` (of the reader's type). False when none is waiting.
  /// Not under the take mutex: a take-mode reader's listener drains nothing, and holding the mutex
  /// here while Fast DDS takes its own reader lock inverts the order on_data_available() uses
  /// (Fast DDS lock, then the mutex): a deadlock on a busy topic.
  bool take_one(void* sample, SampleMeta& meta) {
    const bool taken = take_next(reader_, sample, meta);
    if (taken) {
      state_.notify();  // wakes wait_for_received() in other threads
    }
    return taken;
  }
  /// Blocks until unread data is available or `timeout` passes.
  bool wait_for_data(std::chrono::nanoseconds timeout) const;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override;
  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;
  void on_liveliness_changed(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
  void on_sample_rejected(eprosima::fastdds::dds::DataReader* reader,
                          const eprosima::fastdds::dds::SampleRejectedStatus& status) override;
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override;

 protected:
  /// Callback mode: take every waiting sample (take_next()) and hand it on. Called on a listener
  /// thread with the take mutex held; `reader` is the listener's argument, valid even before
  /// attach() ran.
  virtual void drain(eprosima::fastdds::dds::DataReader* /*reader*/) {}
  /// Takes the next valid sample, skipping instance-state notifications. Take mutex held.
  bool take_next(eprosima::fastdds::dds::DataReader* reader, void* sample, SampleMeta& meta);

 private:
  std::shared_ptr<ParticipantCore> participant_;
  std::string topic_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::mutex take_mutex_;  // serialises drain() and detach()
  bool detached_ = false;  // guarded by take_mutex_
  EndpointState state_;
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> liveliness_changes_{0};
  std::atomic<std::int32_t> alive_writers_{0};
  std::atomic<std::uint64_t> incompatible_qos_{0};
};

template <class T>
class CallbackReaderCore final : public ReaderCore {
 public:
  using Callback = std::function<void(const T&, const SampleMeta&)>;
  CallbackReaderCore(std::shared_ptr<ParticipantCore> participant, std::string topic,
                     Callback callback)
      : ReaderCore(std::move(participant), std::move(topic)), callback_(std::move(callback)) {}
  ~CallbackReaderCore() override { detach(); }

 protected:
  void drain(eprosima::fastdds::dds::DataReader* reader) override {
    SampleMeta meta;
    while (take_next(reader, &sample_, meta)) {
      callback_(sample_, meta);
    }
  }

 private:
  Callback callback_;
  T sample_;  // reused, so sequences keep their capacity between samples
};

template <class T>
class TakeReaderCore final : public ReaderCore {
 public:
  using ReaderCore::ReaderCore;
  ~TakeReaderCore() override { detach(); }
};

}  // namespace detail

/// A typed data writer. Movable; deletes its DDS writer on destruction.
template <class T>
class Writer {
 public:
  using Sample = T;
  Writer() = default;
  explicit Writer(std::unique_ptr<detail::WriterCore> core) : core_(std::move(core)) {}

  /// Publishes one sample. False (and counted as failed) when DDS refuses it.
  bool publish(const T& sample) { return core_->write(const_cast<T*>(&sample)); }
  /// Waits until at least `n` readers are matched. False on timeout.
  bool wait_for_matched(int n, std::chrono::nanoseconds timeout) const {
    return core_->state().wait_for_matched(n, timeout);
  }
  WriterCounters counters() const { return core_->counters(); }
  const std::string& topic() const { return core_->topic(); }
  explicit operator bool() const { return core_ != nullptr; }
  /// The Fast DDS writer, for what this wrapper does not cover (do not delete it).
  eprosima::fastdds::dds::DataWriter* native() const { return core_->native(); }

 private:
  std::unique_ptr<detail::WriterCore> core_;
};

/// A typed data reader: with a callback (called on a DDS listener thread, one sample at a time,
/// never concurrently for one reader) or, without one, polled with take() after wait_for_data().
/// Movable; deletes its DDS reader on destruction, after which the callback is not called again.
template <class T>
class Reader {
 public:
  using Sample = T;
  using Callback = std::function<void(const T&, const SampleMeta&)>;
  Reader() = default;
  explicit Reader(std::unique_ptr<detail::ReaderCore> core) : core_(std::move(core)) {}

  /// Take mode only: takes the oldest waiting sample. False when none is waiting.
  bool take(T& sample, SampleMeta& meta) { return core_->take_one(&sample, meta); }
  bool take(T& sample) {
    SampleMeta meta;
    return take(sample, meta);
  }
  /// Take mode only: waits until a sample is waiting. False on timeout.
  bool wait_for_data(std::chrono::nanoseconds timeout) const {
    return core_->wait_for_data(timeout);
  }
  /// Waits until at least `n` writers are matched. False on timeout.
  bool wait_for_matched(int n, std::chrono::nanoseconds timeout) const {
    return core_->state().wait_for_matched(n, timeout);
  }
  /// Waits until `writers` writers have matched so far and every one has gone since (its writer
  /// deleted, or its participant gone): "the writers are done", for a reader that must hear them
  /// to the end. Samples acknowledged before a writer went were delivered first. False on timeout.
  bool wait_for_writers_gone(int writers, std::chrono::nanoseconds timeout) const {
    return core_->state().wait_for_all_unmatched(writers, timeout);
  }
  /// Waits until `counters().received >= n` (samples delivered to the callback, or taken in take
  /// mode). False on timeout.
  bool wait_for_received(std::uint64_t n, std::chrono::nanoseconds timeout) const {
    return core_->state().wait_for_received(n, timeout);
  }
  ReaderCounters counters() const { return core_->counters(); }
  const std::string& topic() const { return core_->topic(); }
  explicit operator bool() const { return core_ != nullptr; }
  eprosima::fastdds::dds::DataReader* native() const { return core_->native(); }

 private:
  std::unique_ptr<detail::ReaderCore> core_;
};

/// The process's DDS participant (RAII). Loads the QoS XML file, creates the participant from a
/// named profile, and hands out writers and readers. Topics are created once per name and reused;
/// types are registered once. Thread-safe.
class Participant {
 public:
  /// Throws DdsError (naming the file or profile) when the file does not load or the profile is
  /// missing. FASTRTPS_DEFAULT_PROFILES_FILE is not needed.
  explicit Participant(const ParticipantConfig& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) noexcept = default;
  Participant& operator=(Participant&&) noexcept = default;

  /// A writer on `topic` with the data_writer profile `writer_profile`, in `partition` ("" = the
  /// default partition). `PubSubType` is a fastddsgen XPubSubType; the sample type is its ::type.
  template <class PubSubType>
  Writer<typename PubSubType::type> make_writer(std::string_view topic,
                                                std::string_view writer_profile,
                                                std::string_view partition) {
    auto core = std::make_unique<detail::WriterCore>(core_, std::string(topic));
    create_writer(*core, topic, type_factory<PubSubType>(), writer_profile, partition);
    return Writer<typename PubSubType::type>(std::move(core));
  }

  /// A reader calling `callback` for every sample (on a DDS listener thread).
  template <class PubSubType>
  Reader<typename PubSubType::type> make_reader(
      std::string_view topic, std::string_view reader_profile, std::string_view partition,
      typename Reader<typename PubSubType::type>::Callback callback) {
    using T = typename PubSubType::type;
    if (!callback) {
      throw DdsError("make_reader: empty callback for topic " + std::string(topic));
    }
    auto core = std::make_unique<detail::CallbackReaderCore<T>>(core_, std::string(topic),
                                                                std::move(callback));
    create_reader(*core, topic, type_factory<PubSubType>(), reader_profile, partition);
    return Reader<T>(std::move(core));
  }

  /// A reader in take mode (Reader::wait_for_data() + Reader::take()).
  template <class PubSubType>
  Reader<typename PubSubType::type> make_reader(std::string_view topic,
                                                std::string_view reader_profile,
                                                std::string_view partition) {
    using T = typename PubSubType::type;
    auto core = std::make_unique<detail::TakeReaderCore<T>>(core_, std::string(topic));
    create_reader(*core, topic, type_factory<PubSubType>(), reader_profile, partition);
    return Reader<T>(std::move(core));
  }

  /// Loads a Fast DDS XML profiles file into the process's profile manager (the constructor does
  /// this for its own file; use it for additional files). Throws DdsError if it does not load.
  static void load_profiles(const std::filesystem::path& file);

  int domain_id() const;
  /// Secured peers discovered at least `timeout` ago whose security handshake has not completed
  /// (handshake_watch.hpp); always empty without security.
  std::vector<StalledHandshake> stalled_handshakes(std::chrono::nanoseconds timeout) const;
  /// The Fast DDS participant, for what this wrapper does not cover (do not delete it).
  eprosima::fastdds::dds::DomainParticipant* native() const;

 private:
  using TypeFactory = std::function<eprosima::fastdds::dds::TypeSupport()>;
  template <class PubSubType>
  static TypeFactory type_factory() {
    return [] { return eprosima::fastdds::dds::TypeSupport(new PubSubType()); };
  }
  void create_writer(detail::WriterCore& core, std::string_view topic, const TypeFactory& type,
                     std::string_view profile, std::string_view partition);
  void create_reader(detail::ReaderCore& core, std::string_view topic, const TypeFactory& type,
                     std::string_view profile, std::string_view partition);

  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace mmeloc::dds
