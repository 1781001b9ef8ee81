#include <mmeloc/msg/ServiceHealthPubSubTypes.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <mmeloc/app/main.hpp>
#include <mmeloc/dds/health_publisher.hpp>
#include <mmeloc/dds/profiles.hpp>
#include <mmeloc/dds/topics.hpp>

namespace mmeloc::dds {

namespace {

constexpr std::size_t kMaxFlows = 32;      // ServiceHealth.inputs / outputs bound
constexpr std::size_t kMaxCounters = 32;   // ServiceHealth.counters bound
constexpr std::size_t kMaxMessage = 128;   // ServiceHealth.message bound
constexpr std::size_t kMaxTopicName = 64;  // TopicRate.topic bound
const eprosima::fastrtps::Duration_t kFinalAckTimeout{0, 500'000'000};  // [s, ns]

std::string bounded(std::string text, std::size_t max) {
  if (text.size() > max) {
    text.resize(max);
  }
  return text;
}

}  // namespace

HealthPublisher::HealthPublisher(Participant& participant, HealthConfig config,
                                 std::string_view partition)
    : config_(std::move(config)),
      participants_{&participant},
      writer_(participant.make_writer<msg::ServiceHealthPubSubType>(topics::kHealth,
                                                                    profiles::kHealth, partition)),
      start_ns_(stats::monotonic_ns()),
      cpu_(start_ns_) {
  if (config_.instance.empty()) {
    config_.instance = config_.service;
  }
  if (config_.period <= std::chrono::nanoseconds::zero()) {
    throw std::invalid_argument("HealthPublisher: period must be positive");
  }
}

HealthPublisher::~HealthPublisher() { stop(); }

void HealthPublisher::add_input(std::string topic, std::function<FlowCounts()> source) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (inputs_.size() < kMaxFlows) {
    inputs_.push_back({bounded(std::move(topic), kMaxTopicName), std::move(source), 0});
  }
}

void HealthPublisher::add_output(std::string topic, std::function<FlowCounts()> source) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (outputs_.size() < kMaxFlows) {
    outputs_.push_back({bounded(std::move(topic), kMaxTopicName), std::move(source), 0});
  }
}

void HealthPublisher::watch_handshakes_of(const Participant& other) {
  std::lock_guard<std::mutex> lock(mutex_);
  participants_.push_back(&other);
}

void HealthPublisher::add_counter(std::string name, std::function<std::uint64_t()> source) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (counters_.size() < kMaxCounters) {
    counters_.emplace_back(bounded(std::move(name), kMaxTopicName), std::move(source));
  }
}

void HealthPublisher::set_queue_depth_source(std::function<std::uint32_t()> source) {
  std::lock_guard<std::mutex> lock(mutex_);
  queue_depth_ = std::move(source);
}

void HealthPublisher::count_error(std::uint64_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  errors_ += n;
}

void HealthPublisher::count_skip(std::uint64_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  skips_ += n;
}

void HealthPublisher::set_status(msg::HealthLevel level, std::string message) {
  std::lock_guard<std::mutex> lock(mutex_);
  level_ = level;
  message_ = bounded(std::move(message), kMaxMessage);
}

std::uint64_t HealthPublisher::reports_published() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return seq_;
}

void HealthPublisher::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (started_) {
    return;
  }
  started_ = true;
  thread_ = std::thread([this] { run(); });
}

void HealthPublisher::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) {
      return;
    }
    stopped_ = true;
    stop_requested_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) {
    thread_.join();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  level_ = msg::HEALTH_STOPPING;
  publish_report(stats::monotonic_ns());
  writer_.native()->wait_for_acknowledgments(kFinalAckTimeout);
}

bool HealthPublisher::wait_until_heard(int readers, std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!writer_.wait_for_matched(readers, timeout)) return false;
  const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::max(deadline - std::chrono::steady_clock::now(), std::chrono::steady_clock::duration{}));
  const eprosima::fastrtps::Duration_t dds_left{static_cast<std::int32_t>(left.count() / 1'000'000'000),
                                                static_cast<std::uint32_t>(left.count() % 1'000'000'000)};
  return writer_.native()->wait_for_acknowledgments(dds_left) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

void HealthPublisher::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto next = std::chrono::steady_clock::now();
  while (!stop_requested_) {
    if (auto stalls = check_handshakes(); !stalls.empty() && config_.on_handshake_stalled) {
      lock.unlock();  // the handler may stop the service, which takes this lock
      config_.on_handshake_stalled(stalls);
      lock.lock();
    }
    publish_report(stats::monotonic_ns());
    next += config_.period;
    const auto now = std::chrono::steady_clock::now();
    if (next < now) {
      next = now + config_.period;  // fell behind (suspended?): restart the schedule, no burst
    }
    stop_cv_.wait_until(lock, next, [&] { return stop_requested_; });
  }
}

std::vector<StalledHandshake> HealthPublisher::check_handshakes() {
  std::vector<StalledHandshake> stalls;
  for (const Participant* p : participants_) {
    for (auto& s : p->stalled_handshakes(config_.handshake_timeout)) stalls.push_back(std::move(s));
  }
  std::string peers;
  for (const auto& s : stalls) {
    peers += (peers.empty() ? "" : ", ") + (s.peer == s.guid ? s.peer : s.peer + " (" + s.guid + ")");
  }
  // The alarm lasts as long as the stall: a peer that leaves (a monitor joining again) ends it.
  if (peers != handshake_alarm_) {
    if (!peers.empty()) {
      spdlog::error("{}/{}: DDS security handshake with {} not complete after {:.0f} s (Fast "
                    "DDS 2.9.1's handshake race); no data crosses with {}",
                    config_.pad_id, config_.instance, peers,
                    std::chrono::duration<double>(stalls.front().age).count(),
                    stalls.size() == 1 ? "it" : "them");
      ++errors_;
    } else {
      spdlog::info("{}/{}: the stalled security handshake is over (completed late, or the peer left)",
                   config_.pad_id, config_.instance);
    }
    handshake_alarm_ = peers;
  }
  std::erase_if(stalls, [](const StalledHandshake& s) { return !stall_warrants_restart(s); });
  // A monitor's stall costs the monitor its view, not the service its data: a warning.
  handshake_alarm_level_ = stalls.empty() ? msg::HEALTH_WARN : msg::HEALTH_ERROR;
  if (stalls.empty() || handshake_stall_handled_) return {};
  handshake_stall_handled_ = true;
  return stalls;
}

namespace {
// Asks mmeloc-launch (which reads every line a service writes) to restart the peers.
void ask_for_peer_restarts(const std::vector<StalledHandshake>& stalls) {
  for (const auto& s : stalls) {
    if (s.peer == s.guid) continue;  // no name: not a service the launcher could restart
    std::printf("%s%s\n", app::kRestartPeerLine, s.peer.c_str());
  }
  std::fflush(stdout);
}
}  // namespace

std::function<void(const std::vector<StalledHandshake>&)> restart_on_stalled_handshake(
    ShutdownSignal& shutdown) {
  return [&shutdown](const std::vector<StalledHandshake>& stalls) {
    // First this side: a fresh participant handshakes anew. A stall again after that says the
    // stuck participant is likely the peer's (seen: one optimizer stalled with three trackers in
    // turn while it authenticated everyone else), so the peer is asked for instead. Either way
    // twice at most: beyond, it is not the race (a peer refused by access control gets no
    // authentication result either) and restarting would only cost data.
    const int start = app::start_number_from_environment();
    if (start == 1) {
      spdlog::error("restarting: a new participant handshakes anew with {}", stalls.front().peer);
      shutdown.request_restart();
    } else if (start == 2) {
      spdlog::error("the handshake with {} stalled again after a restart: asking for the peer's "
                    "restart", stalls.front().peer);
      ask_for_peer_restarts(stalls);
    } else {
      spdlog::error("not restarting: the handshake with {} stalled again in start {} (check its "
                    "certificates and permissions)", stalls.front().peer, start);
    }
  };
}

std::function<void(const std::vector<StalledHandshake>&)> restart_peers_on_stalled_handshake() {
  return [](const std::vector<StalledHandshake>& stalls) {
    spdlog::error("asking for the restart of {} (a restart here would split the work)",
                  stalls.front().peer);
    ask_for_peer_restarts(stalls);
  };
}

void HealthPublisher::publish_report(std::int64_t now_ns) {
  msg::ServiceHealth report;
  auto& header = report.header();
  header.pad_id(bounded(config_.pad_id, msg::PAD_ID_MAX_LENGTH));
  header.stamp_ns(now_ns);
  header.seq(seq_);
  report.service(bounded(config_.service, 32));
  report.instance(bounded(config_.pad_id + "/" + config_.instance, 64));

  const double dt_s =
      last_report_ns_ > 0 ? static_cast<double>(now_ns - last_report_ns_) * 1e-9 : 0.0;
  auto fill = [&](std::vector<Flow>& flows, std::vector<msg::TopicRate>& out) {
    out.reserve(flows.size());
    for (Flow& flow : flows) {
      const FlowCounts counts = flow.source();
      msg::TopicRate rate;
      rate.topic(flow.topic);
      rate.count(counts.count);
      rate.drops(counts.drops);
      const std::uint64_t delta =
          counts.count >= flow.last_count ? counts.count - flow.last_count : 0;
      rate.rate_hz(dt_s > 0.0 ? static_cast<double>(delta) / dt_s : 0.0);
      flow.last_count = counts.count;
      out.push_back(std::move(rate));
    }
  };
  fill(inputs_, report.inputs());
  fill(outputs_, report.outputs());
  last_report_ns_ = now_ns;

  report.queue_depth(queue_depth_ ? queue_depth_() : 0);
  report.cpu_cores(static_cast<float>(cpu_.sample(now_ns)));
  const stats::ProcessUsage usage = stats::read_process_usage();
  report.rss_bytes(usage.rss_bytes);
  report.peak_rss_bytes(usage.peak_rss_bytes);
  report.uptime_ns(now_ns - start_ns_);
  if (handshake_alarm_.empty()) {
    report.level(level_);
    report.message(message_);
  } else {
    report.level(level_ == msg::HEALTH_STOPPING ? level_ : handshake_alarm_level_);
    report.message(bounded("security handshake stalled with " + handshake_alarm_, kMaxMessage));
  }
  report.errors_total(errors_);
  report.skips_total(skips_);
  for (const auto& [name, source] : counters_) {
    msg::NamedCounter counter;
    counter.name(name);
    counter.value(source());
    report.counters().push_back(std::move(counter));
  }
  if (writer_.publish(report)) {
    ++seq_;
  } else {
    spdlog::warn("health: cannot publish report {} of {}", seq_, report.instance());
  }
}

}  // namespace mmeloc::dds
