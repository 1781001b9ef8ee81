// EventPacket publishing over DDS to a subscriber in another process, with the event-driver's and
// the tracker's QoS profiles (sensor_stream_large) and the pad's participant profile: packets at
// 1 kHz carrying ~3 M events/s of the simulated indoor default (or a synthetic stream at a chosen
// rate), for a few seconds. Prints, per run and as medians over the runs: packets sent, received,
// lost (by header sequence number), latency from the slice being complete (Header
// t_source_complete_ns) to the subscriber's callback, the publisher's write() time, and the CPU of
// both processes.
//
//   bench_event_dds                       # 3 runs of 5 s, shipped profiles
//   bench_event_dds --runs 1 --stall-ms 300      # subscriber stopped (SIGSTOP) mid-run
//   bench_event_dds --extra-qos bench/event-driver-dds/qos_variants.xml
//       --writer-profile bench_best_effort_async_depth4 --reader-profile bench_best_effort_depth4
//
// The subscriber is this binary in --role subscriber, spawned per run with its stdout on a pipe:
// it prints "ready" once its reader has matched the writer and one result line after SIGTERM.
// --load-threads N spawns a third process spinning N threads, to reproduce a loaded machine.
// Exit status: 0, or 1 if a run without --stall-ms lost packets, 2 on bad options.
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "conversions.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/event_driver/event_driver_params.hpp"
#include "mmeloc/event_driver/sim_camera.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/msg/EventPacketPubSubTypes.h"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"
#include "mmeloc/stats/stats.hpp"

extern char** environ;

using namespace mmeloc;
namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`
namespace ed = mmeloc::event_driver;

namespace {

struct Options {
  std::string role = "publisher";  // publisher | subscriber | load
  double duration_s = 5.0;         // [s] publishing time per run
  int rate_hz = 1000;              // [Hz] packets per second (slice length = 1 / rate)
  std::string source = "sim";      // sim | synthetic
  double events_per_s = 3e6;       // [ev/s] synthetic source
  double sim_start_s = 11.5;       // [s] scenario time of the simulated loop (drone in view)
  double sim_loop_s = 1.0;         // [s] simulated once, then replayed in a loop
  std::string qos_file = mdds::shipped_qos_file().string();
  std::string extra_qos;  // more profiles (variants to compare)
  std::string participant_profile{mdds::profiles::kParticipant};
  std::string writer_profile{mdds::profiles::kSensorStreamLarge};
  std::string reader_profile{mdds::profiles::kSensorStreamLarge};
  int domain = -1;
  // DDS Security (make-certs.sh's folder): publisher as "A/event-driver", subscriber as
  // "A/tracker", in pad A's partition (their permissions); the cost of security on this stream.
  std::string security_dir;
  std::string partition;
  int runs = 3;
  int load_threads = 0;
  int stall_ms = 0;      // [ms] subscriber stopped with SIGSTOP this long, mid-run
  double drain_s = 2.0;  // [s] at most, waiting for acknowledgements after the last packet
};

std::string source_path(const std::string& rel) {
  return std::string(MMELOC_SOURCE_DIR) + "/" + rel;
}

// ------------------------------------------------------------------------------------ children

/// A child process (this binary in another role) with its stdout on a pipe.
class Child {
 public:
  Child(const std::vector<std::string>& argv, bool capture) {
    int fds[2] = {-1, -1};
    if (capture && pipe(fds) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (capture) {
      posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
      posix_spawn_file_actions_addclose(&actions, fds[0]);
      posix_spawn_file_actions_addclose(&actions, fds[1]);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, "/proc/self/exe", &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (capture) close(fds[1]);
    if (rc != 0) {
      if (capture) close(fds[0]);
      throw std::runtime_error(std::string("posix_spawn: ") + std::strerror(rc));
    }
    out_fd_ = capture ? fds[0] : -1;
  }
  ~Child() {
    if (!reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_fd_ >= 0) close(out_fd_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void signal(int sig) const { kill(pid_, sig); }

  /// Next line of the child's stdout, waiting at most `timeout`; nullopt on timeout or EOF.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd fd{out_fd_, POLLIN, 0};
      if (poll(&fd, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char chunk[4096];
      const ssize_t n = read(out_fd_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  bool reaped_ = false;
};

mdds::ParticipantConfig participant_config(const Options& o, const std::string& name) {
  if (!o.extra_qos.empty()) mdds::Participant::load_profiles(o.extra_qos);
  mdds::ParticipantConfig c{.qos_file = o.qos_file,
                            .profile = o.participant_profile,
                            .domain_id = o.domain,
                            .name = name,
                            .security = std::nullopt};
  if (!o.security_dir.empty()) {
    const bool publisher = name == "bench/publisher";
    c.security = mdds::SecurityFiles::in_directory(o.security_dir, "A",
                                                   publisher ? "event-driver" : "tracker");
  }
  return c;
}

// ---------------------------------------------------------------------------------- subscriber

/// Subscriber figures, one line "result key=value ..." on stdout.
struct SubscriberResult {
  std::uint64_t received = 0;    // samples delivered
  std::uint64_t unique = 0;      // distinct sequence numbers among them
  std::uint64_t duplicates = 0;  // repeated sequence numbers
  std::uint64_t events = 0;      // events in the packets received
  std::uint64_t dds_lost = 0;    // samples DDS reported lost (on_sample_lost)
  double lat_p50_us = 0, lat_p99_us = 0, lat_max_us = 0;
  double cpu_cores = 0;
};

int run_subscriber(const Options& o) {
  mdds::ShutdownSignal shutdown;  // before any DDS thread; the parent stops us with SIGTERM
  mdds::Participant participant(participant_config(o, "bench/subscriber"));
  std::mutex mutex;
  std::vector<bool> seen;
  SubscriberResult r;
  stats::LatencyHistogram latency;
  std::int64_t first_ns = 0;
  double first_cpu_s = 0;
  auto reader = participant.make_reader<msg::EventPacketPubSubType>(
      mdds::topics::kEvents, o.reader_profile, o.partition,
      [&](const msg::EventPacket& packet, const mdds::SampleMeta&) {
        const std::int64_t now = stats::monotonic_ns();
        std::lock_guard<std::mutex> lock(mutex);
        if (r.received == 0) {
          first_ns = now;
          first_cpu_s = stats::read_process_usage().cpu_seconds;
        }
        ++r.received;
        const std::uint64_t seq = packet.header().seq();
        if (seq >= seen.size()) seen.resize(std::max<std::size_t>(seq + 1, seen.size() * 2));
        if (seen[seq]) {
          ++r.duplicates;
        } else {
          seen[seq] = true;
          ++r.unique;
        }
        r.events += packet.events().size();
        latency.record(static_cast<std::uint64_t>(
            std::max<std::int64_t>(0, now - packet.header().t_source_complete_ns())));
      });
  if (!reader.wait_for_matched(1, std::chrono::seconds(20))) {
    std::fprintf(stderr, "bench_event_dds subscriber: no writer matched in 20 s\n");
    return 1;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  shutdown.wait();
  const double end_cpu_s = stats::read_process_usage().cpu_seconds;
  const std::int64_t end_ns = stats::monotonic_ns();
  const mdds::ReaderCounters counters = reader.counters();
  std::lock_guard<std::mutex> lock(mutex);
  r.dds_lost = counters.lost;
  r.lat_p50_us = static_cast<double>(latency.percentile(0.50)) * 1e-3;
  r.lat_p99_us = static_cast<double>(latency.percentile(0.99)) * 1e-3;
  r.lat_max_us = static_cast<double>(latency.max()) * 1e-3;
  if (r.received > 0 && end_ns > first_ns) {
    r.cpu_cores = (end_cpu_s - first_cpu_s) / (static_cast<double>(end_ns - first_ns) * 1e-9);
  }
  std::printf("result received=%" PRIu64 " unique=%" PRIu64 " duplicates=%" PRIu64
              " events=%" PRIu64 " dds_lost=%" PRIu64
              " lat_p50_us=%.1f lat_p99_us=%.1f lat_max_us=%.1f cpu_cores=%.3f\n",
              r.received, r.unique, r.duplicates, r.events, r.dds_lost, r.lat_p50_us, r.lat_p99_us,
              r.lat_max_us, r.cpu_cores);
  std::fflush(stdout);
  return 0;
}

SubscriberResult parse_result(const std::string& line) {
  SubscriberResult r;
  std::istringstream in(line);
  std::string word;
  in >> word;  // "result"
  while (in >> word) {
    const auto eq = word.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = word.substr(0, eq);
    const std::string value = word.substr(eq + 1);
    if (key == "received") r.received = std::stoull(value);
    if (key == "unique") r.unique = std::stoull(value);
    if (key == "duplicates") r.duplicates = std::stoull(value);
    if (key == "events") r.events = std::stoull(value);
    if (key == "dds_lost") r.dds_lost = std::stoull(value);
    if (key == "lat_p50_us") r.lat_p50_us = std::stod(value);
    if (key == "lat_p99_us") r.lat_p99_us = std::stod(value);
    if (key == "lat_max_us") r.lat_max_us = std::stod(value);
    if (key == "cpu_cores") r.cpu_cores = std::stod(value);
  }
  return r;
}

// ---------------------------------------------------------------------------------------- load

int run_load(const Options& o) {
  mdds::ShutdownSignal shutdown;
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (int i = 0; i < o.load_threads; ++i) {
    threads.emplace_back([&stop] {
      // A CPU hog standing in for the other processes of a loaded machine: spinning is its job.
      volatile std::uint64_t x = 0;
      while (!stop.load(std::memory_order_relaxed)) x = x + 1;
    });
  }
  shutdown.wait();
  stop = true;
  for (auto& t : threads) t.join();
  return 0;
}

// ----------------------------------------------------------------------------------- publisher

/// One loop of slices, converted to EventPacket once (the conversion is the driver's cost, not
/// the transport's); the publisher rewrites only the header and slice bounds.
std::vector<msg::EventPacket> make_packets(const Options& o, std::int64_t slice_us,
                                           double& events_per_s) {
  std::vector<msg::EventPacket> packets;
  const auto count = static_cast<std::size_t>(std::llround(o.sim_loop_s * 1e6 / slice_us));
  std::uint64_t total = 0;
  ed::PacketCounters counters;
  if (o.source == "sim") {
    const ed::EventDriverParams params =
        ed::load_event_driver_params(source_path("config/event-driver/event_driver.yaml"));
    const scenario::World world(
        scenario::load_scenario(source_path("config/scenarios/indoor_default.yaml")), 1);
    const auto cal = geometry::load_calibration(source_path("config/calibration/pad_default.yaml"));
    ed::sim::EventCameraSimulator camera(world, cal, params.sim.camera, 1);
    std::vector<ed::Event> events;
    std::vector<ed::sim::EventLabel> labels;
    std::int64_t t = static_cast<std::int64_t>(std::llround(o.sim_start_s * 1e6));
    camera.simulate(t, t + slice_us, events, labels);  // settles the pixels
    t += slice_us;
    for (std::size_t i = 0; i < count; ++i, t += slice_us) {
      camera.simulate(t, t + slice_us, events, labels);
      // Times relative to the loop start, so the packets can be replayed at any offset.
      for (auto& e : events) e.t_us -= t - static_cast<std::int64_t>(i) * slice_us;
      packets.emplace_back();
      ed::to_msg(static_cast<std::int64_t>(i) * slice_us,
                 static_cast<std::int64_t>(i + 1) * slice_us, events, camera.geometry(), counters,
                 "bench", 0, packets.back());
      total += events.size();
    }
  } else {
    const ed::Geometry geometry{1280, 720};
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<std::uint32_t> x(0, 1279), y(0, 719), p(0, 1);
    const double per_slice = o.events_per_s * static_cast<double>(slice_us) * 1e-6;
    std::vector<ed::Event> events;
    for (std::size_t i = 0; i < count; ++i) {
      const auto n =
          static_cast<std::size_t>(std::llround(per_slice * (i + 1)) - std::llround(per_slice * i));
      events.resize(n);
      std::uniform_int_distribution<std::int64_t> dt(0, slice_us - 1);
      for (auto& e : events) {
        e = ed::Event{};
        e.t_us = static_cast<std::int64_t>(i) * slice_us + dt(rng);
        e.x = static_cast<std::uint16_t>(x(rng));
        e.y = static_cast<std::uint16_t>(y(rng));
        e.p = static_cast<std::uint8_t>(p(rng));
      }
      std::sort(events.begin(), events.end(),
                [](const ed::Event& a, const ed::Event& b) { return a.t_us < b.t_us; });
      packets.emplace_back();
      ed::to_msg(static_cast<std::int64_t>(i) * slice_us,
                 static_cast<std::int64_t>(i + 1) * slice_us, events, geometry, counters, "bench",
                 0, packets.back());
      total += n;
    }
  }
  events_per_s = static_cast<double>(total) / (static_cast<double>(count * slice_us) * 1e-6);
  return packets;
}

struct RunResult {
  std::uint64_t sent = 0, failed = 0, late_ticks = 0, events_sent = 0;
  double write_p50_us = 0, write_p99_us = 0, write_max_us = 0;
  double cpu_cores = 0;
  bool acked = false;
  SubscriberResult sub;
  std::uint64_t lost() const { return sent > sub.unique ? sent - sub.unique : 0; }
};

std::vector<std::string> child_args(const Options& o, const std::string& role,
                                    const std::string& partition) {
  std::vector<std::string> a = {"bench_event_dds",
                                "--role",
                                role,
                                "--domain",
                                std::to_string(o.domain),
                                "--partition",
                                partition,
                                "--qos-file",
                                o.qos_file,
                                "--participant-profile",
                                o.participant_profile,
                                "--reader-profile",
                                o.reader_profile,
                                "--load-threads",
                                std::to_string(o.load_threads)};
  if (!o.extra_qos.empty()) a.insert(a.end(), {"--extra-qos", o.extra_qos});
  if (!o.security_dir.empty()) a.insert(a.end(), {"--security-dir", o.security_dir});
  return a;
}

RunResult run_once(const Options& o, mdds::Participant& participant,
                   std::vector<msg::EventPacket>& packets, int run) {
  RunResult r;
  // A fresh partition per run; with security the one the identities may use.
  const std::string pad = o.security_dir.empty() ? "bench" + std::to_string(run) : "A";
  const std::string partition = mdds::pad_partition(pad);
  Child subscriber(child_args(o, "subscriber", partition), true);
  auto writer = participant.make_writer<msg::EventPacketPubSubType>(mdds::topics::kEvents,
                                                                    o.writer_profile, partition);
  const auto ready = subscriber.read_line(std::chrono::seconds(30));
  if (!ready || *ready != "ready" || !writer.wait_for_matched(1, std::chrono::seconds(10))) {
    throw std::runtime_error("the subscriber did not match within 30 s");
  }

  const std::int64_t slice_ns = 1'000'000'000 / o.rate_hz;
  const auto n = static_cast<std::uint64_t>(std::llround(o.duration_s * o.rate_hz));
  const std::uint64_t stall_begin = o.stall_ms > 0 ? n / 2 : n + 1;
  const std::uint64_t stall_end = stall_begin + static_cast<std::uint64_t>(o.stall_ms) *
                                                    static_cast<std::uint64_t>(o.rate_hz) / 1000;
  stats::LatencyHistogram write_time;
  stats::CpuLoadMeter cpu(stats::monotonic_ns());
  const auto start = std::chrono::steady_clock::now() + std::chrono::milliseconds(10);
  for (std::uint64_t i = 0; i < n; ++i) {
    if (i == stall_begin) subscriber.signal(SIGSTOP);
    if (i == stall_end) subscriber.signal(SIGCONT);
    // The slice [i, i+1) is complete at the end of its period: wait for that instant.
    const auto due = start + std::chrono::nanoseconds(slice_ns * static_cast<std::int64_t>(i + 1));
    std::this_thread::sleep_until(due);
    const std::int64_t complete_ns = stats::monotonic_ns();
    if (std::chrono::steady_clock::now() > due + std::chrono::nanoseconds(slice_ns)) ++r.late_ticks;
    msg::EventPacket& packet = packets[i % packets.size()];
    const std::int64_t begin_ns = static_cast<std::int64_t>(i) * slice_ns;
    packet.header().seq(i);
    packet.header().stamp_ns(begin_ns + slice_ns);
    packet.slice_begin_ns(begin_ns);
    packet.slice_end_ns(begin_ns + slice_ns);
    packet.header().t_source_complete_ns(complete_ns);
    const std::int64_t t0 = stats::monotonic_ns();
    packet.header().t_driver_out_ns(t0);
    if (writer.publish(packet)) {
      ++r.sent;
      r.events_sent += packet.events().size();
    } else {
      ++r.failed;
    }
    write_time.record(static_cast<std::uint64_t>(stats::monotonic_ns() - t0));
  }
  r.cpu_cores = cpu.sample(stats::monotonic_ns());
  if (o.stall_ms > 0 && stall_end >= n) subscriber.signal(SIGCONT);
  // Reliable: until every packet still in the history is acknowledged (bounded). Best effort
  // returns at once; packets in flight over shared memory then get a short grace period.
  eprosima::fastrtps::Duration_t drain(o.drain_s);
  r.acked = writer.native()->wait_for_acknowledgments(drain) == ReturnCode_t::RETCODE_OK;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  subscriber.signal(SIGTERM);
  const auto line = subscriber.read_line(std::chrono::seconds(10));
  if (!line || line->rfind("result ", 0) != 0)
    throw std::runtime_error("no result from the subscriber");
  r.sub = parse_result(*line);
  subscriber.wait();
  r.write_p50_us = static_cast<double>(write_time.percentile(0.50)) * 1e-3;
  r.write_p99_us = static_cast<double>(write_time.percentile(0.99)) * 1e-3;
  r.write_max_us = static_cast<double>(write_time.max()) * 1e-3;
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void print_run(const char* label, const RunResult& r, bool check_events = true) {
  const double loss_pct =
      r.sent ? 100.0 * static_cast<double>(r.lost()) / static_cast<double>(r.sent) : 0;
  // late_ticks: packets the publisher itself sent more than one period late (its thread was not
  // scheduled in time); they then leave back to back.
  std::printf("%-8s sent %6" PRIu64 "  received %6" PRIu64 "  lost %5" PRIu64
              " (%5.2f %%)  dup %" PRIu64 "  dds_lost %" PRIu64 "  failed %" PRIu64
              "  late_ticks %" PRIu64 "\n",
              label, r.sent, r.sub.unique, r.lost(), loss_pct, r.sub.duplicates, r.sub.dds_lost,
              r.failed, r.late_ticks);
  std::printf(
      "%-8s latency p50 %7.1f us  p99 %8.1f us  max %8.1f us | write() p50 %6.1f us  p99 "
      "%7.1f us  max %8.1f us | cpu pub %.3f sub %.3f cores | events %s\n",
      "", r.sub.lat_p50_us, r.sub.lat_p99_us, r.sub.lat_max_us, r.write_p50_us, r.write_p99_us,
      r.write_max_us, r.cpu_cores, r.sub.cpu_cores,
      !check_events                   ? "-"
      : r.sub.events == r.events_sent ? "all received"
                                      : "some missing");
}

int run_publisher(const Options& o) {
  mdds::ShutdownSignal
      shutdown;  // blocks SIGINT/SIGTERM (inherited by the children, who wait on them)
  const std::int64_t slice_us = 1'000'000 / o.rate_hz;
  double events_per_s = 0;
  std::vector<msg::EventPacket> packets = make_packets(o, slice_us, events_per_s);
  std::size_t bytes = 0;
  for (const auto& p : packets) bytes += p.events().size() * sizeof(std::uint64_t);
  std::printf(
      "bench_event_dds: %s source, %.2f M ev/s, %d packets/s of %.1f kB mean; %d run(s) "
      "of %.1f s; writer %s, reader %s, participant %s, domain %d%s\n",
      o.source.c_str(), events_per_s * 1e-6, o.rate_hz,
      static_cast<double>(bytes) / static_cast<double>(packets.size()) * 1e-3, o.runs, o.duration_s,
      o.writer_profile.c_str(), o.reader_profile.c_str(), o.participant_profile.c_str(), o.domain,
      o.stall_ms > 0
          ? (", subscriber stopped " + std::to_string(o.stall_ms) + " ms mid-run").c_str()
          : "");
  std::unique_ptr<Child> load;
  if (o.load_threads > 0) {
    load = std::make_unique<Child>(child_args(o, "load", "pad.none"), false);
    std::printf("bench_event_dds: background load of %d spinning thread(s)\n", o.load_threads);
  }
  mdds::Participant participant(participant_config(o, "bench/publisher"));
  std::vector<RunResult> results;
  for (int run = 0; run < o.runs && !shutdown.requested(); ++run) {
    results.push_back(run_once(o, participant, packets, run));
    print_run(("run " + std::to_string(run + 1)).c_str(), results.back());
    std::fflush(stdout);
  }
  if (load) {
    load->signal(SIGTERM);
    load->wait();
  }
  auto med = [&](auto f) {
    std::vector<double> v;
    for (const auto& r : results) v.push_back(static_cast<double>(f(r)));
    return median(v);
  };
  RunResult m;
  m.sent = static_cast<std::uint64_t>(med([](const RunResult& r) { return r.sent; }));
  m.sub.unique = static_cast<std::uint64_t>(med([](const RunResult& r) { return r.sub.unique; }));
  m.sub.duplicates =
      static_cast<std::uint64_t>(med([](const RunResult& r) { return r.sub.duplicates; }));
  m.sub.dds_lost =
      static_cast<std::uint64_t>(med([](const RunResult& r) { return r.sub.dds_lost; }));
  m.failed = static_cast<std::uint64_t>(med([](const RunResult& r) { return r.failed; }));
  m.late_ticks = static_cast<std::uint64_t>(med([](const RunResult& r) { return r.late_ticks; }));
  m.sub.lat_p50_us = med([](const RunResult& r) { return r.sub.lat_p50_us; });
  m.sub.lat_p99_us = med([](const RunResult& r) { return r.sub.lat_p99_us; });
  m.sub.lat_max_us = med([](const RunResult& r) { return r.sub.lat_max_us; });
  m.write_p50_us = med([](const RunResult& r) { return r.write_p50_us; });
  m.write_p99_us = med([](const RunResult& r) { return r.write_p99_us; });
  m.write_max_us = med([](const RunResult& r) { return r.write_max_us; });
  m.cpu_cores = med([](const RunResult& r) { return r.cpu_cores; });
  m.sub.cpu_cores = med([](const RunResult& r) { return r.sub.cpu_cores; });
  print_run("median", m, false);
  std::uint64_t total_lost = 0;
  for (const auto& r : results) total_lost += r.lost();
  std::printf("bench_event_dds: %" PRIu64 " packet(s) lost in %zu run(s)\n", total_lost,
              results.size());
  return total_lost > 0 && o.stall_ms == 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App cli{"EventPacket over DDS shared memory to another process: loss, latency, CPU"};
  cli.add_option("--role", o.role, "publisher (default) | subscriber | load (internal)");
  cli.add_option("--duration", o.duration_s, "[s] publishing time per run");
  cli.add_option("--rate-hz", o.rate_hz, "[Hz] packets per second")->check(CLI::Range(1, 100000));
  cli.add_option("--source", o.source, "sim (indoor default) | synthetic")
      ->check(CLI::IsMember({"sim", "synthetic"}));
  cli.add_option("--events-per-s", o.events_per_s, "[ev/s] synthetic source rate");
  cli.add_option("--sim-start", o.sim_start_s, "[s] scenario time of the simulated loop");
  cli.add_option("--sim-loop", o.sim_loop_s, "[s] simulated once, replayed in a loop");
  cli.add_option("--qos-file", o.qos_file, "Fast DDS XML profiles");
  cli.add_option("--extra-qos", o.extra_qos, "additional XML profiles (variants)");
  cli.add_option("--participant-profile", o.participant_profile, "participant profile");
  cli.add_option("--writer-profile", o.writer_profile, "data_writer profile");
  cli.add_option("--reader-profile", o.reader_profile, "data_reader profile");
  cli.add_option("--domain", o.domain, "DDS domain (default: from the process id)");
  cli.add_option("--partition", o.partition, "partition (subscriber role)");
  cli.add_option("--runs", o.runs, "runs, each with a fresh subscriber")->check(CLI::Range(1, 100));
  cli.add_option("--load-threads", o.load_threads, "spinning threads in a load process");
  cli.add_option("--stall-ms", o.stall_ms, "[ms] stop the subscriber (SIGSTOP) this long mid-run");
  cli.add_option("--security-dir", o.security_dir,
                 "DDS Security with make-certs.sh's folder (identities A/event-driver, A/tracker)")
      ->check(CLI::ExistingDirectory);
  cli.add_option("--drain", o.drain_s, "[s] at most, waiting for acknowledgements at the end");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  if (o.domain < 0) o.domain = 100 + static_cast<int>(getpid() % 100);
  try {
    if (o.role == "subscriber") return run_subscriber(o);
    if (o.role == "load") return run_load(o);
    return run_publisher(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_event_dds (%s): %s\n", o.role.c_str(), e.what());
    return 1;
  }
}
