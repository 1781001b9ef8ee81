// mmeloc-topic: the operators' view of the airport's DDS traffic, in the habits of `ros2 topic`.
//
//   mmeloc-topic list                       topics with their types, pads and writers
//   mmeloc-topic hz mmeloc/radar            rate per pad, inter-arrival spread, delivery latency
//   mmeloc-topic bw mmeloc/events           bandwidth per pad, sample sizes
//   mmeloc-topic echo mmeloc/drone_location samples as readable text
//   mmeloc-topic status                     live ServiceHealth of every service per pad
//   mmeloc-topic status --once --require A/tracker   one check (exit 0 when healthy): the image's
//                                                    health check
//
// --pad ID|'*' (default '*': every pad), --domain, --qos-file, --participant-profile as the
// services. Under a discovery server (ROS_DISCOVERY_SERVER) it is a client like every service: its
// readers match every writer of their topics.
#include "mmeloc/app/main.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/stats/stats.hpp"
#include "mmeloc/topic_tap/tap.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace mdds = mmeloc::dds;
namespace tap = mmeloc::topic_tap;
namespace stats = mmeloc::stats;
namespace fdds = eprosima::fastdds::dds;
using mmeloc::app::ExitCode;

namespace {

struct Common {
  std::string pad = "*";
  int domain = 0;
  std::string qos_file = mdds::shipped_qos_file().string();
  std::string profile{mdds::profiles::kParticipant};
  double duration_s = 0.0;  // 0 = until signalled
  std::string security_dir;  // secure profile (tap::monitor_participant)

  std::string partition() const {
    return pad == "*" ? std::string(mdds::kAllPadsPartition) : mdds::pad_partition(pad);
  }
  mdds::ParticipantConfig participant() const {
    return tap::monitor_participant(qos_file, profile, domain, security_dir);
  }
};

// Runs `tick` once a second until the duration ends or a signal arrives.
void every_second(const mdds::ShutdownSignal& shutdown, double duration_s,
                  const std::function<void()>& tick) {
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  while (true) {
    next += std::chrono::seconds(1);
    if (duration_s > 0) {
      const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(duration_s));
      if (shutdown.wait_until(std::min(next, end))) return;
      tick();
      if (std::chrono::steady_clock::now() >= end) return;
    } else {
      if (shutdown.wait_until(next)) return;
      tick();
    }
  }
}

// ---- list ---------------------------------------------------------------------------------------

class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  struct TopicInfo {
    std::string type;
    std::set<std::string> partitions;
    std::set<std::string> writers;  // participant names
    int readers = 0;
  };

  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    names_[prefix(info.info.m_guid.guidPrefix)] = info.info.m_participantName.to_string();
  }
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    std::lock_guard lock(mutex_);
    TopicInfo& t = topics_[info.info.topicName().to_string()];
    t.type = info.info.typeName().to_string();
    for (const auto& p : info.info.m_qos.m_partition.names()) t.partitions.insert(p);
    t.writers.insert(prefix(info.info.guid().guidPrefix));
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    std::lock_guard lock(mutex_);
    TopicInfo& t = topics_[info.info.topicName().to_string()];
    if (t.type.empty()) t.type = info.info.typeName().to_string();
    ++t.readers;
  }

  int print(bool verbose) const {
    std::lock_guard lock(mutex_);
    std::printf("%-44s %-34s %-14s %7s %7s\n", "topic", "type", "pads", "writers", "readers");
    for (const auto& [name, t] : topics_) {
      std::string pads;
      for (const auto& p : t.partitions) {
        const std::string id =
            p.rfind(mdds::kPadPartitionPrefix, 0) == 0 ? p.substr(mdds::kPadPartitionPrefix.size()) : p;
        pads += (pads.empty() ? "" : ",") + id;
      }
      std::printf("%-44s %-34s %-14s %7zu %7d\n", name.c_str(), t.type.c_str(),
                  pads.empty() ? "-" : pads.c_str(), t.writers.size(), t.readers);
      if (verbose) {
        for (const auto& w : t.writers) {
          const auto it = names_.find(w);
          std::printf("    writer %s\n", it != names_.end() ? it->second.c_str() : w.c_str());
        }
      }
    }
    return static_cast<int>(topics_.size());
  }

 private:
  static std::string prefix(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
    std::string s;
    for (auto b : p.value) s += std::to_string(static_cast<int>(b)) + ".";
    return s;
  }
  mutable std::mutex mutex_;
  std::map<std::string, std::string> names_;
  std::map<std::string, TopicInfo> topics_;
};

ExitCode run_list(const Common& c, const mdds::ShutdownSignal& shutdown, double wait_s,
                  bool verbose) {
  DiscoveryListener listener;
  const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
  if (servers != nullptr && *servers) {
    // Under a discovery server this participant is a client (Fast DDS makes it one from the
    // variable), and a client learns only the endpoints matching its own: so it reads every
    // mmE-Loc topic of every pad, and lists what matched. (A super client would learn all, but did
    // not receive endpoint discovery from the 2.9 server here; Fast DDS statistics topics are
    // therefore listed only with multicast discovery.)
    mdds::Participant participant(c.participant());
    participant.native()->set_listener(&listener, fdds::StatusMask::none());
    tap::Tap tap(participant, std::string(mdds::kAllPadsPartition), {}, [](const tap::Sample&) {});
    shutdown.wait_for(std::chrono::nanoseconds(static_cast<std::int64_t>(wait_s * 1e9)));
    participant.native()->set_listener(nullptr);
    return listener.print(verbose) > 0 ? ExitCode::kOk : ExitCode::kRuntimeError;
  }
  mdds::Participant::load_profiles(c.qos_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant_with_profile(
      static_cast<fdds::DomainId_t>(c.domain), c.profile, &listener, fdds::StatusMask::none());
  if (participant == nullptr) {
    std::fprintf(stderr, "mmeloc-topic: cannot create a participant with profile %s\n",
                 c.profile.c_str());
    return ExitCode::kRuntimeError;
  }
  shutdown.wait_for(std::chrono::nanoseconds(static_cast<std::int64_t>(wait_s * 1e9)));
  const int n = listener.print(verbose);
  participant->set_listener(nullptr);
  factory->delete_participant(participant);
  return n > 0 ? ExitCode::kOk : ExitCode::kRuntimeError;
}

// ---- hz / bw -------------------------------------------------------------------------------------

struct Window {
  std::uint64_t samples = 0, bytes = 0, total = 0;
  std::size_t min_bytes = SIZE_MAX, max_bytes = 0;
  std::int64_t last_ns = 0;
  std::vector<double> gaps_s;  // inter-arrival in this window
  stats::LatencyHistogram latency_ns;
};

ExitCode run_rate(const Common& c, const mdds::ShutdownSignal& shutdown, const std::string& topic,
                  bool bandwidth) {
  mdds::Participant participant(c.participant());
  std::mutex mutex;
  std::map<std::string, Window> by_pad;
  tap::Tap t(participant, c.partition(), {topic}, [&](const tap::Sample& s) {
    const std::int64_t now = stats::monotonic_ns();
    std::lock_guard lock(mutex);
    Window& w = by_pad[s.header.pad_id().to_string()];
    if (w.last_ns > 0) w.gaps_s.push_back(static_cast<double>(now - w.last_ns) * 1e-9);
    w.last_ns = now;
    ++w.samples;
    ++w.total;
    w.bytes += s.bytes;
    w.min_bytes = std::min(w.min_bytes, s.bytes);
    w.max_bytes = std::max(w.max_bytes, s.bytes);
    // Writer's wall clock at write() to ours at reception (same host, or clocks in sync).
    const std::int64_t lat = s.meta.reception_timestamp_ns - s.meta.source_timestamp_ns;
    if (lat >= 0) w.latency_ns.record(static_cast<std::uint64_t>(lat));
  });
  std::uint64_t seen = 0;
  every_second(shutdown, c.duration_s, [&] {
    std::lock_guard lock(mutex);
    if (by_pad.empty()) {
      std::printf("%s: no samples yet\n", topic.c_str());
    }
    for (auto& [pad, w] : by_pad) {
      if (bandwidth) {
        std::printf("%s pad %s: %.2f MB/s  %.1f kB/s  mean %.1f kB  min %.1f kB  max %.1f kB  "
                    "(%llu samples)\n",
                    topic.c_str(), pad.c_str(), static_cast<double>(w.bytes) / 1e6,
                    static_cast<double>(w.bytes) / 1e3,
                    w.samples ? static_cast<double>(w.bytes) / static_cast<double>(w.samples) / 1e3 : 0.0,
                    w.samples ? static_cast<double>(w.min_bytes) / 1e3 : 0.0,
                    static_cast<double>(w.max_bytes) / 1e3, static_cast<unsigned long long>(w.samples));
      } else {
        double mean = 0, sd = 0, lo = 0, hi = 0;
        if (!w.gaps_s.empty()) {
          for (double g : w.gaps_s) mean += g;
          mean /= static_cast<double>(w.gaps_s.size());
          for (double g : w.gaps_s) sd += (g - mean) * (g - mean);
          sd = std::sqrt(sd / static_cast<double>(w.gaps_s.size()));
          lo = *std::min_element(w.gaps_s.begin(), w.gaps_s.end());
          hi = *std::max_element(w.gaps_s.begin(), w.gaps_s.end());
        }
        std::printf("%s pad %s: rate %.1f Hz  period min %.2f max %.2f sd %.2f ms  latency p50 "
                    "%.0f p99 %.0f us  (%llu samples)\n",
                    topic.c_str(), pad.c_str(), static_cast<double>(w.samples), lo * 1e3, hi * 1e3,
                    sd * 1e3, static_cast<double>(w.latency_ns.percentile(0.5)) * 1e-3,
                    static_cast<double>(w.latency_ns.percentile(0.99)) * 1e-3,
                    static_cast<unsigned long long>(w.total));
      }
      seen += w.samples;
      w.samples = w.bytes = 0;
      w.min_bytes = SIZE_MAX;
      w.max_bytes = 0;
      w.gaps_s.clear();
      w.latency_ns = stats::LatencyHistogram{};
    }
    std::fflush(stdout);
  });
  return seen > 0 ? ExitCode::kOk : ExitCode::kRuntimeError;
}

// ---- echo ----------------------------------------------------------------------------------------

ExitCode run_echo(const Common& c, const mdds::ShutdownSignal& shutdown, const std::string& topic,
                  std::uint64_t count) {
  mdds::Participant participant(c.participant());
  std::mutex mutex;
  std::uint64_t printed = 0;
  mdds::ShutdownSignal* stop = const_cast<mdds::ShutdownSignal*>(&shutdown);
  tap::Tap t(participant, c.partition(), {topic}, [&](const tap::Sample& s) {
    const std::string text = s.text();
    std::lock_guard lock(mutex);
    if (count > 0 && printed >= count) return;
    std::printf("%s: %s\n", topic.c_str(), text.c_str());
    std::fflush(stdout);
    if (++printed == count) stop->request();
  });
  if (c.duration_s > 0) {
    shutdown.wait_for(std::chrono::nanoseconds(static_cast<std::int64_t>(c.duration_s * 1e9)));
  } else {
    shutdown.wait();
  }
  std::lock_guard lock(mutex);
  return printed > 0 ? ExitCode::kOk : ExitCode::kRuntimeError;
}

// ---- status --------------------------------------------------------------------------------------

struct Report {
  mmeloc::msg::ServiceHealth health;
  std::int64_t received_ns = 0;  // local monotonic at reception
};

const char* level_name(mmeloc::msg::HealthLevel l) {
  switch (l) {
    case mmeloc::msg::HEALTH_STARTING: return "STARTING";
    case mmeloc::msg::HEALTH_OK: return "OK";
    case mmeloc::msg::HEALTH_WARN: return "WARN";
    case mmeloc::msg::HEALTH_ERROR: return "ERROR";
    case mmeloc::msg::HEALTH_STOPPING: return "STOPPING";
  }
  return "?";
}

bool healthy(const Report& r, std::int64_t now, double stale_s) {
  const bool fresh = static_cast<double>(now - r.received_ns) * 1e-9 <= stale_s;
  return fresh && (r.health.level() == mmeloc::msg::HEALTH_OK ||
                   r.health.level() == mmeloc::msg::HEALTH_WARN);
}

void print_status(const std::map<std::string, Report>& reports, double stale_s, bool colour) {
  const std::int64_t now = stats::monotonic_ns();
  const char* reset = colour ? "\033[0m" : "";
  std::printf("%-8s %-16s %-9s %6s %6s %8s %-34s %-34s %7s %7s  %s\n", "pad", "service", "level",
              "age_s", "cpu", "rss_MB", "in (Hz)", "out (Hz)", "drops", "errors", "message");
  std::string last_pad;
  for (const auto& [instance, r] : reports) {
    const auto& h = r.health;
    const double age = static_cast<double>(now - r.received_ns) * 1e-9;
    const bool stale = age > stale_s;
    const char* col = "";
    if (colour) {
      if (stale || h.level() == mmeloc::msg::HEALTH_ERROR) col = "\033[31m";       // red
      else if (h.level() == mmeloc::msg::HEALTH_WARN || h.level() == mmeloc::msg::HEALTH_STARTING)
        col = "\033[33m";                                                           // yellow
      else if (h.level() == mmeloc::msg::HEALTH_STOPPING) col = "\033[90m";        // grey
      else col = "\033[32m";                                                        // green
    }
    auto rates = [](const std::vector<mmeloc::msg::TopicRate>& v, std::uint64_t& drops) {
      std::string s;
      for (const auto& t : v) {
        std::string name = t.topic().to_string();
        if (name.rfind("mmeloc/", 0) == 0) name = name.substr(7);
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s %.0f", s.empty() ? "" : " ", name.c_str(), t.rate_hz());
        s += buf;
        drops += t.drops();
      }
      return s.empty() ? std::string("-") : s;
    };
    std::uint64_t drops = 0;
    const std::string in = rates(h.inputs(), drops);
    const std::string out = rates(h.outputs(), drops);
    const std::string pad = h.header().pad_id().to_string();
    std::printf("%s%-8s %-16s %-9s %6.1f %6.2f %8.1f %-34s %-34s %7llu %7llu  %s%s\n", col,
                pad == last_pad ? "" : pad.c_str(), h.service().c_str(),
                stale ? "STALE" : level_name(h.level()), age, h.cpu_cores(),
                static_cast<double>(h.rss_bytes()) / 1e6, in.c_str(), out.c_str(),
                static_cast<unsigned long long>(drops),
                static_cast<unsigned long long>(h.errors_total()), h.message().c_str(), reset);
    last_pad = pad;
  }
  if (reports.empty()) std::printf("(no ServiceHealth received yet)\n");
}

// A monitor whose security handshake with a service stalled (handshake_watch.hpp) sees nothing of
// it; services do not restart for a monitor, so the monitor joins again with a new participant,
// which handshakes anew. The health topic is transient local: the new one gets every last report.
class HealthSession {
 public:
  HealthSession(const Common& c, std::function<void(const tap::Sample&)> on_sample)
      : common_(c), on_sample_(std::move(on_sample)) {
    join();
  }
  /// Joins again when a handshake stalled, at most kMaxRejoins times.
  void rejoin_if_stalled() {
    if (rejoins_ >= kMaxRejoins) return;
    const auto stalls = participant_->stalled_handshakes(mdds::kHandshakeTimeout);
    if (stalls.empty()) return;
    std::fprintf(stderr,
                 "mmeloc-topic: security handshake with %s stalled; joining again with a new "
                 "participant\n",
                 stalls.front().peer.c_str());
    ++rejoins_;
    tap_.reset();
    participant_.reset();
    join();
  }

 private:
  static constexpr int kMaxRejoins = 3;
  void join() {
    participant_ = std::make_unique<mdds::Participant>(common_.participant());
    tap_ = std::make_unique<tap::Tap>(*participant_, common_.partition(),
                                      std::vector<std::string>{std::string(mdds::topics::kHealth)},
                                      on_sample_);
  }
  const Common& common_;
  std::function<void(const tap::Sample&)> on_sample_;
  std::unique_ptr<mdds::Participant> participant_;
  std::unique_ptr<tap::Tap> tap_;
  int rejoins_ = 0;
};

ExitCode run_status(const Common& c, const mdds::ShutdownSignal& shutdown, bool once,
                    double wait_s, double stale_s, const std::vector<std::string>& required) {
  std::mutex mutex;
  std::map<std::string, Report> reports;  // by instance ("A/tracker"), sorted by pad
  HealthSession session(c, [&](const tap::Sample& s) {
    std::lock_guard lock(mutex);
    Report& r = reports[s.health->instance().to_string()];
    r.health = *s.health;
    r.received_ns = stats::monotonic_ns();
  });
  auto check = [&]() {
    const std::int64_t now = stats::monotonic_ns();
    bool ok = true;
    for (const auto& inst : required) {
      const auto it = reports.find(inst);
      if (it == reports.end() || !healthy(it->second, now, stale_s)) {
        ok = false;
        std::printf("status: %s is %s\n", inst.c_str(),
                    it == reports.end() ? "missing" : "not healthy");
      }
    }
    return ok;
  };
  if (once) {
    // Waits until every required instance reported healthy, at most wait_s.
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(wait_s));
    while (!required.empty() && std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard lock(mutex);
        const std::int64_t now = stats::monotonic_ns();
        if (std::all_of(required.begin(), required.end(), [&](const std::string& i) {
              auto it = reports.find(i);
              return it != reports.end() && healthy(it->second, now, stale_s);
            })) {
          break;
        }
      }
      // The reader has no "instance arrived" wait of its own; wake at the report period / 10.
      if (shutdown.wait_for(std::chrono::milliseconds(100))) break;
      session.rejoin_if_stalled();
    }
    if (required.empty()) shutdown.wait_until(deadline);
    std::lock_guard lock(mutex);
    print_status(reports, stale_s, false);
    return check() ? ExitCode::kOk : ExitCode::kRuntimeError;
  }
  const bool colour = isatty(STDOUT_FILENO) != 0;
  every_second(shutdown, c.duration_s, [&] {
    session.rejoin_if_stalled();
    std::lock_guard lock(mutex);
    if (colour) std::printf("\033[H\033[2J");  // refresh in place
    std::printf("mmE-Loc services, domain %d, pad %s\n", c.domain, c.pad.c_str());
    print_status(reports, stale_s, colour);
    std::fflush(stdout);
  });
  std::lock_guard lock(mutex);
  return check() ? ExitCode::kOk : ExitCode::kRuntimeError;
}

}  // namespace

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-topic", [&] {
    mdds::ShutdownSignal shutdown;  // first: blocks the signals before any DDS thread starts
    CLI::App cli{"List, measure and print the mmE-Loc topics; show every service's health"};
    cli.require_subcommand(1);
    Common c;
    auto common = [&](CLI::App* sub) {
      sub->add_option("--pad", c.pad, "pad id, or '*' for every pad");
      sub->add_option("--domain", c.domain, "DDS domain id")->check(CLI::Range(0, 232));
      sub->add_option("--qos-file", c.qos_file, "Fast DDS XML profiles")->check(CLI::ExistingFile);
      sub->add_option("--participant-profile", c.profile, "participant profile name");
      sub->add_option("--security-dir", c.security_dir,
                      "DDS Security: folder of make-certs.sh's files (default $MMELOC_SECURITY_DIR)")
          ->check(CLI::ExistingDirectory);
    };
    double wait_s = 3.0;
    bool verbose = false;
    auto* list = cli.add_subcommand("list", "topics with their types, pads and writers");
    common(list);
    list->add_option("--wait", wait_s, "seconds of discovery before printing");
    list->add_flag("-v,--verbose", verbose, "name each writer's participant");
    std::string topic;
    auto* hz = cli.add_subcommand("hz", "rate of a topic per pad, once a second");
    auto* bw = cli.add_subcommand("bw", "bandwidth of a topic per pad, once a second");
    auto* echo = cli.add_subcommand("echo", "print a topic's samples");
    std::uint64_t count = 0;
    for (auto* sub : {hz, bw, echo}) {
      common(sub);
      sub->add_option("topic", topic, "topic name, e.g. mmeloc/radar")->required();
      sub->add_option("--duration", c.duration_s, "seconds (0 = until Ctrl-C)");
    }
    echo->add_option("-n,--count", count, "stop after N samples");
    auto* status = cli.add_subcommand("status", "ServiceHealth of every service, per pad");
    common(status);
    bool once = false;
    double stale_s = 3.0;
    std::vector<std::string> required;
    status->add_flag("--once", once, "print once after --wait seconds and exit");
    status->add_option("--wait", wait_s, "--once: seconds to wait for the reports");
    status->add_option("--stale", stale_s, "seconds after which a report is stale");
    status->add_option("--require", required,
                       "instances (pad/service) that must be healthy (exit 1 otherwise)")
        ->delimiter(',');
    status->add_option("--duration", c.duration_s, "seconds (0 = until Ctrl-C)");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }
    try {
      (void)c.partition();
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "mmeloc-topic: --pad: %s\n", e.what());
      return ExitCode::kConfigError;
    }
    if ((*hz || *bw || *echo) && tap::type_of(topic).empty()) {
      std::fprintf(stderr, "mmeloc-topic: '%s' is not an mmE-Loc topic (see mmeloc-topic list)\n",
                   topic.c_str());
      return ExitCode::kConfigError;
    }
    if (*list) return run_list(c, shutdown, wait_s, verbose);
    if (*hz) return run_rate(c, shutdown, topic, false);
    if (*bw) return run_rate(c, shutdown, topic, true);
    if (*echo) return run_echo(c, shutdown, topic, count);
    return run_status(c, shutdown, once, wait_s, stale_s, required);
  });
}
