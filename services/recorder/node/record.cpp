// `mmeloc-recorder record`: every selected topic of the selected pads into a bag.
//
// DDS listener threads hand each serialised sample to the core's RecordPipeline (a queue bounded
// in bytes; the sample's buffer is moved in, not copied, and a recycled one handed back); its
// writer thread appends the queue to the open SQLite transaction and commits at least every
// commit_interval_ms. A full queue (the disk cannot keep up) drops the sample, counts it per
// topic, writes the count into the recording as a gap ("recorder_overflow") and turns the health
// to WARN; the recorder never grows beyond the bound. A storage error (disk full) stops the
// recording cleanly: the file keeps every message up to the last commit and the process exits 1
// with one clear line.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>

#include "commands.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/recorder/record_pipeline.hpp"
#include "mmeloc/recorder/split_writer.hpp"
#include "topic_catalog.hpp"

namespace mmeloc::recorder_node {

namespace {

namespace mdds = mmeloc::dds;
namespace rec = mmeloc::recorder;

// The recorder serves the airport, whatever pad file names its domain: in discovery it is
// "airport/<name>", and with DDS Security both its participants authenticate as the airport's
// recorder (identity_airport_recorder.*, which may read every pad and publish only its health).
mdds::ParticipantConfig airport_participant(const mdds::NodeDdsConfig& dds,
                                            const std::string& name) {
  mdds::ParticipantConfig p = dds.participant(name);
  p.name = "airport/" + name;
  p.shm_segment_bytes = mdds::kSmallShmSegmentBytes;  // it reads; it publishes only its health
  if (p.security) {
    p.security = mdds::SecurityFiles::in_directory(dds.security_dir, "airport", "recorder");
  }
  return p;
}

/// The pad a partition names ("pad.A" -> "A"; "pad.*" -> "").
std::string pad_of_partition(const std::string& partition) {
  const std::string p = partition.substr(mdds::kPadPartitionPrefix.size());
  return p == "*" ? "" : p;
}

std::string utc_now() {
  char created[32];
  const std::time_t t = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&t, &utc);
  std::strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return created;
}

class Recorder {
 public:
  Recorder(const RecordOptions& options, mdds::ShutdownSignal& shutdown)
      : options_(options), shutdown_(shutdown) {}

  app::ExitCode run() {
    const auto& rp = options_.params.record;
    // Which topics and partitions.
    std::vector<std::size_t> kinds;
    const auto& cat = catalog();
    for (std::size_t i = 0; i < cat.size(); ++i) {
      bool wanted = rp.topics.empty();
      for (const auto& t : rp.topics) wanted = wanted || t == cat[i].topic;
      if (wanted) kinds.push_back(i);
    }
    for (const auto& t : rp.topics) {
      if (find_kind(t) == nullptr) {
        std::fprintf(stderr, "mmeloc-recorder: unknown topic '%s'\n", t.c_str());
        return app::ExitCode::kConfigError;
      }
    }
    std::vector<std::string> partitions;
    std::string health_pad = "airport";
    for (const auto& pad : rp.pads) {
      if (pad == "*") {
        partitions.emplace_back(mdds::kAllPadsPartition);
      } else {
        try {
          partitions.push_back(mdds::pad_partition(pad));
        } catch (const std::invalid_argument& e) {
          std::fprintf(stderr, "mmeloc-recorder: pad: %s\n", e.what());
          return app::ExitCode::kConfigError;
        }
      }
    }
    if (rp.pads.size() == 1 && rp.pads[0] != "*") health_pad = rp.pads[0];

    rec::SplitOptions split;
    split.output = options_.output;
    split.max_file_bytes = options_.params.split.max_file_bytes;
    split.max_file_duration_ns =
        static_cast<std::int64_t>(options_.params.split.max_file_duration_s * 1e9);
    split.disk_budget_bytes = options_.params.split.disk_budget_bytes;
    split.bag.synchronous_full = rp.synchronous_full;
    if (options_.max_page_count) split.bag.max_page_count = *options_.max_page_count;
    writer_ = std::make_unique<rec::SplitWriter>(split);

    pipeline_ = std::make_unique<rec::RecordPipeline>(
        *writer_,
        rec::PipelineOptions{.commit_interval = std::chrono::milliseconds(rp.commit_interval_ms),
                             .queue_max_bytes = rp.queue_max_bytes},
        [this](rec::PipelineStatus s, const std::string& message) { on_status(s, message); });
    std::vector<std::pair<std::size_t, std::size_t>> streams;  // (kind, partition) -> stream
    for (const auto& partition : partitions) {
      for (std::size_t k : kinds) {
        const TopicKind& kind = cat[k];
        streams.emplace_back(k, pipeline_->add_stream({.name = kind.topic,
                                                       .type_name = kind.type_name,
                                                       .idl = kind.idl,
                                                       .qos = kind.writer_profile,
                                                       .pad = ""},
                                                      pad_of_partition(partition)));
      }
    }
    pipeline_->set_meta("created_utc", utc_now());
    std::string pads;
    for (const auto& p : rp.pads) pads += (pads.empty() ? "" : ",") + p;
    pipeline_->set_meta("pads", pads);
    pipeline_->set_meta("dds_domain", std::to_string(options_.dds.domain_id));
    // The writer runs before the first reader exists, so nothing waits in the queue unwritten.
    pipeline_->start();

    mdds::Participant participant(airport_participant(options_.dds, "recorder"));
    std::vector<std::pair<std::string, mdds::Reader<RawSample>>> readers;  // partition, reader
    std::size_t next = 0;
    for (const auto& partition : partitions) {
      for (std::size_t k : kinds) {
        const std::size_t stream = streams[next++].second;
        readers.emplace_back(
            partition, cat[k].make_reader(participant, partition,
                                          [this, stream](const RawSample& s,
                                                         const mdds::SampleMeta& m) {
                                            pipeline_->push(stream, s.bytes,
                                                            {.source_ns = m.source_timestamp_ns,
                                                             .receive_ns = m.reception_timestamp_ns,
                                                             .writer_seq = m.writer_sequence,
                                                             .writer_guid = m.writer_guid});
                                          }));
      }
    }
    // Health from its own participant: this one registers every type, ServiceHealth included, as
    // raw (serialised) samples, which a typed writer cannot share.
    mdds::Participant health_participant(airport_participant(options_.dds, "recorder-health"));
    mdds::HealthPublisher health(
        health_participant,
        {.service = "recorder",
         .pad_id = health_pad,
         .instance = "recorder",
         .on_handshake_stalled = mdds::restart_peers_on_stalled_handshake()},
        mdds::pad_partition(health_pad));
    health.watch_handshakes_of(participant);  // the recording participant's stalls matter most
    {
      std::lock_guard lock(health_mutex_);
      health_ = &health;
    }
    for (const auto& [partition, reader] : readers) health.add_input(reader);
    health.set_queue_depth_source(
        [this] { return static_cast<std::uint32_t>(pipeline_->counters().queue_depth); });
    health.add_counter("committed_messages", [this] { return pipeline_->counters().committed; });
    health.add_counter("overflow_dropped", [this] { return pipeline_->counters().dropped; });
    health.add_counter("queue_bytes", [this] { return pipeline_->counters().queue_bytes; });
    health.add_counter("files_removed", [this] { return pipeline_->counters().files_removed; });

    health.start();
    if (pipeline_->status() == rec::PipelineStatus::kRecording) {
      health.set_status(msg::HEALTH_OK, "recording");
    }
    spdlog::info("recorder: {} topics x {} partitions into {}", kinds.size(), partitions.size(),
                 options_.output);

    if (options_.duration_s > 0) {
      shutdown_.wait_for(std::chrono::nanoseconds(static_cast<std::int64_t>(options_.duration_s * 1e9)));
    } else {
      shutdown_.wait();
    }

    // Stop receiving, then let the writer drain the queue, commit and close.
    std::string dds_losses;
    for (const auto& [partition, reader] : readers) {
      const auto c = reader.counters();
      if (c.lost + c.rejected > 0) {
        dds_losses += reader.topic() + "@" + partition + ": lost " + std::to_string(c.lost) +
                      ", rejected " + std::to_string(c.rejected) + "; ";
      }
    }
    readers.clear();
    pipeline_->set_meta("dds_losses", dds_losses.empty() ? "none" : dds_losses);
    const bool ok = pipeline_->stop();
    health.set_status(ok ? msg::HEALTH_STOPPING : msg::HEALTH_ERROR,
                      ok ? "stopped" : "storage failed");
    health.stop();
    {
      std::lock_guard lock(health_mutex_);
      health_ = nullptr;
    }

    const auto c = pipeline_->counters();
    std::printf("recorder: %llu messages committed in %zu file(s), %llu dropped (queue full), "
                "%llu missing (sequence gaps)\n",
                static_cast<unsigned long long>(c.committed), writer_->files().size(),
                static_cast<unsigned long long>(c.dropped),
                static_cast<unsigned long long>(c.missing));
    if (!ok) {
      std::fprintf(stderr,
                   "mmeloc-recorder: %s; recording stopped, the file keeps the %llu messages "
                   "committed before\n",
                   pipeline_->error().c_str(), static_cast<unsigned long long>(c.committed));
      return app::ExitCode::kRuntimeError;
    }
    return app::ExitCode::kOk;
  }

 private:
  void on_status(rec::PipelineStatus s, const std::string& message) {
    std::lock_guard lock(health_mutex_);
    if (s == rec::PipelineStatus::kFailed) shutdown_.request();
    if (health_ == nullptr) return;
    switch (s) {
      case rec::PipelineStatus::kRecording: health_->set_status(msg::HEALTH_OK, message); break;
      case rec::PipelineStatus::kDropping: health_->set_status(msg::HEALTH_WARN, message); break;
      case rec::PipelineStatus::kFailed: health_->set_status(msg::HEALTH_ERROR, message); break;
    }
  }

  const RecordOptions& options_;
  mdds::ShutdownSignal& shutdown_;
  std::unique_ptr<rec::SplitWriter> writer_;
  std::unique_ptr<rec::RecordPipeline> pipeline_;
  std::mutex health_mutex_;  // guards health_
  mdds::HealthPublisher* health_ = nullptr;
};

}  // namespace

app::ExitCode run_record(const RecordOptions& options, mdds::ShutdownSignal& shutdown) {
  Recorder recorder(options, shutdown);
  return recorder.run();
}

}  // namespace mmeloc::recorder_node
