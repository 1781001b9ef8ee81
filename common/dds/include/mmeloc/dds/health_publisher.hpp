#pragma once
// ServiceHealth at a fixed period (1 Hz by default) from counters the service registers: traffic
// per input and output topic, queue depth, errors and skips, service-specific counters, and the
// process's CPU and memory. Publishes on topics::kHealth with the `health` profile (reliable,
// transient local, keyed by service + instance, so a late monitor gets every instance's last
// report).
//
//   HealthPublisher health(participant, {.service = "tracker", .pad_id = "A"}, pad_partition("A"));
//   health.add_input(events_reader);
//   health.add_output(measurement_writer);
//   health.start();
//   health.set_status(msg::HEALTH_OK, "tracking");
//
// Registered sources are called on the publisher's thread and must outlive it: declare the
// HealthPublisher after the readers and writers it watches, so that it is destroyed first.

#include <mmeloc/msg/ServiceHealth.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mmeloc/dds/node_cli.hpp>
#include <mmeloc/dds/participant.hpp>
#include <mmeloc/dds/shutdown_signal.hpp>
#include <mmeloc/stats/stats.hpp>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace mmeloc::dds {

struct HealthConfig {
  std::string service;  ///< service name, e.g. "tracker"
  std::string pad_id;   ///< pad the instance serves; services of all pads use "airport"
  std::string
      instance;  ///< name within the pad; empty = service. Published as "<pad_id>/<instance>"
  std::chrono::nanoseconds period = std::chrono::seconds(1);  ///< [ns] report period
  /// [ns] how long a secured peer may stay discovered and not authenticated (handshake_watch.hpp)
  std::chrono::nanoseconds handshake_timeout = kHandshakeTimeout;
  /// Called once, on the health thread, with the stalls that warrant a restart
  /// (stall_warrants_restart) when the first is seen. Reports name the peers for as long as any
  /// handshake is stalled, whatever the service's own status: HEALTH_ERROR, or HEALTH_WARN when
  /// only monitors are stalled.
  /// restart_on_stalled_handshake() is what a service passes; empty: report only.
  std::function<void(const std::vector<StalledHandshake>&)> on_handshake_stalled;
};

/// The handler of a service: in its first start it requests its own restart (a new participant
/// handshakes anew with every peer); in its second it asks mmeloc-launch to restart the peers
/// instead (app::kRestartPeerLine); later it only logs.
std::function<void(const std::vector<StalledHandshake>&)> restart_on_stalled_handshake(
    ShutdownSignal& shutdown);
/// The handler of a service that must not restart (the recorder): asks for the peers' restart.
std::function<void(const std::vector<StalledHandshake>&)> restart_peers_on_stalled_handshake();

/// Cumulative traffic of one topic as its source reports it.
struct FlowCounts {
  std::uint64_t count = 0;  ///< samples since start
  std::uint64_t drops = 0;  ///< samples lost, rejected or failed since start
};

class HealthPublisher {
 public:
  /// Creates the health writer in `partition`. Throws DdsError like Participant::make_writer.
  HealthPublisher(Participant& participant, HealthConfig config, std::string_view partition);
  /// Stops (see stop()).
  ~HealthPublisher();
  HealthPublisher(const HealthPublisher&) = delete;
  HealthPublisher& operator=(const HealthPublisher&) = delete;

  void add_input(std::string topic, std::function<FlowCounts()> source);
  void add_output(std::string topic, std::function<FlowCounts()> source);
  /// A reader as input: count = received, drops = lost + rejected.
  template <class T>
  void add_input(const Reader<T>& reader) {
    add_input(reader.topic(), [&reader] {
      const ReaderCounters c = reader.counters();
      return FlowCounts{c.received, c.lost + c.rejected};
    });
  }
  /// A writer as output: count = published, drops = failed.
  template <class T>
  void add_output(const Writer<T>& writer) {
    add_output(writer.topic(), [&writer] {
      const WriterCounters c = writer.counters();
      return FlowCounts{c.published, c.failed};
    });
  }
  /// Also watches `other`'s security handshakes (a service with a second participant); `other`
  /// must outlive this publisher.
  void watch_handshakes_of(const Participant& other);
  /// A service-specific counter, reported by name.
  void add_counter(std::string name, std::function<std::uint64_t()> source);
  /// Samples waiting in the service's own queue.
  void set_queue_depth_source(std::function<std::uint32_t()> source);

  void count_error(std::uint64_t n = 1);
  void count_skip(std::uint64_t n = 1);
  /// Level and short message of the following reports (HEALTH_STARTING until first set).
  void set_status(msg::HealthLevel level, std::string message);

  /// Publishes a first report now and then one per period on the publisher's own thread.
  void start();
  /// Stops the thread and publishes a last report with HEALTH_STOPPING, waiting (bounded) for
  /// reliable readers to acknowledge it. Idempotent.
  void stop();

  /// Waits until `readers` readers have matched the health writer and acknowledged the reports
  /// published so far (call after start()): "the subscribers hear this service", so that it can
  /// publish without losing its first samples. The health writer is created after the service's
  /// data writers, and a participant announces its endpoints in creation order on one reliable
  /// discovery stream, so a monitor that acknowledged a report has also matched, on its side,
  /// every data writer it reads. Together with each data writer's wait_for_matched (the writer's
  /// side), both sides are matched. False on timeout.
  bool wait_until_heard(int readers, std::chrono::nanoseconds timeout) const;

  std::uint64_t reports_published() const;
  const Writer<msg::ServiceHealth>& writer() const { return writer_; }

 private:
  struct Flow {
    std::string topic;
    std::function<FlowCounts()> source;
    std::uint64_t last_count = 0;
  };
  void run();
  void publish_report(std::int64_t now_ns);
  /// Updates the stall alarm; returns the stalls to hand to on_handshake_stalled the first time
  /// one warranting a restart is seen (mutex_ held).
  std::vector<StalledHandshake> check_handshakes();

  HealthConfig config_;
  std::vector<const Participant*> participants_;  // whose handshakes are watched
  std::string handshake_alarm_;  // the peers of the current stall, empty when none
  msg::HealthLevel handshake_alarm_level_ = msg::HEALTH_ERROR;
  bool handshake_stall_handled_ = false;
  Writer<msg::ServiceHealth> writer_;
  const std::int64_t start_ns_;
  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable stop_cv_;
  bool stop_requested_ = false;
  bool started_ = false;
  bool stopped_ = false;
  std::vector<Flow> inputs_;
  std::vector<Flow> outputs_;
  std::vector<std::pair<std::string, std::function<std::uint64_t()>>> counters_;
  std::function<std::uint32_t()> queue_depth_;
  std::uint64_t errors_ = 0;
  std::uint64_t skips_ = 0;
  msg::HealthLevel level_ = msg::HEALTH_STARTING;
  std::string message_;
  std::uint64_t seq_ = 0;
  std::int64_t last_report_ns_ = 0;
  stats::CpuLoadMeter cpu_;
  std::thread thread_;
};

/// [ns] How long a source waits for its subscribers: twice the handshake timeout, so that a
/// handshake that stalled is called so (and the source restarts, see the overload below) before
/// the source gives up waiting and publishes to whoever is there.
inline constexpr std::chrono::nanoseconds kSubscriberWaitTimeout = 2 * kHandshakeTimeout;

/// Waits as `wait` asks (node_cli.hpp), `timeout` at most in all, for a source's data `writers`
/// and its `health` (started), and no longer once `shutdown` is requested (a restart for a stalled
/// handshake). True when everything asked for was matched and heard.
template <class... Writers>
bool wait_for_subscribers(const SubscriberWait& wait, const HealthPublisher& health,
                          std::chrono::nanoseconds timeout, const ShutdownSignal& shutdown,
                          const Writers&... writers) {
  using namespace std::chrono_literals;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
        deadline - std::chrono::steady_clock::now());
    // Short slices so that a shutdown is seen promptly; each slice asks everything again.
    const std::chrono::nanoseconds slice = std::clamp(left, std::chrono::nanoseconds{0},
                                                      std::chrono::nanoseconds{200ms});
    bool ok = true;
    if (wait.subscribers > 0) ok = (writers.wait_for_matched(wait.subscribers, slice) && ...);
    if (ok && wait.monitors > 0) ok = health.wait_until_heard(wait.monitors, slice);
    if (ok) return true;
    if (left <= std::chrono::nanoseconds{0} || shutdown.requested()) return false;
  }
}

}  // namespace mmeloc::dds
